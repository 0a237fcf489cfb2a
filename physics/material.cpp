#include "physics/material.hpp"

namespace hysim::physics {

namespace {
constexpr MaterialPreset kPresets[kMaterialCount] = {
    {"endometrium", 20.0e3, 1050.0, 0.1},
    {"myometrium", 60.0e3, 1050.0, 0.1},
    {"myoma", 150.0e3, 1100.0, 0.1},
    {"polyp", 16.0e3, 1030.0, 0.1},
};
}  // namespace

const MaterialPreset& preset(Material material) { return kPresets[static_cast<std::size_t>(material)]; }

double lattice_spring_stiffness(Material material, double length_m) {
  return preset(material).youngs_modulus_pa * length_m;
}

}  // namespace hysim::physics
