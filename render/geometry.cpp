#include "render/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/constants.hpp>
#include <glm/trigonometric.hpp>

namespace hysim::render {
namespace {

void push(SceneMesh& m, const glm::vec3& p, const glm::vec3& n, Tissue t) {
  m.positions_m.insert(m.positions_m.end(), {p.x, p.y, p.z});
  m.normals.insert(m.normals.end(), {n.x, n.y, n.z});
  m.tissue.push_back(t);
}

std::uint32_t index(std::size_t i) { return static_cast<std::uint32_t>(i); }

}  // namespace

void SceneMesh::add_ellipsoid(const glm::vec3& c, const glm::vec3& r, Tissue label, int rings, int segments) {
  const std::size_t base = vertex_count();
  const float pi = glm::pi<float>();
  for (int i = 0; i <= rings; ++i) {
    const float theta = pi * static_cast<float>(i) / static_cast<float>(rings);
    for (int j = 0; j <= segments; ++j) {
      const float phi = 2.0f * pi * static_cast<float>(j) / static_cast<float>(segments);
      const glm::vec3 u{std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
      push(*this, c + r * u, glm::normalize(u / r), label);
    }
  }
  const std::size_t stride = static_cast<std::size_t>(segments) + 1;
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      const std::size_t a = base + static_cast<std::size_t>(i) * stride + static_cast<std::size_t>(j);
      const std::size_t b = a + stride;
      indices.insert(indices.end(), {index(a), index(b), index(a + 1), index(a + 1), index(b), index(b + 1)});
    }
}

void SceneMesh::add_cylinder(const glm::vec3& a, const glm::vec3& b, float radius, Tissue label, int segments) {
  const std::size_t base = vertex_count();
  const glm::vec3 axis = glm::normalize(b - a);
  const glm::vec3 helper = std::abs(axis.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
  const glm::vec3 e1 = glm::normalize(glm::cross(axis, helper));
  const glm::vec3 e2 = glm::cross(axis, e1);
  for (int j = 0; j <= segments; ++j) {
    const float phi = 2.0f * glm::pi<float>() * static_cast<float>(j) / static_cast<float>(segments);
    const glm::vec3 n = std::cos(phi) * e1 + std::sin(phi) * e2;
    push(*this, a + radius * n, n, label);
    push(*this, b + radius * n, n, label);
  }
  for (int j = 0; j < segments; ++j) {
    const std::size_t k = base + 2 * static_cast<std::size_t>(j);
    indices.insert(indices.end(), {index(k), index(k + 2), index(k + 1), index(k + 1), index(k + 2), index(k + 3)});
  }
}

void SceneMesh::append(const SceneMesh& o) {
  const std::uint32_t shift = index(vertex_count());
  positions_m.insert(positions_m.end(), o.positions_m.begin(), o.positions_m.end());
  normals.insert(normals.end(), o.normals.begin(), o.normals.end());
  tissue.insert(tissue.end(), o.tissue.begin(), o.tissue.end());
  for (const std::uint32_t i : o.indices) indices.push_back(i + shift);
  ostia.insert(ostia.end(), o.ostia.begin(), o.ostia.end());
}

SceneMesh instrument_mesh(const Instrument& instrument) {
  SceneMesh m;
  if (instrument.kind == InstrumentKind::none) return m;
  // 5 Fr (1.67 mm) instrument in the working channel at 6 o'clock, 2.4 mm below the optic.
  const glm::vec3 channel{0.0f, -0.0024f, 0.0f};
  const float ext = instrument.extension_m;
  const glm::vec3 end = channel + glm::vec3(0, 0, ext);
  constexpr Tissue steel = Tissue::instrument;
  m.add_cylinder(channel, end, 0.00083f, steel, 20);
  m.add_ellipsoid(end, glm::vec3(0.00083f, 0.00083f, 0.0004f), steel, 8, 20);
  if (instrument.kind == InstrumentKind::grasper) {
    // Two jaws, each a slim rod opening symmetrically in the y-z plane.
    const float half = 0.5f * glm::radians(instrument.jaw_opening_deg);
    const float jaw = 0.0028f;
    for (const float side : {1.0f, -1.0f}) {
      const glm::vec3 tip = end + jaw * glm::vec3(0.0f, side * std::sin(half), std::cos(half));
      m.add_cylinder(end, tip, 0.00035f, steel, 12);
      m.add_ellipsoid(tip, glm::vec3(0.00035f), steel, 6, 12);
    }
  } else {
    // Resectoscope loop: two thin arms forward, then a semicircular wire loop across the view.
    const float loop_r = 0.0022f, wire = 0.00018f;
    const glm::vec3 centre = end + glm::vec3(0, 0, 0.003f);
    const glm::vec3 left = centre + glm::vec3(-loop_r, 0, 0), right = centre + glm::vec3(loop_r, 0, 0);
    m.add_cylinder(end, left, wire, steel, 8);
    m.add_cylinder(end, right, wire, steel, 8);
    constexpr int kSteps = 16;
    for (int i = 0; i < kSteps; ++i) {
      const float a0 = glm::pi<float>() * static_cast<float>(i) / kSteps;
      const float a1 = glm::pi<float>() * static_cast<float>(i + 1) / kSteps;
      const glm::vec3 p0 = centre + loop_r * glm::vec3(-std::cos(a0), -std::sin(a0), 0);
      const glm::vec3 p1 = centre + loop_r * glm::vec3(-std::cos(a1), -std::sin(a1), 0);
      m.add_cylinder(p0, p1, wire, steel, 8);
    }
  }
  return m;
}

SceneMesh scope_mesh() {
  SceneMesh m;
  m.add_cylinder({0, 0, -0.080f}, {0, 0, 0}, 0.0025f, Tissue::instrument, 24);
  m.add_ellipsoid({0, 0, 0}, glm::vec3(0.0025f, 0.0025f, 0.0008f), Tissue::instrument, 8, 24);
  return m;
}

SceneMesh make_cavity_phantom(const PhantomOptions& o) {
  SceneMesh m;
  const glm::vec3 radii{0.5f * o.width_m, 0.5f * o.depth_m, 0.5f * o.length_m};
  const glm::vec3 centre{0.0f, 0.0f, -0.5f * o.length_m};
  m.add_ellipsoid(centre, radii, Tissue::endometrium, o.rings, o.segments);
  // Ostia in the cornua: on the wall towards the fundus, left and right.
  for (const float side : {-1.0f, 1.0f}) {
    const glm::vec3 u = glm::normalize(glm::vec3(side * 0.62f, 0.0f, -0.78f));
    const glm::vec3 p = centre + radii * u;
    m.ostia.push_back(Ostium{{p.x, p.y, p.z}, 0.0018f});
  }
  return m;
}

void compute_vertex_normals(std::span<const float> p, std::span<const std::uint32_t> indices,
                            std::vector<float>& normals) {
  const std::size_t n = p.size() / 3, triangles = indices.size() / 3;
  const auto at = [&](std::uint32_t v) { return glm::vec3(p[3 * v], p[3 * v + 1], p[3 * v + 2]); };
  const auto get = [](const std::vector<float>& a, std::uint32_t v) {
    return glm::vec3(a[3 * v], a[3 * v + 1], a[3 * v + 2]);
  };
  const auto add = [](std::vector<float>& a, std::uint32_t v, const glm::vec3& x) {
    for (int k = 0; k < 3; ++k) a[3 * v + static_cast<std::size_t>(k)] += x[k];
  };
  const auto normalise = [n](std::vector<float>& a) {
    for (std::size_t v = 0; v < n; ++v) {
      const glm::vec3 x(a[3 * v], a[3 * v + 1], a[3 * v + 2]);
      const float len = glm::length(x);
      const glm::vec3 u = len > 0.0f ? x / len : glm::vec3(0.0f, 0.0f, 1.0f);
      for (int k = 0; k < 3; ++k) a[3 * v + static_cast<std::size_t>(k)] = u[k];
    }
  };
  const auto corner = [&](std::size_t t, int k) { return indices[3 * t + static_cast<std::size_t>(k)]; };
  std::vector<glm::vec3> face(triangles);  // each triangle's cross product: normal times twice its area
  for (std::size_t t = 0; t < triangles; ++t)
    face[t] = glm::cross(at(corner(t, 1)) - at(corner(t, 0)), at(corner(t, 2)) - at(corner(t, 0)));
  // Area-weighted: the sum of each incident triangle's cross product.
  const auto area_weighted = [&](const std::vector<float>* sign) {
    normals.assign(3 * n, 0.0f);
    for (std::size_t t = 0; t < triangles; ++t)
      for (int k = 0; k < 3; ++k) add(normals, corner(t, k), sign ? (*sign)[t] * face[t] : face[t]);
    normalise(normals);
  };
  area_weighted(nullptr);
  // Folds show as a triangle whose corner normals are more than 90 deg apart (the interpolated
  // normal passes through zero); without one, the area-weighted normals are kept.
  constexpr std::uint8_t kSuspect = 5;
  std::vector<std::uint8_t> level(n, 0);  // kSuspect at such corners, one less per ring around them
  bool any = false;
  for (std::size_t t = 0; t < triangles; ++t) {
    const glm::vec3 a = get(normals, corner(t, 0)), b = get(normals, corner(t, 1)), c = get(normals, corner(t, 2));
    if (std::min({glm::dot(a, b), glm::dot(b, c), glm::dot(c, a)}) >= 0.0f) continue;
    for (int k = 0; k < 3; ++k) level[corner(t, k)] = kSuspect;
    any = true;
  }
  if (!any) return;
  for (std::uint8_t l = kSuspect; l > 1; --l)
    for (std::size_t t = 0; t < triangles; ++t)
      if (std::max({level[corner(t, 0)], level[corner(t, 1)], level[corner(t, 2)]}) >= l)
        for (int k = 0; k < 3; ++k)
          level[corner(t, k)] = std::max(level[corner(t, k)], static_cast<std::uint8_t>(l - 1));
  // The surface's orientation at large about them: the normals averaged twice over each vertex's
  // neighbours (the first pass out to 3 rings, the second to 2, which only needs the first's).
  // A triangle facing against it has been turned over (a crumpled sliver) and counts with its
  // normal reversed.
  std::vector<float> reference = normals, sum;
  for (std::uint8_t needed : {std::uint8_t{2}, std::uint8_t{3}}) {
    sum = reference;
    for (std::size_t t = 0; t < triangles; ++t)
      for (int a = 0; a < 3; ++a)
        if (level[corner(t, a)] >= needed)
          for (int b = 0; b < 3; ++b)
            if (a != b) add(sum, corner(t, a), get(reference, corner(t, b)));
    for (std::uint32_t v = 0; v < n; ++v) {
      if (level[v] < needed) continue;
      const glm::vec3 x = get(sum, v);
      const float len = glm::length(x);
      const glm::vec3 u = len > 0.0f ? x / len : glm::vec3(0.0f, 0.0f, 1.0f);
      for (int k = 0; k < 3; ++k) reference[3 * v + static_cast<std::size_t>(k)] = u[k];
    }
  }
  std::vector<float> sign(triangles, 1.0f);
  bool folded = false;
  for (std::size_t t = 0; t < triangles; ++t) {
    if (std::min({level[corner(t, 0)], level[corner(t, 1)], level[corner(t, 2)]}) < 4) continue;
    const glm::vec3 large = get(reference, corner(t, 0)) + get(reference, corner(t, 1)) + get(reference, corner(t, 2));
    if (glm::dot(face[t], large) < 0.0f) {
      sign[t] = -1.0f;
      folded = true;
    }
  }
  if (!folded) return;
  area_weighted(&sign);
  // The crumpled patch itself: the corners of every turned-over triangle and of the triangles
  // around them take the large-scale normal, so the creases of the crumple do not shade as a star.
  std::vector<std::uint8_t> crumpled(n, 0);
  for (std::size_t t = 0; t < triangles; ++t)
    if (sign[t] < 0.0f)
      for (int k = 0; k < 3; ++k) crumpled[corner(t, k)] = 1;
  std::vector<std::uint8_t> patch = crumpled;
  for (std::size_t t = 0; t < triangles; ++t)
    if (crumpled[corner(t, 0)] != 0 || crumpled[corner(t, 1)] != 0 || crumpled[corner(t, 2)] != 0)
      for (int k = 0; k < 3; ++k) patch[corner(t, k)] = 1;
  for (std::uint32_t v = 0; v < n; ++v)
    if (patch[v] != 0)
      for (int k = 0; k < 3; ++k)
        normals[3 * v + static_cast<std::size_t>(k)] = reference[3 * v + static_cast<std::size_t>(k)];
}

bool closed_oriented(std::span<const std::uint32_t> indices) {
  if (indices.empty() || indices.size() % 3 != 0) return false;
  std::vector<std::uint64_t> edges;
  edges.reserve(indices.size());
  const auto key = [](std::uint32_t a, std::uint32_t b) { return (static_cast<std::uint64_t>(a) << 32) | b; };
  for (std::size_t t = 0; t < indices.size(); t += 3)
    for (std::size_t k = 0; k < 3; ++k) edges.push_back(key(indices[t + k], indices[t + (k + 1) % 3]));
  std::sort(edges.begin(), edges.end());
  if (std::adjacent_find(edges.begin(), edges.end()) != edges.end()) return false;  // an edge twice one way
  for (const std::uint64_t e : edges) {
    const auto a = static_cast<std::uint32_t>(e >> 32), b = static_cast<std::uint32_t>(e & 0xffffffffu);
    if (a == b || !std::binary_search(edges.begin(), edges.end(), key(b, a))) return false;
  }
  return true;
}

double winding_number(std::span<const float> p, std::span<const std::uint32_t> indices, const glm::vec3& point_m) {
  // Van Oosterom and Strackee's signed solid angle of each triangle, in double precision.
  const auto rel = [&](std::uint32_t v) {
    return glm::dvec3(p[3 * v], p[3 * v + 1], p[3 * v + 2]) - glm::dvec3(point_m);
  };
  double sum = 0.0;
  for (std::size_t t = 0; t + 2 < indices.size(); t += 3) {
    const glm::dvec3 a = rel(indices[t]), b = rel(indices[t + 1]), c = rel(indices[t + 2]);
    const double la = glm::length(a), lb = glm::length(b), lc = glm::length(c);
    const double num = glm::dot(a, glm::cross(b, c));
    const double den = la * lb * lc + glm::dot(a, b) * lc + glm::dot(a, c) * lb + glm::dot(b, c) * la;
    sum += 2.0 * std::atan2(num, den);
  }
  return sum / (4.0 * glm::pi<double>());
}

double signed_volume_m3(std::span<const float> p, std::span<const std::uint32_t> indices) {
  const auto at = [&](std::uint32_t v) { return glm::dvec3(p[3 * v], p[3 * v + 1], p[3 * v + 2]); };
  double six = 0.0;
  for (std::size_t t = 0; t + 2 < indices.size(); t += 3)
    six += glm::dot(at(indices[t]), glm::cross(at(indices[t + 1]), at(indices[t + 2])));
  return six / 6.0;
}

}  // namespace hysim::render
