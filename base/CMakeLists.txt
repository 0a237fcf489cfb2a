# The bottom of the module DAG: utilities every module may use and that depend on no hysim module
# (the error value, the PRNG, the state hash, JSON, how numbers are read, how output files are
# published). Besides the standard library it uses only nlohmann-json, a header-only package, so
# the leaves (physics, render) may depend on it. Every .cpp in this folder belongs to it.
file(GLOB base_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
hysim_add_module(base
  SOURCES ${base_sources}
  DEPENDS nlohmann_json::nlohmann_json)
