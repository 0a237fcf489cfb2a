# Google Benchmark executables, one per area: tests/bench/<area>_bench.cpp -> hysim_bench_<area>.
# Built by default, never run by ctest; `hysim bench <area>` runs them.
file(GLOB bench_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp")
foreach(source IN LISTS bench_sources)
  get_filename_component(stem ${source} NAME_WE)
  string(REGEX REPLACE "_bench$" "" area ${stem})
  add_executable(hysim_bench_${area} ${source})
  target_link_libraries(hysim_bench_${area} PRIVATE hysim::engine benchmark::benchmark)
  target_compile_definitions(hysim_bench_${area} PRIVATE HYSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  hysim_target_options(hysim_bench_${area})
  set_target_properties(hysim_bench_${area} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bench")
endforeach()

# The physics benchmark also times the tests' stand-in cavity (test support, not in the library).
target_sources(hysim_bench_physics PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/../physics/support/cavity.cpp")
target_include_directories(hysim_bench_physics PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/..")
