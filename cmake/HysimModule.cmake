# hysim_add_module(<name> SOURCES <files...> DEPENDS <modules and targets...>)
# Creates the static library hysim_<name> (alias hysim::<name>). DEPENDS mixes hysim module names
# (which must already be defined: the DAG is built in order, so it cannot have a cycle) and
# imported targets. The declared module edges are recorded for the include check (CheckModuleDag).
set_property(GLOBAL PROPERTY HYSIM_MODULES "")

function(hysim_target_options target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                           -Wno-sign-conversion)
  # No fused multiply-adds behind the code's back: with -march=native GCC would contract a*b+c into
  # an FMA and the native build would compute other bits than the portable one (replays differ).
  target_compile_options(${target} PRIVATE -ffp-contract=off)
  if(HYSIM_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(HYSIM_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=${HYSIM_SANITIZE} -fno-omit-frame-pointer
                                             -fno-sanitize-recover=all)
    target_link_options(${target} PRIVATE -fsanitize=${HYSIM_SANITIZE})
  endif()
  if(HYSIM_NATIVE)
    target_compile_options(${target} PRIVATE -march=native)
  endif()
endfunction()

function(hysim_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  get_property(known GLOBAL PROPERTY HYSIM_MODULES)
  set(module_deps "")
  set(link_deps "")
  foreach(dep IN LISTS ARG_DEPENDS)
    if(dep MATCHES "^(base|physics|pathology|haptics|render|scenarios|engine)$")
      if(NOT dep IN_LIST known)
        message(FATAL_ERROR "hysim module '${name}' depends on module '${dep}', which is not defined "
                            "before it: the module graph must be a DAG declared in dependency order.")
      endif()
      list(APPEND module_deps ${dep})
      list(APPEND link_deps hysim::${dep})
    else()
      list(APPEND link_deps ${dep})
    endif()
  endforeach()
  add_library(hysim_${name} STATIC ${ARG_SOURCES})
  add_library(hysim::${name} ALIAS hysim_${name})
  target_include_directories(hysim_${name} PUBLIC "${PROJECT_SOURCE_DIR}")
  target_link_libraries(hysim_${name} PUBLIC ${link_deps})
  hysim_target_options(hysim_${name})
  set_property(GLOBAL APPEND PROPERTY HYSIM_MODULES ${name})
  string(REPLACE ";" "," module_deps_csv "${module_deps}")
  set_property(GLOBAL APPEND PROPERTY HYSIM_DAG_GRAPH "${name}=${module_deps_csv}")
endfunction()

# Runs the include check over the source tree at configure time (the same script runs as a test).
function(hysim_check_module_dag)
  get_property(graph GLOBAL PROPERTY HYSIM_DAG_GRAPH)
  set(HYSIM_DAG_SOURCE_DIR "${PROJECT_SOURCE_DIR}")
  set(HYSIM_DAG_GRAPH "${graph}")
  include(CheckModuleDag)
endfunction()
