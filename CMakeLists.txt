cmake_minimum_required(VERSION 3.25)
project(hysim VERSION 0.1.0 DESCRIPTION "Real-time hysteroscopy training simulator with haptics" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(HYSIM_WERROR "Treat warnings as errors in hysim's own targets" OFF)
set(HYSIM_SANITIZE "" CACHE STRING "Sanitizers for hysim's own targets: '', 'address,undefined' or 'thread'")
option(HYSIM_NATIVE "Compile for this machine's CPU (-march=native)" OFF)
option(HYSIM_BUILD_TESTS "Build the GoogleTest suites and benchmarks" ON)
option(HYSIM_FUZZ "Build libFuzzer targets (needs clang)" OFF)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(HysimDependencies)
include(HysimModule)
include(HysimVersion)

# The module DAG, in dependency order; each folder declares its own DEPENDS in its CMakeLists.txt.
add_subdirectory(base)
add_subdirectory(physics)
add_subdirectory(pathology)
add_subdirectory(haptics)
add_subdirectory(render)
add_subdirectory(scenarios)
add_subdirectory(engine)

if(HYSIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# libFuzzer targets (tests/fuzz, `cmake --preset fuzz`): hooked here because tests/ is skipped when HYSIM_BUILD_TESTS=OFF.
if(HYSIM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
