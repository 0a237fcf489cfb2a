#include "physics/lattice.hpp"

#include <algorithm>
#include <vector>

#include "physics/material.hpp"

namespace hysim::physics {

namespace {

Material stiffer(Material a, Material b) { return preset(a).youngs_modulus_pa >= preset(b).youngs_modulus_pa ? a : b; }

}  // namespace

void add_lattice_spring(ModelBuilder& b, const std::vector<Vec3>& p, const std::vector<double>& mass,
                        const std::vector<Material>& mat, std::uint32_t i, std::uint32_t j, SpringKind kind) {
  const double len = (p[i] - p[j]).norm();
  const Material m = mat[i] == mat[j] ? mat[i] : stiffer(mat[i], mat[j]);
  const double k = lattice_spring_stiffness(m, len);
  b.add_spring({.a = i,
                .b = j,
                .rest_length_m = len,
                .stiffness_n_per_m = k,
                .damping_n_s_per_m = spring_damping(m, k, mass[i], mass[j]),
                .kind = kind,
                .material = m});
}

ModelBuilder make_block(const BlockSpec& s) {
  ModelBuilder b;
  const auto id = [&](int i, int j, int k) { return static_cast<std::uint32_t>((k * s.ny + j) * s.nx + i); };
  std::vector<Vec3> p;
  const double m = node_mass(s.material, s.spacing_m * s.spacing_m * s.spacing_m);
  for (int k = 0; k < s.nz; ++k)
    for (int j = 0; j < s.ny; ++j)
      for (int i = 0; i < s.nx; ++i) {
        p.emplace_back(s.spacing_m * i, s.spacing_m * j, s.spacing_m * k);
        const std::uint32_t n = b.add_node(p.back(), m, s.material);
        if (s.fix_bottom && k == 0) b.fix_node(n);
      }
  const std::vector<double> mass(p.size(), m);
  const std::vector<Material> mat(p.size(), s.material);
  for (int k = 0; k < s.nz; ++k)
    for (int j = 0; j < s.ny; ++j)
      for (int i = 0; i < s.nx; ++i) {
        const std::uint32_t n = id(i, j, k);
        if (i + 1 < s.nx) add_lattice_spring(b, p, mass, mat, n, id(i + 1, j, k), SpringKind::surface);
        if (j + 1 < s.ny) add_lattice_spring(b, p, mass, mat, n, id(i, j + 1, k), SpringKind::surface);
        if (k + 1 < s.nz) add_lattice_spring(b, p, mass, mat, n, id(i, j, k + 1), SpringKind::surface);
        if (!s.diagonals) continue;
        if (i + 1 < s.nx && j + 1 < s.ny) {
          add_lattice_spring(b, p, mass, mat, n, id(i + 1, j + 1, k), SpringKind::surface_shear);
          add_lattice_spring(b, p, mass, mat, id(i + 1, j, k), id(i, j + 1, k), SpringKind::surface_shear);
        }
        if (i + 1 < s.nx && k + 1 < s.nz) {
          add_lattice_spring(b, p, mass, mat, n, id(i + 1, j, k + 1), SpringKind::surface_shear);
          add_lattice_spring(b, p, mass, mat, id(i + 1, j, k), id(i, j, k + 1), SpringKind::surface_shear);
        }
        if (j + 1 < s.ny && k + 1 < s.nz) {
          add_lattice_spring(b, p, mass, mat, n, id(i, j + 1, k + 1), SpringKind::surface_shear);
          add_lattice_spring(b, p, mass, mat, id(i, j + 1, k), id(i, j, k + 1), SpringKind::surface_shear);
        }
      }
  if (s.top_surface) {
    // Top face, tissue below: normal (b-a)x(c-a) must point down (-z), into the tissue.
    const int k = s.nz - 1;
    for (int j = 0; j + 1 < s.ny; ++j)
      for (int i = 0; i + 1 < s.nx; ++i) {
        const std::uint32_t a = id(i, j, k), bx = id(i + 1, j, k), c = id(i + 1, j + 1, k), d = id(i, j + 1, k);
        b.add_triangle({.a = a, .b = c, .c = bx});
        b.add_triangle({.a = a, .b = d, .c = c});
      }
  }
  return b;
}

SolverOptions default_scene_options() {
  SolverOptions o;
  o.tick_s = 1.0e-3;
  o.substeps_per_tick = 1;
  o.mass_scaling = true;
  o.mass_damping_per_s = 150.0;
  o.coupling_stiffness_n_per_m = 600.0;
  o.pathology_contact_n_per_m = 200.0;
  return o;
}

}  // namespace hysim::physics
