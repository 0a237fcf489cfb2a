# Every .cpp but main.cpp belongs to the library; main.cpp is the `hysim` executable.
file(GLOB engine_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
list(REMOVE_ITEM engine_sources "${CMAKE_CURRENT_SOURCE_DIR}/main.cpp")
hysim_add_module(engine
  SOURCES ${engine_sources}
  DEPENDS physics pathology haptics render scenarios CLI11::CLI11)
add_dependencies(hysim_engine hysim_version_header)
target_include_directories(hysim_engine PUBLIC "${HYSIM_GENERATED_DIR}")

add_executable(hysim main.cpp)
target_link_libraries(hysim PRIVATE hysim::engine)
hysim_target_options(hysim)

# The include check over the whole tree, now that every module has declared its DEPENDS.
hysim_check_module_dag()
