// AABB-tree closest point and ray queries (see mesh_query.hpp).
#include "pathology/mesh_query.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace hysim::pathology {
namespace {

// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection 5.1.5); `feature`
// returns 0..2 for vertex a,b,c, 3..5 for edge ab, bc, ca, 6 for the face.
Vec3 closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, int& feature) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return feature = 0, a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return feature = 1, b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return feature = 3, a + ab * (d1 / (d1 - d3));
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return feature = 2, c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return feature = 5, a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return feature = 4, b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double denom = 1.0 / (va + vb + vc);
  feature = 6;
  return a + ab * (vb * denom) + ac * (vc * denom);
}

double box_distance2(const Eigen::AlignedBox3d& box, const Vec3& p) { return box.squaredExteriorDistance(p); }

}  // namespace

double ray_triangle(const Vec3& origin, const Vec3& direction, const Vec3& a, const Vec3& b, const Vec3& c) {
  constexpr double miss = std::numeric_limits<double>::quiet_NaN();
  const Vec3 e1 = b - a, e2 = c - a;
  const Vec3 pv = direction.cross(e2);
  const double det = e1.dot(pv);
  if (std::abs(det) < 1e-300) return miss;
  const Vec3 tv = origin - a;
  const double u = tv.dot(pv) / det;
  if (u < 0 || u > 1) return miss;
  const Vec3 qv = tv.cross(e1);
  const double v = direction.dot(qv) / det;
  if (v < 0 || u + v > 1) return miss;
  return e2.dot(qv) / det;
}

MeshQuery::MeshQuery(const TriangleMesh& mesh) : vertices_(mesh.vertices_m), tris_(mesh.triangles) {
  const std::size_t nt = tris_.size();
  face_normal_.resize(nt);
  vertex_pseudo_.assign(vertices_.size(), Vec3::Zero());
  edge_pseudo_.resize(nt);
  // Edge pseudonormals: the sum of the face normals on each undirected edge, grouped by sorting.
  struct EdgeUse {
    std::uint64_t key;
    std::uint32_t slot;  // 3 * triangle + k
  };
  std::vector<EdgeUse> uses(3 * nt);
  auto key = [](std::uint32_t a, std::uint32_t b) {
    return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
  };
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& tri = tris_[t];
    const Vec3 n = (vertices_[tri[1]] - vertices_[tri[0]]).cross(vertices_[tri[2]] - vertices_[tri[0]]);
    const double len = n.norm();
    face_normal_[t] = len > 0 ? Vec3(n / len) : Vec3::Zero();
    for (std::size_t k = 0; k < 3; ++k) {
      const Vec3 e1 = vertices_[tri[(k + 1) % 3]] - vertices_[tri[k]];
      const Vec3 e2 = vertices_[tri[(k + 2) % 3]] - vertices_[tri[k]];
      const double denom = e1.norm() * e2.norm();
      const double angle = denom > 0 ? std::acos(std::clamp(e1.dot(e2) / denom, -1.0, 1.0)) : 0.0;
      vertex_pseudo_[tri[k]] += angle * face_normal_[t];
      uses[3 * t + k] = {key(tri[k], tri[(k + 1) % 3]), static_cast<std::uint32_t>(3 * t + k)};
    }
  }
  std::sort(uses.begin(), uses.end(),
            [](const EdgeUse& x, const EdgeUse& y) { return x.key != y.key ? x.key < y.key : x.slot < y.slot; });
  for (std::size_t i = 0; i < uses.size();) {
    std::size_t j = i;
    Vec3 sum = Vec3::Zero();
    for (; j < uses.size() && uses[j].key == uses[i].key; ++j) sum += face_normal_[uses[j].slot / 3];
    for (std::size_t u = i; u < j; ++u) edge_pseudo_[uses[u].slot / 3][uses[u].slot % 3] = sum;
    i = j;
  }
  items_.resize(nt);
  std::iota(items_.begin(), items_.end(), 0u);
  // Per-triangle boxes and (3x) centroids, computed once for the whole tree build.
  tri_box_.resize(nt);
  centre_.resize(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& tri = tris_[t];
    tri_box_[t] = Eigen::AlignedBox3d(vertices_[tri[0]]);
    tri_box_[t].extend(vertices_[tri[1]]).extend(vertices_[tri[2]]);
    centre_[t] = vertices_[tri[0]] + vertices_[tri[1]] + vertices_[tri[2]];
  }
  nodes_.reserve(2 * nt + 1);
  nodes_.push_back({});
  if (nt > 0) build(0, 0, static_cast<std::uint32_t>(nt));
  tri_box_ = {};
  centre_ = {};
}

void MeshQuery::build(std::uint32_t node, std::uint32_t begin, std::uint32_t end) {
  Eigen::AlignedBox3d box;
  for (std::uint32_t k = begin; k < end; ++k) box.extend(tri_box_[items_[k]]);
  nodes_[node].box = box;
  if (end - begin <= 4) {
    nodes_[node].left = begin;
    nodes_[node].count = end - begin;
    return;
  }
  Eigen::Index axis = 0;
  box.diagonal().maxCoeff(&axis);
  const std::uint32_t mid = begin + (end - begin) / 2;
  // Median split on the axis; ties by index, so the tree does not depend on the library's sort.
  std::nth_element(items_.begin() + begin, items_.begin() + mid, items_.begin() + end,
                   [&](std::uint32_t x, std::uint32_t y) {
                     const double cx = centre_[x][axis], cy = centre_[y][axis];
                     return cx != cy ? cx < cy : x < y;
                   });
  const auto left = static_cast<std::uint32_t>(nodes_.size());
  nodes_.push_back({});
  nodes_.push_back({});
  nodes_[node].left = left;
  nodes_[node].count = 0;
  build(left, begin, mid);
  build(left + 1, mid, end);
}

