# The bottom of the module DAG: utilities every module may use and that depend on no hysim module
# (how numbers are read, how output files are published). Every .cpp in this folder belongs to it.
file(GLOB base_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
hysim_add_module(base
  SOURCES ${base_sources}
  DEPENDS)
