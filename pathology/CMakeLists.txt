hysim_add_module(pathology
  SOURCES random.cpp
  DEPENDS physics Eigen3::Eigen OpenMeshCore)
