hysim_add_module(scenarios
  SOURCES seed.cpp
  DEPENDS physics pathology haptics tomlplusplus::tomlplusplus)
