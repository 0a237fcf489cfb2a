#include "physics/support/cavity.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "physics/material.hpp"

namespace hysim::physics {

CavityScene make_cavity(const CavitySpec& s) {
  CavityScene scene;
  ModelBuilder& b = scene.builder;
  const int per_layer = s.around * s.rings + 2;
  const auto ring_node = [&](int layer, int ring, int k) {
    return static_cast<std::uint32_t>(layer * per_layer + 2 + ring * s.around + ((k % s.around) + s.around) % s.around);
  };
  const auto pole = [&](int layer, int which) { return static_cast<std::uint32_t>(layer * per_layer + which); };

  // Unit directions on the ellipsoid per (ring, k): poles along z.
  std::vector<Vec3> dir(static_cast<std::size_t>(per_layer));
  dir[0] = Vec3(0, 0, -1);
  dir[1] = Vec3(0, 0, 1);
  for (int r = 0; r < s.rings; ++r)
    for (int k = 0; k < s.around; ++k) {
      const double theta = std::numbers::pi * (r + 1) / (s.rings + 1);  // from the -z pole
      const double phi = 2.0 * std::numbers::pi * k / s.around;
      dir[static_cast<std::size_t>(2 + r * s.around + k)] =
          Vec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), -std::cos(theta));
    }
  const double* ax = s.semi_axes_m;
  const auto surface = [&](const Vec3& d, double offset) {
    // Point of the ellipsoid grown by `offset` along its radial direction.
    const Vec3 e(ax[0] * d.x(), ax[1] * d.y(), ax[2] * d.z());
    return Vec3(e + offset * e.normalized());
  };

  // Pathology on the anterior (+y) wall at the equator; the plain wall point opposite it.
  const Vec3 centre_dir(0, 1, 0);
  const Vec3 centre = surface(centre_dir, 0.0);
  scene.pathology_normal = Vec3(0, -1, 0);
  scene.wall_point_m = surface(Vec3(0, -1, 0), 0.0);
  scene.wall_normal = Vec3(0, 1, 0);
  const Material path_mat = s.pathology == Pathology::polyp ? Material::polyp : Material::myoma;

  const std::size_t total = static_cast<std::size_t>(per_layer) * static_cast<std::size_t>(s.layers);
  std::vector<Vec3> p(total);
  std::vector<Material> mat(total, Material::myometrium);
  for (int layer = 0; layer < s.layers; ++layer)
    for (int i = 0; i < per_layer; ++i) {
      const double offset = s.wall_thickness_m * layer / (s.layers - 1);
      Vec3 x = surface(dir[static_cast<std::size_t>(i)], offset);
      Material m = layer == 0 ? Material::endometrium : Material::myometrium;
      const double dist = (surface(dir[static_cast<std::size_t>(i)], 0.0) - centre).norm();
      if (s.pathology != Pathology::none && dist < s.pathology_radius_m && layer < s.layers - 1) {
        // Bump into the cavity: a dome (myoma) or a narrower, taller finger (polyp); the inner layer
        // moves most, the wall layers behind it follow less and take the pathology's material.
        const double u = dist / s.pathology_radius_m;
        const double shape = s.pathology == Pathology::polyp ? std::exp(-4.0 * u * u) : std::sqrt(1.0 - u * u);
        const double fade = 1.0 - static_cast<double>(layer) / (s.layers - 1);
        x += scene.pathology_normal * (s.pathology_height_m * shape * fade);
        if (layer == 0 || (s.pathology == Pathology::myoma && layer == 1 && u < 0.8))
          m = path_mat;  // myoma reaches into the wall
      }
      p[static_cast<std::size_t>(layer * per_layer + i)] = x;
      mat[static_cast<std::size_t>(layer * per_layer + i)] = m;
    }
  if (s.pathology != Pathology::none)
    scene.pathology_apex_m = p[static_cast<std::size_t>(
        std::min_element(p.begin(), p.begin() + per_layer, [](const Vec3& l, const Vec3& r) { return l.y() > r.y(); }) -
        p.begin())];

  // Triangles of one layer (same topology in every layer); normal outward = into the tissue.
  std::vector<std::array<std::uint32_t, 3>> tris;
  for (int k = 0; k < s.around; ++k) {
    tris.push_back({pole(0, 0), ring_node(0, 0, k + 1), ring_node(0, 0, k)});
    tris.push_back({pole(0, 1), ring_node(0, s.rings - 1, k), ring_node(0, s.rings - 1, k + 1)});
  }
  for (int r = 0; r + 1 < s.rings; ++r)
    for (int k = 0; k < s.around; ++k) {
      const std::uint32_t a = ring_node(0, r, k), bb = ring_node(0, r, k + 1), c = ring_node(0, r + 1, k + 1),
                          d = ring_node(0, r + 1, k);
      tris.push_back({a, bb, c});
      tris.push_back({a, c, d});
    }
  // Orientation check on the first triangle: flip all if its normal points to the centre.
  {
    const auto& t = tris[static_cast<std::size_t>(2 * s.around)];
    const Vec3 n = (p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]);
    if (n.dot(p[t[0]]) < 0.0)
      for (auto& tri : tris) std::swap(tri[1], tri[2]);
  }

  // Node masses: rho * (a third of the adjacent triangle area) * layer spacing.
  const double spacing = s.wall_thickness_m / (s.layers - 1);
  std::vector<double> mass(total, 0.0);
  for (int layer = 0; layer < s.layers; ++layer)
    for (const auto& t : tris) {
      const std::uint32_t off = static_cast<std::uint32_t>(layer * per_layer);
      const double area = 0.5 * (p[t[1] + off] - p[t[0] + off]).cross(p[t[2] + off] - p[t[0] + off]).norm();
      for (const std::uint32_t v : t) mass[v + off] += node_mass(mat[v + off], area / 3.0 * spacing);
    }
  for (std::size_t i = 0; i < total; ++i) {
    const std::uint32_t n = b.add_node(p[i], mass[i], mat[i]);
    if (i >= static_cast<std::size_t>(per_layer) * static_cast<std::size_t>(s.layers - 1)) b.fix_node(n);
  }

  // Springs: every triangle edge and a shear diagonal per quad in each layer, radial springs and
  // radial diagonals between layers.
  for (int layer = 0; layer < s.layers; ++layer) {
    const bool inner = layer == 0;
    const SpringKind kind = inner ? SpringKind::organ_edge : SpringKind::surface;
    for (int k = 0; k < s.around; ++k) {
      add_lattice_spring(b, p, mass, mat, pole(layer, 0), ring_node(layer, 0, k), kind);
      add_lattice_spring(b, p, mass, mat, pole(layer, 1), ring_node(layer, s.rings - 1, k), kind);
    }
    for (int r = 0; r < s.rings; ++r)
      for (int k = 0; k < s.around; ++k) {
        add_lattice_spring(b, p, mass, mat, ring_node(layer, r, k), ring_node(layer, r, k + 1), kind);
        if (r + 1 < s.rings) {
          add_lattice_spring(b, p, mass, mat, ring_node(layer, r, k), ring_node(layer, r + 1, k), kind);
          add_lattice_spring(b, p, mass, mat, ring_node(layer, r, k), ring_node(layer, r + 1, k + 1), kind);
          add_lattice_spring(b, p, mass, mat, ring_node(layer, r, k + 1), ring_node(layer, r + 1, k),
                             SpringKind::surface_shear);
        }
      }
    if (layer + 1 == s.layers) continue;
    const std::uint32_t next = static_cast<std::uint32_t>(per_layer);
    for (int i = 0; i < per_layer; ++i) {
      const std::uint32_t a = static_cast<std::uint32_t>(layer * per_layer + i);
      add_lattice_spring(b, p, mass, mat, a, a + next, SpringKind::surface_skeleton);
    }
    for (int r = 0; r < s.rings; ++r)
      for (int k = 0; k < s.around; ++k) {
        const std::uint32_t a = ring_node(layer, r, k);
        add_lattice_spring(b, p, mass, mat, a, ring_node(layer + 1, r, k + 1), SpringKind::surface_shear);
        add_lattice_spring(b, p, mass, mat, ring_node(layer, r, k + 1), ring_node(layer + 1, r, k),
                           SpringKind::surface_shear);
        if (r + 1 < s.rings) {
          add_lattice_spring(b, p, mass, mat, a, ring_node(layer + 1, r + 1, k), SpringKind::surface_shear);
          add_lattice_spring(b, p, mass, mat, ring_node(layer, r + 1, k), ring_node(layer + 1, r, k),
                             SpringKind::surface_shear);
        }
      }
  }

  // Inner surface: pressure and collision; pathology triangles form surface group 1.
  for (const auto& t : tris) {
    const bool path =
        mat[t[0]] == path_mat && mat[t[1]] == path_mat && mat[t[2]] == path_mat && s.pathology != Pathology::none;
    b.add_triangle({.a = t[0], .b = t[1], .c = t[2], .surface_group = static_cast<std::uint8_t>(path ? 1 : 0)});
  }
  return scene;
}

}  // namespace hysim::physics
