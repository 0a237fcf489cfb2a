# Every .cpp in this folder belongs to the module; DEPENDS is its declared edge set in the DAG.
file(GLOB pathology_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
hysim_add_module(pathology
  SOURCES ${pathology_sources}
  DEPENDS base physics Eigen3::Eigen OpenMeshCore)
