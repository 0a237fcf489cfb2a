# Every .cpp in this folder belongs to the module; DEPENDS is its declared edge set in the DAG.
file(GLOB render_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
hysim_add_module(render
  SOURCES ${render_sources}
  DEPENDS base glfw OpenGL::GL glm::glm hysim::dep::stb ${CMAKE_DL_LIBS})
