// Regular lattices built by physics itself: the block `hysim bench physics` probes for its
// force-displacement curve, which the haptic tests also check against analytic results.
#pragma once

#include <cstdint>
#include <vector>

#include "physics/model.hpp"

namespace hysim::physics {

//! A box lattice of nx * ny * nz nodes with axis springs, optionally face diagonals.
struct BlockSpec {
  int nx = 10, ny = 10, nz = 10;  //!< nodes per axis, >= 2
  double spacing_m = 1.0e-3;      //!< lattice spacing h [m]
  Material material = Material::myometrium;
  bool diagonals = true;    //!< face-diagonal (shear) springs in every axis plane
  bool fix_bottom = true;   //!< the z = 0 layer is fixed
  bool top_surface = true;  //!< collision + pressure triangles on the top face (normal -z)
};
//! Nodes carry rho h^3, springs k = E L and dashpots at the material's damping ratio.
ModelBuilder make_block(const BlockSpec& spec);

//! A spring between two built nodes i, j (positions p, masses, materials per node): rest length from
//! their positions, material the stiffer end's (a pathology's inside it, the wall's where it meets
//! the wall), k = E L, dashpot at the material's damping ratio.
void add_lattice_spring(ModelBuilder& builder, const std::vector<Vec3>& p, const std::vector<double>& mass,
                        const std::vector<Material>& material, std::uint32_t i, std::uint32_t j, SpringKind kind);

//! Options the lattices and the stand-in cavity of the tests run with (1 ms tick, 1 substep, mass
//! scaling, damping, coupling and pathology contact stiffness).
SolverOptions default_scene_options();

}  // namespace hysim::physics
