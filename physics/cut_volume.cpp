#include "physics/cut_volume.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace hysim::physics {

std::optional<std::array<int, 3>> CutGrid::cell_of(const Vec3& local_m) const {
  const Vec3 u = (local_m - spec.min_local_m) / spec.cell_m;
  if (!u.allFinite()) return std::nullopt;
  const int i = static_cast<int>(std::floor(u.x())), j = static_cast<int>(std::floor(u.y())),
            k = static_cast<int>(std::floor(u.z()));
  if (i < 0 || j < 0 || k < 0 || i >= nx || j >= ny || k >= nz) return std::nullopt;
  return std::array<int, 3>{i, j, k};
}

namespace {

Status check_spec(const CutGridSpec& s) {
  if (!(s.cell_m > 0.0 && s.cell_m <= 5e-3))
    return fail(ErrorKind::bad_input, "cut grid cell " + std::to_string(s.cell_m * 1e3) + " mm (allowed: (0, 5] mm)");
  if (!s.origin_m.allFinite() || !s.axes.allFinite() || !s.min_local_m.allFinite() || !s.max_local_m.allFinite())
    return fail(ErrorKind::bad_input, "cut grid frame is not finite");
  if ((s.max_local_m - s.min_local_m).minCoeff() <= 0.0) return fail(ErrorKind::bad_input, "cut grid box is empty");
  return {};
}

// Crossings of the column line (x, y) along +z with the triangles binned to it, sorted.
void column_crossings(double x, double y, std::span<const std::uint32_t> bin, const std::vector<Vec3>& local,
                      std::span<const std::array<std::uint32_t, 3>> triangles, std::vector<double>& z_out) {
  z_out.clear();
  for (const std::uint32_t t : bin) {
    const Vec3& a = local[triangles[t][0]];
    const Vec3& b = local[triangles[t][1]];
    const Vec3& c = local[triangles[t][2]];
    const double d = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
    if (std::abs(d) < 1e-18) continue;  // seen edge-on: the line grazes it
    const double w1 = ((x - a.x()) * (c.y() - a.y()) - (y - a.y()) * (c.x() - a.x())) / d;
    const double w2 = ((b.x() - a.x()) * (y - a.y()) - (b.y() - a.y()) * (x - a.x())) / d;
    const double w0 = 1.0 - w1 - w2;
    if (w0 < 0.0 || w1 < 0.0 || w2 < 0.0) continue;
    z_out.push_back(w0 * a.z() + w1 * b.z() + w2 * c.z());
  }
  std::sort(z_out.begin(), z_out.end());
}

// The cells of the box round a disc of radius `reach` at c.
struct CellBox {
  int i0, i1, j0, j1, k0, k1;
};
CellBox box_around(const CutGrid& grid, const Vec3& c, double reach) {
  const double h = grid.spec.cell_m;
  const Vec3 lo = (c - Vec3::Constant(reach) - grid.spec.min_local_m) / h;
  const Vec3 hi = (c + Vec3::Constant(reach) - grid.spec.min_local_m) / h;
  const auto fl = [](double v) { return static_cast<int>(std::floor(std::clamp(v, -1e6, 1e6))); };
  return {std::max(0, fl(lo.x())),           std::min(grid.nx - 1, fl(hi.x())), std::max(0, fl(lo.y())),
          std::min(grid.ny - 1, fl(hi.y())), std::max(0, fl(lo.z())),           std::min(grid.nz - 1, fl(hi.z()))};
}

// The half disc's test on a cell centre offset q from the loop centre.
bool under_disc(const Vec3& q, const Vec3& n, const Vec3& d, double r, double wire) {
  const double along = q.dot(n);
  return std::abs(along) <= wire && (q - along * n).squaredNorm() <= r * r && q.dot(d) >= 0.0;
}

}  // namespace

