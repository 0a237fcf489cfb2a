# Every .cpp in this folder belongs to the module; DEPENDS is its declared edge set in the DAG.
file(GLOB scenarios_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
hysim_add_module(scenarios
  SOURCES ${scenarios_sources}
  DEPENDS base physics pathology haptics tomlplusplus::tomlplusplus)
