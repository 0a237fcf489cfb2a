#include "engine/visibility.hpp"

#include <algorithm>
#include <cmath>

namespace hysim::engine {

namespace {
// Möller–Trumbore: hit parameter t in (eps, 1 - eps) along the segment from o to o + d.
bool segment_hits_triangle(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& a,
                           const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d e1 = b - a, e2 = c - a;
  const Eigen::Vector3d p = d.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-20) return false;
  const double inv = 1.0 / det;
  const Eigen::Vector3d s = o - a;
  const double u = s.dot(p) * inv;
  if (u < 0.0 || u > 1.0) return false;
  const Eigen::Vector3d q = s.cross(e1);
  const double v = d.dot(q) * inv;
  if (v < 0.0 || u + v > 1.0) return false;
  const double t = e2.dot(q) * inv;
  return t > 1e-4 && t < 1.0 - 1e-4;
}
}  // namespace

VisibilityMap::VisibilityMap(std::span<const double> positions_m, std::span<const std::uint32_t> triangles,
                             std::span<const std::uint8_t> counted)
    : tri_(triangles.begin(), triangles.end()), counted_(counted.begin(), counted.end()) {
  const std::size_t nt = tri_.size() / 3;
  counted_.resize(nt, 0);
  seen_.assign(nt, 0);
  area_.resize(nt);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e30), hi = Eigen::Vector3d::Constant(-1e30);
  double edge_sum = 0.0;
  for (std::size_t t = 0; t < nt; ++t) {
    const auto a = vertex(positions_m, tri_[3 * t]), b = vertex(positions_m, tri_[3 * t + 1]),
               c = vertex(positions_m, tri_[3 * t + 2]);
    area_[t] = 0.5 * (b - a).cross(c - a).norm();
    if (counted_[t]) counted_area_ += area_[t];
    edge_sum += (b - a).norm();
    lo = lo.cwiseMin(a.cwiseMin(b).cwiseMin(c));
    hi = hi.cwiseMax(a.cwiseMax(b).cwiseMax(c));
  }
  if (nt == 0) return;
  // Cells about 1.5 mean edges wide (a sight line meets few triangles per cell), at most 128 per axis;
  // a margin covers small deformations.
  cell_m_ = std::max(1.5 * edge_sum / static_cast<double>(nt), 1e-4);
  const double margin = cell_m_;
  origin_ = lo - Eigen::Vector3d::Constant(margin);
  for (int k = 0; k < 3; ++k) {
    dims_[k] = std::clamp(static_cast<int>(std::ceil((hi[k] - lo[k] + 2 * margin) / cell_m_)), 1, 128);
  }
  cell_m_ = std::max({(hi[0] - lo[0] + 2 * margin) / dims_[0], (hi[1] - lo[1] + 2 * margin) / dims_[1],
                      (hi[2] - lo[2] + 2 * margin) / dims_[2]});
  const std::size_t cells = static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2];
  std::vector<std::uint32_t> count(cells + 1, 0);
  auto cell_range = [&](std::size_t t, std::array<int, 3>& c0, std::array<int, 3>& c1) {
    const auto a = vertex(positions_m, tri_[3 * t]), b = vertex(positions_m, tri_[3 * t + 1]),
               c = vertex(positions_m, tri_[3 * t + 2]);
    const Eigen::Vector3d tlo = a.cwiseMin(b).cwiseMin(c) - origin_, thi = a.cwiseMax(b).cwiseMax(c) - origin_;
    for (int k = 0; k < 3; ++k) {
      c0[k] = std::clamp(static_cast<int>(tlo[k] / cell_m_), 0, dims_[k] - 1);
      c1[k] = std::clamp(static_cast<int>(thi[k] / cell_m_), 0, dims_[k] - 1);
    }
  };
  auto index = [&](int x, int y, int z) { return (static_cast<std::size_t>(z) * dims_[1] + y) * dims_[0] + x; };
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t t = 0; t < nt; ++t) {
      std::array<int, 3> c0{}, c1{};
      cell_range(t, c0, c1);
      for (int z = c0[2]; z <= c1[2]; ++z)
        for (int y = c0[1]; y <= c1[1]; ++y)
          for (int x = c0[0]; x <= c1[0]; ++x) {
            if (pass == 0)
              ++count[index(x, y, z) + 1];
            else
              cell_tris_[cell_start_[index(x, y, z)] + count[index(x, y, z)]++] = static_cast<std::uint32_t>(t);
          }
    }
    if (pass == 0) {
      cell_start_.assign(cells + 1, 0);
      for (std::size_t i = 0; i < cells; ++i) cell_start_[i + 1] = cell_start_[i] + count[i + 1];
      cell_tris_.resize(cell_start_[cells]);
      std::fill(count.begin(), count.end(), 0);
    }
  }
}