Expected<CutGrid> build_cut_grid(const CutGridSpec& spec, std::span<const Vec3> vertices_m,
                                 std::span<const std::array<std::uint32_t, 3>> triangles,
                                 const CutClassifier& classify) {
  if (const Status ok = check_spec(spec); !ok) return ok.error();
  CutGrid g;
  g.spec = spec;
  const Vec3 extent = (spec.max_local_m - spec.min_local_m) / spec.cell_m;
  const double cells = std::ceil(extent.x()) * std::ceil(extent.y()) * std::ceil(extent.z());
  if (!(cells <= static_cast<double>(kMaxCutCells)))
    return fail(ErrorKind::bad_input, "cut grid of " + std::to_string(static_cast<long long>(cells)) +
                                          " cells (allowed: up to " + std::to_string(kMaxCutCells) + ")");
  g.nx = static_cast<int>(std::ceil(extent.x()));
  g.ny = static_cast<int>(std::ceil(extent.y()));
  g.nz = static_cast<int>(std::ceil(extent.z()));
  g.cell.assign(static_cast<std::size_t>(g.nx) * g.ny * g.nz, 0);
  g.layer_pathology.assign(static_cast<std::size_t>(g.nz), 0);
  g.serosa_local_z_m.assign(static_cast<std::size_t>(g.nx) * g.ny, std::numeric_limits<float>::quiet_NaN());

  std::vector<Vec3> local(vertices_m.size());
  for (std::size_t v = 0; v < vertices_m.size(); ++v) local[v] = g.to_local(vertices_m[v]);
  // Bin each triangle to the columns whose centre line its xy shadow may hold (CSR: count, then fill).
  const double h = spec.cell_m;
  const auto column_range = [&](double lo, double hi, double min, int n) {
    const int a = std::max(0, static_cast<int>(std::ceil((lo - min) / h - 0.5)));
    const int b = std::min(n - 1, static_cast<int>(std::floor((hi - min) / h - 0.5)));
    return std::array<int, 2>{a, b};
  };
  std::vector<std::uint32_t> start(static_cast<std::size_t>(g.nx) * g.ny + 1, 0);
  std::vector<std::array<int, 4>> span_of(triangles.size());
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    for (const auto v : triangles[t])
      if (v >= local.size())
        return fail(ErrorKind::bad_input, "cut grid triangle " + std::to_string(t) + " names a missing vertex");
    const Vec3 &a = local[triangles[t][0]], &b = local[triangles[t][1]], &c = local[triangles[t][2]];
    const auto xr =
        column_range(std::min({a.x(), b.x(), c.x()}), std::max({a.x(), b.x(), c.x()}), spec.min_local_m.x(), g.nx);
    const auto yr =
        column_range(std::min({a.y(), b.y(), c.y()}), std::max({a.y(), b.y(), c.y()}), spec.min_local_m.y(), g.ny);
    span_of[t] = {xr[0], xr[1], yr[0], yr[1]};
    for (int j = yr[0]; j <= yr[1]; ++j)
      for (int i = xr[0]; i <= xr[1]; ++i)
        ++start[static_cast<std::size_t>(i) + static_cast<std::size_t>(g.nx) * j + 1];
  }
  for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
  std::vector<std::uint32_t> binned(start.back()), fill(start.begin(), start.end() - 1);
  for (std::size_t t = 0; t < triangles.size(); ++t)
    for (int j = span_of[t][2]; j <= span_of[t][3]; ++j)
      for (int i = span_of[t][0]; i <= span_of[t][1]; ++i)
        binned[fill[static_cast<std::size_t>(i) + static_cast<std::size_t>(g.nx) * j]++] =
            static_cast<std::uint32_t>(t);

  // Parity along each column. The line is offset from the cell centres by a few nanometres so that
  // it passes through no vertex or edge of a mesh built on round numbers.
  std::vector<double> z;
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) {
      const std::size_t col = static_cast<std::size_t>(i) + static_cast<std::size_t>(g.nx) * j;
      const double x = spec.min_local_m.x() + (i + 0.5) * h + 1.37e-9;
      const double y = spec.min_local_m.y() + (j + 0.5) * h + 2.71e-9;
      column_crossings(x, y, std::span(binned).subspan(start[col], start[col + 1] - start[col]), local, triangles, z);
      if (z.size() >= 2) g.serosa_local_z_m[col] = static_cast<float>(z.front());
      std::size_t below = 0;
      for (int k = 0; k < g.nz; ++k) {
        const double zc = spec.min_local_m.z() + (k + 0.5) * h;
        while (below < z.size() && z[below] < zc) ++below;
        if (below % 2 == 0) continue;  // fluid (or outside the organ)
        const CutTissue kind = classify(g.to_world(Vec3(x, y, zc)));
        if (kind == CutTissue::fluid) continue;
        g.cell[g.index(i, j, k)] = static_cast<std::uint8_t>(kind);
        if (kind == CutTissue::pathology) ++g.layer_pathology[static_cast<std::size_t>(k)], ++g.pathology_cells;
      }
    }
  }
  g.base_layer = 0;
  while (g.base_layer + 1 < g.nz && g.layer_pathology[static_cast<std::size_t>(g.base_layer)] == 0) ++g.base_layer;
  return g;
}

