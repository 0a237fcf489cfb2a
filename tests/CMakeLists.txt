# One GoogleTest executable per module, <module>_tests, from tests/<module>/*_test.cpp (ctest label =
# module); benchmarks from tests/bench/*_bench.cpp, built but not run by ctest.
include(GoogleTest)

# Sanitizer setting every test runs with (third-party leak suppressions in tests/lsan.supp). One
# variable only: gtest_discover_tests splits list-valued properties. UBSan already halts on error
# (-fno-sanitize-recover=all).
set(HYSIM_TEST_ENV "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")

function(hysim_add_test_suite module)
  cmake_parse_arguments(ARG "" "" "DEPENDS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cpp")
  file(GLOB support CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${module}/support/*.cpp")
  add_executable(${module}_tests ${sources} ${support})
  target_link_libraries(${module}_tests PRIVATE hysim::${module} ${ARG_DEPENDS} GTest::gtest GTest::gmock GTest::gtest_main)
  target_include_directories(${module}_tests PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_compile_definitions(${module}_tests PRIVATE
    HYSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" HYSIM_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
    HYSIM_BINARY_DIR="${PROJECT_BINARY_DIR}")
  hysim_target_options(${module}_tests)
  gtest_discover_tests(${module}_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS ${module} TIMEOUT 600 ENVIRONMENT "${HYSIM_TEST_ENV}")
endfunction()

hysim_add_test_suite(base)
hysim_add_test_suite(physics)
hysim_add_test_suite(pathology)
hysim_add_test_suite(haptics)
hysim_add_test_suite(render)
hysim_add_test_suite(scenarios)
hysim_add_test_suite(engine)

# The module include DAG, checked again at test time over the current tree, and shown to catch a
# violation on a fixture tree (so the check itself cannot silently pass everything).
get_property(dag_graph GLOBAL PROPERTY HYSIM_DAG_GRAPH)
string(REPLACE ";" "|" dag_graph_arg "${dag_graph}")
add_test(NAME module_dag
         COMMAND ${CMAKE_COMMAND} -DHYSIM_DAG_SOURCE_DIR=${PROJECT_SOURCE_DIR} "-DHYSIM_DAG_GRAPH=${dag_graph_arg}"
                 -P ${PROJECT_SOURCE_DIR}/cmake/CheckModuleDag.cmake)
add_test(NAME module_dag_catches_violation
         COMMAND ${CMAKE_COMMAND} -DHYSIM_DAG_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/engine/dag_fixture
                 "-DHYSIM_DAG_GRAPH=${dag_graph_arg}" -P ${PROJECT_SOURCE_DIR}/cmake/CheckModuleDag.cmake)
set_tests_properties(module_dag_catches_violation PROPERTIES
  PASS_REGULAR_EXPRESSION "physics/leaf.hpp: .* module 'physics' does not declare 'render'")
add_test(NAME module_dag_catches_glfw_outside_render
         COMMAND ${CMAKE_COMMAND} -DHYSIM_DAG_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/engine/dag_fixture
                 "-DHYSIM_DAG_GRAPH=${dag_graph_arg}" -P ${PROJECT_SOURCE_DIR}/cmake/CheckModuleDag.cmake)
set_tests_properties(module_dag_catches_glfw_outside_render PROPERTIES
  PASS_REGULAR_EXPRESSION "engine/window.cpp: .* only module 'render' may include GLFW or GL")
set_tests_properties(module_dag module_dag_catches_violation module_dag_catches_glfw_outside_render PROPERTIES
  LABELS engine)

# The command line, as a user calls it.
add_test(NAME cli_version COMMAND hysim --version)
set_tests_properties(cli_version PROPERTIES LABELS engine
                     PASS_REGULAR_EXPRESSION "^hysim ${PROJECT_VERSION} \\(git [0-9a-f]+(-dirty)?\\)")
add_test(NAME cli_unknown_flag_is_bad_input COMMAND hysim --no-such-flag)
set_tests_properties(cli_unknown_flag_is_bad_input PROPERTIES LABELS engine WILL_FAIL TRUE)

add_subdirectory(bench)
