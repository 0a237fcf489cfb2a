hysim_add_module(engine
  SOURCES cli.cpp cli_info.cpp
  DEPENDS physics pathology haptics render scenarios CLI11::CLI11)
add_dependencies(hysim_engine hysim_version_header)
target_include_directories(hysim_engine PUBLIC "${HYSIM_GENERATED_DIR}")

add_executable(hysim main.cpp)
target_link_libraries(hysim PRIVATE hysim::engine)
hysim_target_options(hysim)

# The include check over the whole tree, now that every module has declared its DEPENDS.
hysim_check_module_dag()