MeshQuery::Closest MeshQuery::closest(const Vec3& x) const {
  Closest best;
  double best_d2 = std::numeric_limits<double>::infinity();
  int best_feature = 6;
  std::uint32_t stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (box_distance2(node.box, x) >= best_d2) continue;
    if (node.count > 0) {
      for (std::uint32_t k = node.left; k < node.left + node.count; ++k) {
        const auto t = items_[k];
        int feature = 6;
        const Vec3 c =
            closest_on_triangle(x, vertices_[tris_[t][0]], vertices_[tris_[t][1]], vertices_[tris_[t][2]], feature);
        const double d2 = (c - x).squaredNorm();
        if (d2 < best_d2) {
          best_d2 = d2;
          best.point = c;
          best.triangle = t;
          best_feature = feature;
        }
      }
    } else {
      // Visit the nearer child first.
      const std::uint32_t a = node.left, b = node.left + 1;
      const bool a_first = box_distance2(nodes_[a].box, x) <= box_distance2(nodes_[b].box, x);
      stack[top++] = a_first ? b : a;
      stack[top++] = a_first ? a : b;
    }
  }
  best.distance_m = std::sqrt(best_d2);
  Vec3 pseudo;
  const auto& tri = tris_[best.triangle];
  if (best_feature < 3) {
    pseudo = vertex_pseudo_[tri[static_cast<std::size_t>(best_feature)]];
  } else if (best_feature < 6) {
    pseudo = edge_pseudo_[best.triangle][static_cast<std::size_t>(best_feature - 3)];
  } else {
    pseudo = face_normal_[best.triangle];
  }
  best.signed_distance_m = (x - best.point).dot(pseudo) < 0 ? -best.distance_m : best.distance_m;
  return best;
}

std::size_t MeshQuery::crossings(const Vec3& origin, const Vec3& direction) const {
  std::size_t count = 0;
  const Vec3 inv(1.0 / direction.x(), 1.0 / direction.y(), 1.0 / direction.z());
  std::uint32_t stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    double lo = 0.0, hi = std::numeric_limits<double>::infinity();
    bool miss = false;
    for (int k = 0; k < 3 && !miss; ++k) {
      double t0 = (node.box.min()[k] - origin[k]) * inv[k];
      double t1 = (node.box.max()[k] - origin[k]) * inv[k];
      if (t0 > t1) std::swap(t0, t1);
      lo = std::max(lo, t0);
      hi = std::min(hi, t1);
      miss = lo > hi;
    }
    if (miss) continue;
    if (node.count > 0) {
      for (std::uint32_t k = node.left; k < node.left + node.count; ++k) {
        const auto& tri = tris_[items_[k]];
        if (ray_triangle(origin, direction, vertices_[tri[0]], vertices_[tri[1]], vertices_[tri[2]]) > 0) ++count;
      }
    } else {
      stack[top++] = node.left;
      stack[top++] = node.left + 1;
    }
  }
  return count;
}

bool MeshQuery::inside(const Vec3& x) const {
  if (tris_.empty()) return false;
  int odd = 0;
  for (const Vec3& d : {Vec3(0.5773, 0.5774, 0.5775), Vec3(-0.6123, 0.3311, 0.7179), Vec3(0.2113, -0.8871, -0.4101)})
    odd += static_cast<int>(crossings(x, d) % 2);
  return odd >= 2;
}

std::optional<MeshQuery::Hit> MeshQuery::ray(const Vec3& origin, const Vec3& direction, double t_min,
                                             double t_max) const {
  std::optional<Hit> hit;
  if (tris_.empty()) return hit;
  const Vec3 inv(1.0 / direction.x(), 1.0 / direction.y(), 1.0 / direction.z());
  auto slab = [&](const Eigen::AlignedBox3d& box, double limit) {
    double lo = t_min, hi = limit;
    for (int k = 0; k < 3; ++k) {
      double t0 = (box.min()[k] - origin[k]) * inv[k];
      double t1 = (box.max()[k] - origin[k]) * inv[k];
      if (std::isnan(t0) || std::isnan(t1)) {  // parallel ray on the slab's boundary
        if (origin[k] < box.min()[k] || origin[k] > box.max()[k]) return false;
        continue;
      }
      if (t0 > t1) std::swap(t0, t1);
      lo = std::max(lo, t0);
      hi = std::min(hi, t1);
      if (lo > hi) return false;
    }
    return true;
  };
  double limit = t_max;
  std::uint32_t stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (!slab(node.box, limit)) continue;
    if (node.count > 0) {
      for (std::uint32_t k = node.left; k < node.left + node.count; ++k) {
        const auto t = items_[k];
        const double s =
            ray_triangle(origin, direction, vertices_[tris_[t][0]], vertices_[tris_[t][1]], vertices_[tris_[t][2]]);
        if (s > t_min && s < limit) {
          limit = s;
          hit = Hit{s, t};
        }
      }
    } else {
      stack[top++] = node.left;
      stack[top++] = node.left + 1;
    }
  }
  return hit;
}

}  // namespace hysim::pathology
