#include "physics/material.hpp"

#include <cmath>

namespace hysim::physics {

namespace {
constexpr MaterialPreset kPresets[kMaterialCount] = {
    {"endometrium", 20.0e3, 1050.0, 0.1, 13.0e3, 26.0e3, "shear-wave elastography, Du et al., Int J Gen Med 2021"},
    {"myometrium", 60.0e3, 1050.0, 0.1, 30.0e3, 90.0e3, "ex vivo dynamic testing, Kiss et al., Phys Med Biol 2006"},
    {"myoma", 150.0e3, 1100.0, 0.1, 60.0e3, 220.0e3, "ex vivo dynamic testing, Kiss et al., Phys Med Biol 2006"},
    {"polyp", 16.0e3, 1030.0, 0.1, 8.0e3, 24.0e3, "shear-wave elastography, Du et al., Int J Gen Med 2021"},
};
}  // namespace

const MaterialPreset& preset(Material material) { return kPresets[static_cast<std::size_t>(material)]; }

double lattice_spring_stiffness(Material material, double length_m) {
  return preset(material).youngs_modulus_pa * length_m;
}

double spring_damping(Material material, double k, double ma, double mb) {
  const double mu = ma * mb / (ma + mb);
  return 2.0 * preset(material).damping_ratio * std::sqrt(k * mu);
}

double node_mass(Material material, double volume_m3) { return preset(material).density_kg_m3 * volume_m3; }

}  // namespace hysim::physics