bool VisibilityMap::occluded(const Eigen::Vector3d& from, const Eigen::Vector3d& to, std::uint32_t ignore,
                             std::span<const double> p) const {
  // Walk every grid cell the segment passes through, in order (Amanatides & Woo's 3D DDA), and test
  // each cell's triangles; the first hit ends the walk.
  const Eigen::Vector3d d = to - from;
  const Eigen::Vector3d a = (from - origin_) / cell_m_, b = (to - origin_) / cell_m_;  // in cells
  // Clip the segment to the grid box: parts outside hold no triangle.
  double t0 = 0.0, t1 = 1.0;
  for (int k = 0; k < 3; ++k) {
    const double lo = 0.0, hi = dims_[k], dk = b[k] - a[k];
    if (std::abs(dk) < 1e-300) {
      if (a[k] < lo || a[k] > hi) return false;
      continue;
    }
    double e0 = (lo - a[k]) / dk, e1 = (hi - a[k]) / dk;
    if (e0 > e1) std::swap(e0, e1);
    t0 = std::max(t0, e0);
    t1 = std::min(t1, e1);
  }
  if (t0 > t1) return false;
  const Eigen::Vector3d start = a + (b - a) * t0;
  std::array<int, 3> c{}, step{};
  std::array<double, 3> next{}, delta{};  // segment parameter of the next cell boundary per axis, and per cell
  for (int k = 0; k < 3; ++k) {
    c[k] = std::clamp(static_cast<int>(std::floor(start[k])), 0, dims_[k] - 1);
    const double dk = b[k] - a[k];
    if (dk > 0.0) {
      step[k] = 1;
      delta[k] = 1.0 / dk;
      next[k] = (c[k] + 1 - a[k]) / dk;
    } else if (dk < 0.0) {
      step[k] = -1;
      delta[k] = -1.0 / dk;
      next[k] = (c[k] - a[k]) / dk;
    } else {
      step[k] = 0;
      delta[k] = next[k] = 1e300;
    }
  }
  for (;;) {
    const std::size_t cell = (static_cast<std::size_t>(c[2]) * dims_[1] + c[1]) * dims_[0] + c[0];
    for (std::uint32_t i = cell_start_[cell]; i < cell_start_[cell + 1]; ++i) {
      const std::uint32_t t = cell_tris_[i];
      if (t == ignore) continue;
      if (segment_hits_triangle(from, d, vertex(p, tri_[3 * t]), vertex(p, tri_[3 * t + 1]),
                                vertex(p, tri_[3 * t + 2])))
        return true;
    }
    // Into the neighbour across the nearest boundary, until the segment ends or leaves the grid.
    const int k = next[0] < next[1] ? (next[0] < next[2] ? 0 : 2) : (next[1] < next[2] ? 1 : 2);
    if (next[k] > t1) return false;
    c[k] += step[k];
    if (c[k] < 0 || c[k] >= dims_[k]) return false;
    next[k] += delta[k];
  }
}

void VisibilityMap::observe(const ViewCone& cone, std::span<const double> p) {
  const double cos_half = std::cos(cone.half_fov_rad);
  const std::size_t nt = seen_.size();
  for (std::size_t t = 0; t < nt; ++t) {
    if (!counted_[t] || seen_[t]) continue;
    const auto a = vertex(p, tri_[3 * t]), b = vertex(p, tri_[3 * t + 1]), c = vertex(p, tri_[3 * t + 2]);
    const Eigen::Vector3d centroid = (a + b + c) / 3.0;
    const Eigen::Vector3d to = centroid - cone.tip_m;
    const double dist = to.norm();
    if (dist > cone.max_range_m || dist < 1e-9) continue;
    if (to.dot(cone.dir) < cos_half * dist) continue;
    // Facing the scope: the cavity surface's normal (CCW outward of the wall's solid) points into
    // the cavity, toward the scope, when seen from inside.
    const Eigen::Vector3d n = (b - a).cross(c - a);
    if (n.dot(-to) <= 0.0) continue;
    if (occluded(cone.tip_m, centroid, static_cast<std::uint32_t>(t), p)) continue;
    seen_[t] = 1;
  }
}

bool VisibilityMap::point_visible(const ViewCone& cone, const Eigen::Vector3d& point, std::span<const double> p) const {
  const Eigen::Vector3d to = point - cone.tip_m;
  const double dist = to.norm();
  if (dist > cone.max_range_m || dist < 1e-9) return false;
  if (to.dot(cone.dir) < std::cos(cone.half_fov_rad) * dist) return false;
  // Stop just short of the point so the surface it lies on does not hide it.
  const Eigen::Vector3d end = cone.tip_m + to * (1.0 - std::min(0.5, 1e-3 / dist));
  return !occluded(cone.tip_m, end, static_cast<std::uint32_t>(-1), p);
}

double VisibilityMap::seen_fraction() const {
  if (counted_area_ <= 0.0) return 0.0;
  double seen_area = 0.0;
  for (std::size_t t = 0; t < seen_.size(); ++t)
    if (seen_[t] && counted_[t]) seen_area += area_[t];
  return seen_area / counted_area_;
}

}  // namespace hysim::engine
