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
  double range_lo_pa;        //!< lower end of the published range of E [Pa]
  double range_hi_pa;        //!< upper end of the published range of E [Pa]
  const char* source;        //!< where E comes from
};

//! Literature values (../shared/clinical-facts.md): endometrium 13-26 kPa (shear-wave elastography,
//! Du et al. 2021), myometrium 30-90 kPa and leiomyoma 60-220 kPa (Kiss et al. 2006, ex vivo),
//! polyp 16 +- 8 kPa (Du et al. 2021); soft-tissue density about 1050 kg/m^3, a fibrotic myoma a
//! little denser. The defaults sit inside the ranges: myoma/myometrium = 2.5 (contrast 1.3-2.3 in
//! elastography, ex vivo ranges overlap), myoma/polyp = 9.4.
const MaterialPreset& preset(Material material);

//! Stiffness [N/m] of one spring of rest length h [m] standing for tissue of modulus E: k = E * h.
//! A cubic lattice of spacing h under uniaxial stress sigma carries sigma h^2 per spring and
//! stretches each by h sigma / E, so k = E h^2 / h = E h (Poisson effects ignored; shear/diagonal
//! springs add some stiffness, which the probe test measures rather than assumes).
//! With about four springs per node this gives sum_j k_ij = 4 E h (shared/notes/physics-budget.md).
//! Zero-length springs use the given characteristic length instead of their rest length.
double lattice_spring_stiffness(Material material, double length_m);

//! Dashpot [N·s/m] for a spring of stiffness k [N/m] between masses m_a, m_b [kg] at the material's
//! damping ratio zeta: c = 2 zeta sqrt(k mu), mu = m_a m_b / (m_a + m_b) the reduced mass.
double spring_damping(Material material, double stiffness_n_per_m, double mass_a_kg, double mass_b_kg);

//! Mass [kg] of a node standing for volume V [m^3] of the material: rho V.
double node_mass(Material material, double volume_m3);

}  // namespace hysim::physics
