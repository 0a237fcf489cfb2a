hysim_add_module(physics
  SOURCES model.cpp
  DEPENDS Eigen3::Eigen)
