# Every .cpp but main.cpp belongs to the library; main.cpp is the `hysim` executable.
file(GLOB engine_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
list(REMOVE_ITEM engine_sources "${CMAKE_CURRENT_SOURCE_DIR}/main.cpp")
# libpq: a training centre's shared history on a PostgreSQL server (engine/history_postgres.cpp).
pkg_check_modules(LIBPQ QUIET IMPORTED_TARGET GLOBAL libpq)
if(NOT LIBPQ_FOUND)
  hysim_missing("libpq (the PostgreSQL client library)" libpq-dev)
endif()
hysim_add_module(engine
  SOURCES ${engine_sources}
  DEPENDS base physics pathology haptics render scenarios CLI11::CLI11 SQLite::SQLite3 PkgConfig::LIBPQ)
add_dependencies(hysim_engine hysim_version_header)
# The case library the window's start screen lists (engine/trainee_ui.cpp); $HYSIM_CASE_DIR overrides at run time.
target_compile_definitions(hysim_engine PRIVATE HYSIM_CASE_LIBRARY_DIR="${PROJECT_SOURCE_DIR}/scenarios/cases")
target_include_directories(hysim_engine PUBLIC "${HYSIM_GENERATED_DIR}")

add_executable(hysim main.cpp)
target_link_libraries(hysim PRIVATE hysim::engine)
hysim_target_options(hysim)

# The include check over the whole tree, after every module has declared its DEPENDS.
hysim_check_module_dag()

# The built-in case of `hysim run` without --case is the library's random.toml, compiled in.
file(READ "${PROJECT_SOURCE_DIR}/scenarios/cases/random.toml" HYSIM_DEFAULT_CASE_TEXT)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/scenarios/cases/random.toml")
file(CONFIGURE OUTPUT "${HYSIM_GENERATED_DIR}/hysim/default_case.hpp" CONTENT
"// Generated from scenarios/cases/random.toml by engine/CMakeLists.txt; do not edit.
#pragma once
namespace hysim::engine {
inline constexpr const char* kDefaultCaseName = \"random.toml\";
inline constexpr const char* kDefaultCaseText = R\"hysimcase(@HYSIM_DEFAULT_CASE_TEXT@)hysimcase\";
}  // namespace hysim::engine
" @ONLY)

# The case template's comments go into every case `hysim edit --save` writes: compiled in.
file(READ "${PROJECT_SOURCE_DIR}/scenarios/cases/TEMPLATE.toml" HYSIM_CASE_TEMPLATE_TEXT)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/scenarios/cases/TEMPLATE.toml")
file(CONFIGURE OUTPUT "${HYSIM_GENERATED_DIR}/hysim/case_template.hpp" CONTENT
"// Generated from scenarios/cases/TEMPLATE.toml by engine/CMakeLists.txt; do not edit.
#pragma once
namespace hysim::engine {
inline constexpr const char* kCaseTemplateText = R\"hysimcase(@HYSIM_CASE_TEMPLATE_TEXT@)hysimcase\";
}  // namespace hysim::engine
" @ONLY)
