// Hand-made meshes for the pathology tests (see shapes.hpp).
#include "pathology/support/shapes.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

namespace hysim::pathology::testing {

TriangleMesh box_mesh(const Vec3& lo, const Vec3& hi) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) {
    m.vertices_m.emplace_back((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(), (i & 4) ? hi.z() : lo.z());
  }
  // Quads listed counter-clockwise seen from outside.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.triangles.push_back(
        {static_cast<std::uint32_t>(q[0]), static_cast<std::uint32_t>(q[1]), static_cast<std::uint32_t>(q[2])});
    m.triangles.push_back(
        {static_cast<std::uint32_t>(q[0]), static_cast<std::uint32_t>(q[2]), static_cast<std::uint32_t>(q[3])});
  }
  return m;
}

TriangleMesh tetra_mesh() {
  TriangleMesh m;
  m.vertices_m = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return m;
}

TriangleMesh open_cylinder(double r, double h, int segments, int rings) {
  TriangleMesh m;
  for (int k = 0; k < rings; ++k) {
    for (int i = 0; i < segments; ++i) {
      const double phi = 2.0 * std::numbers::pi * i / segments;
      m.vertices_m.emplace_back(r * std::cos(phi), r * std::sin(phi), h * k / (rings - 1));
    }
  }
  auto id = [&](int k, int i) { return static_cast<std::uint32_t>(k * segments + (i % segments)); };
  for (int k = 0; k + 1 < rings; ++k) {
    for (int i = 0; i < segments; ++i) {
      m.triangles.push_back({id(k, i), id(k, i + 1), id(k + 1, i + 1)});
      m.triangles.push_back({id(k, i), id(k + 1, i + 1), id(k + 1, i)});
    }
  }
  return m;
}

TriangleMesh uv_sphere(const Vec3& c, double r, int rings, int segments) {
  TriangleMesh m;
  m.vertices_m.push_back(c + Vec3(0, 0, -r));
  for (int k = 1; k < rings; ++k) {
    const double theta = std::numbers::pi * k / rings;
    for (int i = 0; i < segments; ++i) {
      const double phi = 2.0 * std::numbers::pi * i / segments;
      m.vertices_m.push_back(
          c + r * Vec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), -std::cos(theta)));
    }
  }
  m.vertices_m.push_back(c + Vec3(0, 0, r));
  const auto top = static_cast<std::uint32_t>(m.vertices_m.size() - 1);
  auto id = [&](int k, int i) { return static_cast<std::uint32_t>(1 + (k - 1) * segments + (i % segments)); };
  for (int i = 0; i < segments; ++i) m.triangles.push_back({0, id(1, i + 1), id(1, i)});
  for (int k = 1; k + 1 < rings; ++k) {
    for (int i = 0; i < segments; ++i) {
      m.triangles.push_back({id(k, i), id(k, i + 1), id(k + 1, i + 1)});
      m.triangles.push_back({id(k, i), id(k + 1, i + 1), id(k + 1, i)});
    }
  }
  for (int i = 0; i < segments; ++i) m.triangles.push_back({id(rings - 1, i), id(rings - 1, i + 1), top});
  return m;
}

TriangleMesh concat(const TriangleMesh& a, const TriangleMesh& b) {
  TriangleMesh m = a;
  const auto offset = static_cast<std::uint32_t>(a.vertices_m.size());
  m.vertices_m.insert(m.vertices_m.end(), b.vertices_m.begin(), b.vertices_m.end());
  for (const Triangle& t : b.triangles) m.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  return m;
}

}  // namespace hysim::pathology::testing
