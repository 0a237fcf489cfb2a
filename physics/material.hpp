// Tissue material presets with units and sources, and the mapping from Young's modulus to the
// stiffness of one lattice spring.
#pragma once

#include "physics/model.hpp"

namespace hysim::physics {

struct MaterialPreset {
  const char* name;
  double youngs_modulus_pa;  //!< E [Pa]
  double density_kg_m3;      //!< rho [kg/m^3]
  double damping_ratio;      //!< fraction of critical damping given to each spring's dashpot [-]
};

//! Literature values (../shared/clinical-facts.md): endometrium 13-26 kPa (shear-wave elastography,
//! Du et al. 2021), myometrium 30-90 kPa and leiomyoma 60-220 kPa (Kiss et al. 2006, ex vivo),
//! polyp 16 +- 8 kPa (Du et al. 2021); soft-tissue density about 1050 kg/m^3.
const MaterialPreset& preset(Material material);

//! Stiffness [N/m] of one spring of rest length h [m] standing for tissue of modulus E: k = E * h.
//! With about four springs per node this gives sum_j k_ij = 4 E h (shared/notes/physics-budget.md).
//! Zero-length springs use the given characteristic length instead of their rest length.
double lattice_spring_stiffness(Material material, double length_m);

}  // namespace hysim::physics