CutSweep sweep_loop(CutGrid& grid, const LoopPose& from, const LoopPose& to, CutTarget target) {
  CutSweep out;
  if (grid.cell.empty()) return out;
  const double wire = std::max(to.wire_m, 1e-6);
  const double travel = (to.centre_m - from.centre_m).norm();
  const int steps = std::clamp(static_cast<int>(std::ceil(travel / wire)), 1, kMaxSweepSteps);
  for (int s = 1; s <= steps; ++s) {
    const double t = static_cast<double>(s) / steps;
    const Vec3 c = from.centre_m + t * (to.centre_m - from.centre_m);
    Vec3 n = from.normal + t * (to.normal - from.normal);
    Vec3 d = from.down + t * (to.down - from.down);
    if (!(n.norm() > 1e-9) || !c.allFinite()) continue;
    n.normalize();
    d -= d.dot(n) * n;
    if (!(d.norm() > 1e-9)) continue;
    d.normalize();
    const double r = to.radius_m;
    const CellBox b = box_around(grid, c, r + wire);
    for (int k = b.k0; k <= b.k1; ++k)
      for (int j = b.j0; j <= b.j1; ++j)
        for (int i = b.i0; i <= b.i1; ++i) {
          const std::size_t idx = grid.index(i, j, k);
          const std::uint8_t v = grid.cell[idx];
          if ((v & kCutTissueMask) == 0 || (v & kCutRemoved) != 0) continue;
          const auto kind = static_cast<CutTissue>(v & kCutTissueMask);
          if ((kind == CutTissue::pathology && target == CutTarget::wall_only) ||
              (kind == CutTissue::wall && target == CutTarget::pathology_only))
            continue;
          if (!under_disc(grid.local_centre(i, j, k) - c, n, d, r, wire)) continue;
          grid.remove(idx, k);
          const Vec3 centre = grid.local_centre(i, j, k);
          out.centroid_sum_local_m += centre;
          if (kind == CutTissue::pathology) {
            ++out.pathology;
          } else {
            ++out.wall;
            const float serosa =
                grid.serosa_local_z_m[static_cast<std::size_t>(i) + static_cast<std::size_t>(grid.nx) * j];
            if (std::isfinite(serosa))
              out.min_serosa_distance_m = std::min(out.min_serosa_distance_m, centre.z() - serosa);
          }
          if (out.hi[0] < out.lo[0]) out.lo = out.hi = {i, j, k};
          out.lo = {std::min(out.lo[0], i), std::min(out.lo[1], j), std::min(out.lo[2], k)};
          out.hi = {std::max(out.hi[0], i), std::max(out.hi[1], j), std::max(out.hi[2], k)};
        }
  }
  return out;
}

LoopCount count_under_loop(const CutGrid& grid, const LoopPose& pose) {
  LoopCount out;
  if (grid.cell.empty() || !pose.centre_m.allFinite() || !(pose.normal.norm() > 1e-9)) return out;
  const Vec3 n = pose.normal.normalized();
  Vec3 d = pose.down - pose.down.dot(n) * n;
  if (!(d.norm() > 1e-9)) return out;
  d.normalize();
  const double wire = std::max(pose.wire_m, 1e-6);
  const CellBox b = box_around(grid, pose.centre_m, pose.radius_m + wire);
  for (int k = b.k0; k <= b.k1; ++k)
    for (int j = b.j0; j <= b.j1; ++j)
      for (int i = b.i0; i <= b.i1; ++i) {
        const Vec3 centre = grid.local_centre(i, j, k);
        if (!under_disc(centre - pose.centre_m, n, d, pose.radius_m, wire)) continue;
        out.min_z_m = std::min(out.min_z_m, centre.z());
        const std::size_t idx = grid.index(i, j, k);
        if (!grid.solid(idx)) continue;
        if (grid.tissue(idx) == CutTissue::pathology) {
          ++out.pathology;
        } else {
          ++out.wall;
          const float serosa =
              grid.serosa_local_z_m[static_cast<std::size_t>(i) + static_cast<std::size_t>(grid.nx) * j];
          if (std::isfinite(serosa))
            out.min_serosa_distance_m = std::min(out.min_serosa_distance_m, centre.z() - serosa);
        }
      }
  return out;
}

std::optional<Vec3> nearest_solid(const CutGrid& grid, const Vec3& local_m, int max_cells) {
  if (grid.cell.empty()) return std::nullopt;
  const Vec3 u = (local_m - grid.spec.min_local_m) / grid.spec.cell_m;
  if (!u.allFinite()) return std::nullopt;
  const int ci = static_cast<int>(std::floor(u.x())), cj = static_cast<int>(std::floor(u.y())),
            ck = static_cast<int>(std::floor(u.z()));
  double best = std::numeric_limits<double>::infinity();
  std::optional<Vec3> found;
  int limit = max_cells;
  for (int r = 0; r <= limit; ++r) {
    for (int dk = -r; dk <= r; ++dk)
      for (int dj = -r; dj <= r; ++dj)
        for (int di = -r; di <= r; ++di) {
          if (std::max({std::abs(di), std::abs(dj), std::abs(dk)}) != r) continue;
          const int i = ci + di, j = cj + dj, k = ck + dk;
          if (i < 0 || j < 0 || k < 0 || i >= grid.nx || j >= grid.ny || k >= grid.nz) continue;
          if (!grid.solid(grid.index(i, j, k))) continue;
          const Vec3 c = grid.local_centre(i, j, k);
          const double d2 = (c - local_m).squaredNorm();
          if (d2 < best) best = d2, found = c;
        }
    // A cell in a later shell can still be nearer (a corner of shell r is sqrt(3)·r away).
    if (found && limit == max_cells) limit = std::min(max_cells, static_cast<int>(std::ceil(1.7321 * (r + 1))));
  }
  return found;
}

int severed_layer(const CutGrid& grid, int from_k) {
  std::uint64_t above = 0;
  int lowest = -1;
  for (int k = grid.nz - 1; k >= std::max(0, from_k); --k) {
    const std::uint32_t here = grid.layer_pathology[static_cast<std::size_t>(k)];
    if (here == 0 && above > 0) lowest = k;
    above += here;
  }
  return lowest;
}

}  // namespace hysim::physics
