# Every .cpp in this folder belongs to the module; DEPENDS is its declared edge set in the DAG.
file(GLOB render_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
# Dear ImGui's GLFW and OpenGL3 backends: Debian's libimgui-dev ships them only as example sources
# (headers in /usr/include/imgui/backends). Compiled here, as third-party code (its warnings are
# not ours), into the render library, the only module that may touch GLFW and GL.
set(HYSIM_IMGUI_BACKENDS_DIR "/usr/share/doc/libimgui-dev/examples/backends" CACHE PATH
    "Folder holding Dear ImGui's imgui_impl_glfw.cpp and imgui_impl_opengl3.cpp")
set(imgui_backend_sources "")
foreach(backend imgui_impl_glfw.cpp imgui_impl_opengl3.cpp)
  if(NOT EXISTS "${HYSIM_IMGUI_BACKENDS_DIR}/${backend}")
    message(FATAL_ERROR "hysim: Dear ImGui's backend source ${HYSIM_IMGUI_BACKENDS_DIR}/${backend} not found "
                        "(the editor's window needs it). Install the Debian package 'libimgui-dev' "
                        "(apt-get install libimgui-dev), which ships it under /usr/share/doc; an image that strips "
                        "/usr/share/doc must keep that folder (or set HYSIM_IMGUI_BACKENDS_DIR).")
  endif()
  list(APPEND imgui_backend_sources "${HYSIM_IMGUI_BACKENDS_DIR}/${backend}")
endforeach()
if(NOT EXISTS "/usr/include/imgui/backends/imgui_impl_glfw.h")
  hysim_missing("Dear ImGui's backend headers (/usr/include/imgui/backends)" libimgui-dev)
endif()
add_library(hysim_imgui_backends OBJECT ${imgui_backend_sources})
target_include_directories(hysim_imgui_backends PRIVATE /usr/include/imgui/backends)
target_link_libraries(hysim_imgui_backends PRIVATE hysim::dep::imgui glfw OpenGL::GL)
target_compile_options(hysim_imgui_backends PRIVATE -w)
set_target_properties(hysim_imgui_backends PROPERTIES POSITION_INDEPENDENT_CODE ON)
hysim_add_module(render
  SOURCES ${render_sources} $<TARGET_OBJECTS:hysim_imgui_backends>
  DEPENDS base glfw OpenGL::GL glm::glm hysim::dep::stb hysim::dep::imgui ${CMAKE_DL_LIBS})
target_include_directories(hysim_render PRIVATE /usr/include/imgui/backends)
