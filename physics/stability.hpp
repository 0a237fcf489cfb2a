// The stable explicit step, derived from the model: a per-node Gershgorin bound on the largest
// eigenfrequency of M^-1 K (with the dashpots of M^-1 C), and the selective mass scaling that lets the
// whole scene run at the tick's substep without making soft regions substep for a stiff one.
#pragma once

#include <cstddef>

#include "physics/model.hpp"

namespace hysim::physics {

//! Gershgorin row sums of one node [N/m], [N·s/m]: sum_j k_ij (diagonal) + sum_{j free} k_ij
//! (off-diagonal, fixed neighbours have no row), likewise for dashpots.
struct NodeRow {
  double stiffness_n_per_m = 0.0;
  double damping_n_s_per_m = 0.0;
};

//! Critical step [s] of symplectic Euler / velocity Verlet for a node of mass m [kg] with row sums R, C
//! and mass damping alpha [1/s]: the largest h with (R/m) h^2 + 2 h (C/m + alpha) < 4.
//! Without damping this is sqrt(4 m / R) = 2/omega_max (Gershgorin omega_max^2 = R/m).
double critical_step(double mass_kg, const NodeRow& row, double alpha_per_s);

//! Smallest mass [kg] for which step h [s] is stable with rows R, C and alpha; the inverse of critical_step.
double stable_mass(double h_s, const NodeRow& row, double alpha_per_s);

//! Smallest per-node critical step of the model with physical masses, safety 1 [s].
double critical_step(const Model& model);

//! Fills critical_step_s, step_inv_mass, gravity_scale, substep_s, substeps_per_tick and regions.
Status plan_steps(Model& model);

}  // namespace hysim::physics
