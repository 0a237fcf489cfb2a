// Fusion of a pathology into the cavity surface, along paper section 4 (see fusion.hpp and
// docs/fusion.md for the choices where the paper is vague).
#include "pathology/fusion.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <limits>
#include <numbers>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

#include "pathology/mesh_check.hpp"
#include "pathology/mesh_query.hpp"
#include "pathology/polyp_bend.hpp"
#include "pathology/rim_triangulation.hpp"
#include "pathology/room.hpp"
#include "physics/material.hpp"
#include "physics/relax.hpp"

namespace hysim::pathology {
// The zero-length rim springs and the collision corrections are relaxed by the physics module's
// quasi-static solver.
using physics::max_free_force;
using physics::relax;
using physics::RelaxResult;
using physics::SpringNetwork;

namespace {

std::uint64_t directed(std::uint32_t a, std::uint32_t b) { return (static_cast<std::uint64_t>(a) << 32) | b; }
std::uint64_t undirected(std::uint32_t a, std::uint32_t b) { return directed(std::min(a, b), std::max(a, b)); }

std::string mm(double metres) {
  std::ostringstream out;
  out.precision(3);
  out << metres * 1e3 << " mm";
  return out.str();
}

std::string describe(const Pathology& p) {
  std::ostringstream out;
  out.precision(3);
  out << to_string(p.type) << " (base " << 2e3 * p.socket_semi_axis_x_m << " x " << 2e3 * p.socket_semi_axis_y_m
      << " mm, height " << p.height_m * 1e3 << " mm)";
  return out.str();
}

double quality(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double area = 0.5 * (b - a).cross(c - a).norm();
  const double longest = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
  return longest > 0 ? area / longest : 0.0;
}

// Local frame at the placement: columns ex, ey, ez.
Eigen::Matrix3d frame(const Placement& place) {
  const Vec3 ez = place.normal.normalized();
  Vec3 ex = place.reference - place.reference.dot(ez) * ez;
  if (ex.norm() < 1e-6) ex = ez.unitOrthogonal();
  ex.normalize();
  Eigen::Matrix3d r;
  r.col(0) = ex;
  r.col(1) = ez.cross(ex);
  r.col(2) = ez;
  return r;
}

// Centroid and radius of points [first, first + count) of x: a sphere holding them all.
struct Sphere {
  Vec3 centre = Vec3::Zero();
  double radius_m = 0.0;
};
Sphere enclosing(const std::vector<Vec3>& x, std::size_t first, std::size_t count) {
  Sphere s;
  for (std::size_t v = first; v < first + count; ++v) s.centre += x[v];
  s.centre /= static_cast<double>(count);
  for (std::size_t v = first; v < first + count; ++v) s.radius_m = std::max(s.radius_m, (x[v] - s.centre).norm());
  return s;
}

// Longest-edge bisection of organ cavity edges near p until they are no longer than target(d).
template <class Target>
void refine_around(WorkMesh& w, const Vec3& p, double radius, Target target) {
  auto& m = w.mesh;
  auto splittable = [&](std::uint32_t v) { return w.cavity[v] && !w.locked[v]; };
  for (int pass = 0; pass < 60; ++pass) {
    // Edge -> triangles, for triangles near p only.
    std::unordered_map<std::uint64_t, std::array<std::int64_t, 2>> edges;
    for (std::uint32_t t = 0; t < m.triangles.size(); ++t) {
      const Triangle& tri = m.triangles[t];
      bool near = false;
      for (auto v : tri) near = near || (m.vertices_m[v] - p).norm() < radius;
      if (!near) continue;
      for (std::size_t k = 0; k < 3; ++k) {
        auto& slot =
            edges.try_emplace(undirected(tri[k], tri[(k + 1) % 3]), std::array<std::int64_t, 2>{-1, -1}).first->second;
        (slot[0] < 0 ? slot[0] : slot[1]) = t;
      }
    }
    auto longest_of = [&](std::int64_t t) {
      const Triangle& tri = m.triangles[static_cast<std::size_t>(t)];
      std::uint64_t best = 0;
      double best_len = -1;
      for (std::size_t k = 0; k < 3; ++k) {
        const double len = (m.vertices_m[tri[k]] - m.vertices_m[tri[(k + 1) % 3]]).squaredNorm();
        const std::uint64_t key = undirected(tri[k], tri[(k + 1) % 3]);
        if (len > best_len || (len == best_len && key < best)) best_len = len, best = key;
      }
      return best;
    };
    struct Candidate {
      double length;
      std::uint64_t key;
    };
    std::vector<Candidate> candidates;
    for (const auto& [key, tris] : edges) {
      if (tris[1] < 0) continue;
      const auto a = static_cast<std::uint32_t>(key >> 32), b = static_cast<std::uint32_t>(key & 0xffffffffu);
      if (!splittable(a) || !splittable(b)) continue;
      const Vec3 mid = 0.5 * (m.vertices_m[a] + m.vertices_m[b]);
      const double d = (mid - p).norm();
      if (d > radius) continue;
      const double len = (m.vertices_m[a] - m.vertices_m[b]).norm();
      if (len <= target(d)) continue;
      // Terminal edges only (longest of both triangles) keep the angles bounded (Rivara).
      if (longest_of(tris[0]) != key || longest_of(tris[1]) != key) continue;
      candidates.push_back({len, key});
    }
    if (candidates.empty()) break;
    std::sort(candidates.begin(), candidates.end(), [](const Candidate& x, const Candidate& y) {
      return x.length != y.length ? x.length > y.length : x.key < y.key;
    });
    std::unordered_set<std::int64_t> touched;
    for (const auto& c : candidates) {
      const auto& tris = edges[c.key];
      if (touched.count(tris[0]) || touched.count(tris[1])) continue;
      touched.insert(tris[0]);
      touched.insert(tris[1]);
      const auto a = static_cast<std::uint32_t>(c.key >> 32), b = static_cast<std::uint32_t>(c.key & 0xffffffffu);
      const std::uint32_t mid =
          w.add_vertex(0.5 * (m.vertices_m[a] + m.vertices_m[b]), m.tissue[a], w.region[a], true, false);
      w.wall_partner[mid] = w.wall_partner[a];
      for (auto t : tris) {
        Triangle& tri = m.triangles[static_cast<std::size_t>(t)];
        // Rotate so that the split edge is tri[0] -> tri[1].
        while (!((tri[0] == a && tri[1] == b) || (tri[0] == b && tri[1] == a))) tri = {tri[1], tri[2], tri[0]};
        const Triangle old = tri;
        tri = {old[0], mid, old[2]};
        m.triangles.push_back({mid, old[1], old[2]});
      }
    }
  }
}

struct Hole {
  std::vector<std::uint32_t> rim;       // kept-mesh boundary, CCW about the normal
  std::vector<std::uint8_t> removed;    // per triangle
  std::vector<std::uint8_t> removed_v;  // per vertex
};

// Removes the cavity vertices inside the ellipse around p (flood fill from the origin vertex) and
// repairs the hole until its boundary is one simple loop.
Expected<Hole> cut_hole(const WorkMesh& w, const Placement& place, const Eigen::Matrix3d& R, double ha, double hb,
                        const std::string& what) {
  const auto& m = w.mesh;
  const std::size_t nv = m.vertex_count();
  // Vertex -> triangles as CSR (corner slots 3t + k): no per-vertex allocations on a large mesh.
  const std::size_t nt = m.triangle_count();
  std::vector<std::uint32_t> first(nv + 1, 0), corners(3 * nt);
  for (const Triangle& t : m.triangles)
    for (auto v : t) ++first[v + 1];
  for (std::size_t v = 0; v < nv; ++v) first[v + 1] += first[v];
  {
    std::vector<std::uint32_t> fill(first.begin(), first.end() - 1);
    for (std::uint32_t t = 0; t < nt; ++t)
      for (std::uint32_t k = 0; k < 3; ++k) corners[fill[m.triangles[t][k]]++] = 3 * t + k;
  }
  // The triangle holding the directed edge a -> b, or -1.
  auto with_edge = [&](std::uint32_t a, std::uint32_t b) -> std::int64_t {
    for (std::uint32_t c = first[a]; c < first[a + 1]; ++c) {
      const Triangle& tri = m.triangles[corners[c] / 3];
      if (tri[(corners[c] % 3 + 1) % 3] == b) return corners[c] / 3;
    }
    return -1;
  };
  auto local = [&](std::uint32_t v) { return Vec3(R.transpose() * (m.vertices_m[v] - place.origin_m)); };
  auto inside = [&](std::uint32_t v) {
    const Vec3 l = local(v);
    return (l.x() / ha) * (l.x() / ha) + (l.y() / hb) * (l.y() / hb) < 1.0 && std::abs(l.z()) < std::max(ha, hb);
  };
  Hole hole;
  hole.removed_v.assign(nv, 0);
  std::deque<std::uint32_t> queue{place.vertex};
  hole.removed_v[place.vertex] = 1;
  while (!queue.empty()) {
    const std::uint32_t v = queue.front();
    queue.pop_front();
    for (std::uint32_t c = first[v]; c < first[v + 1]; ++c) {
      const std::uint32_t u = m.triangles[corners[c] / 3][(corners[c] % 3 + 1) % 3];
      if (!hole.removed_v[u] && inside(u)) {
        hole.removed_v[u] = 1;
        queue.push_back(u);
      }
    }
  }
  for (int round = 0; round < 32; ++round) {
    for (std::size_t v = 0; v < nv; ++v) {
      if (!hole.removed_v[v]) continue;
      if (w.locked[v])
        return fail(ErrorKind::does_not_fit,
                    what + " overlaps an earlier pathology's base: choose another location or size");
      if (!w.cavity[v])
        return fail(ErrorKind::does_not_fit,
                    what + " reaches the outer wall: the base does not fit the cavity surface here");
    }
    hole.removed.assign(m.triangle_count(), 0);
    for (std::uint32_t t = 0; t < m.triangles.size(); ++t)
      for (auto v : m.triangles[t]) hole.removed[t] |= hole.removed_v[v];
    // Boundary half-edges of the kept triangles along removed ones: the twins of the removed
    // triangles' edges (every removed triangle touches a removed vertex).
    std::unordered_map<std::uint32_t, std::vector<std::uint32_t>> next;
    std::size_t boundary_edges = 0;
    for (std::uint32_t v = 0; v < nv; ++v) {
      if (!hole.removed_v[v]) continue;
      for (std::uint32_t c = first[v]; c < first[v + 1]; ++c) {
        const std::uint32_t t = corners[c] / 3;
        const Triangle& tri = m.triangles[t];
        // Each removed triangle once: from its first removed corner.
        const std::uint32_t k0 = corners[c] % 3;
        bool earlier = false;
        for (std::uint32_t k = 0; k < k0; ++k) earlier = earlier || hole.removed_v[tri[k]];
        if (earlier) continue;
        for (std::uint32_t k = 0; k < 3; ++k) {
          const std::uint32_t a = tri[k], b = tri[(k + 1) % 3];
          const std::int64_t twin = with_edge(b, a);
          if (twin >= 0 && !hole.removed[static_cast<std::size_t>(twin)]) {
            next[b].push_back(a);
            ++boundary_edges;
          }
        }
      }
    }
    bool grown = false;
    for (const auto& [v, outs] : next) {
      if (outs.size() > 1) hole.removed_v[v] = 1, grown = true;  // pinched: the loop touches itself
    }
    if (grown) continue;
    if (boundary_edges < 3)
      return fail(ErrorKind::does_not_fit, what + ": the hole for the base is degenerate at this location");
    // Chain from the boundary vertex with the smallest index.
    std::uint32_t start = std::numeric_limits<std::uint32_t>::max();
    for (const auto& [v, outs] : next) start = std::min(start, v);
    std::vector<std::uint32_t> loop{start};
    for (std::uint32_t v = next[start][0]; v != start && loop.size() <= boundary_edges; v = next[v][0]) {
      loop.push_back(v);
      if (!next.count(v)) return fail(ErrorKind::does_not_fit, what + ": the hole boundary is broken at this location");
    }
    if (loop.size() != boundary_edges) {
      // Islands of kept triangles inside the hole: remove every boundary vertex off the main loop.
      std::unordered_set<std::uint32_t> on_loop(loop.begin(), loop.end());
      std::vector<std::uint32_t> islands;
      for (const auto& [v, outs] : next)
        if (!on_loop.count(v)) islands.push_back(v);
      // Keep the loop farthest from p (the outer one) and remove the rest.
      double loop_r = 0, island_r = 0;
      for (auto v : loop) loop_r = std::max(loop_r, (m.vertices_m[v] - place.origin_m).norm());
      for (auto v : islands) island_r = std::max(island_r, (m.vertices_m[v] - place.origin_m).norm());
      for (auto v : island_r > loop_r ? loop : islands) hole.removed_v[v] = 1;
      continue;
    }
    // Orientation: the kept surface's boundary runs clockwise about its normal around a hole, so
    // reversed it is counter-clockwise about the normal, as the strip needs. If the loop does not
    // also wind counter-clockwise in the tangent plane, the surface folds over within the hole (a
    // pole, a sharp bend) and the planar rim triangulation would be meaningless there.
    std::reverse(loop.begin(), loop.end());
    double area = 0;
    for (std::size_t k = 0; k < loop.size(); ++k) {
      const Vec3 a = local(loop[k]), b = local(loop[(k + 1) % loop.size()]);
      area += a.x() * b.y() - a.y() * b.x();
    }
    if (area <= 0) break;
    hole.rim = std::move(loop);
    return hole;
  }
  return fail(ErrorKind::does_not_fit,
              what + ": could not cut a simple hole for the base at this location (surface too curved)");
}

double mean_stiffness(const physics::Model& model, physics::SpringKind kind) {
  double sum = 0;
  std::size_t count = 0;
  for (std::size_t s = 0; s < model.spring_count(); ++s)
    if (model.spring_kind[s] == kind) sum += model.spring_k_n_per_m[s], ++count;
  return count ? sum / static_cast<double>(count) : 1.0;
}

// The myoma (or polyp) surface closed by a fan at its rim's centroid, for inside tests.
TriangleMesh closed_pathology(const std::vector<Vec3>& positions, const Pathology& p) {
  TriangleMesh closed;
  closed.vertices_m = positions;
  closed.triangles = p.surface.triangles;
  Vec3 centre = Vec3::Zero();
  for (auto v : p.rim) centre += positions[v];
  centre /= static_cast<double>(p.rim.size());
  const auto c = static_cast<std::uint32_t>(closed.vertices_m.size());
  closed.vertices_m.push_back(centre);
  for (std::size_t k = 0; k < p.rim.size(); ++k)  // rim is CCW from +z: the cap faces -z
    closed.triangles.push_back({p.rim[(k + 1) % p.rim.size()], p.rim[k], c});
  // The cap must continue the surface's orientation along the rim edges.
  if (!check_mesh(closed).consistently_oriented) {
    for (std::size_t k = p.surface.triangle_count(); k < closed.triangles.size(); ++k)
      std::swap(closed.triangles[k][0], closed.triangles[k][1]);
  }
  return closed;
}

}  // namespace

WorkMesh WorkMesh::from_organ(const Organ& organ) {
  WorkMesh w;
  w.mesh = organ.mesh;
  w.region = organ.region;
  w.cavity = organ.cavity;
  w.locked.assign(organ.mesh.vertex_count(), 0);
  w.wall_partner = organ.wall_partner;
  w.wall_thickness_m = organ.wall_thickness_m > 0.0 ? organ.wall_thickness_m : organ.params.wall_thickness_m;
  w.axis = organ.axis;
  return w;
}

std::uint32_t WorkMesh::add_vertex(const Vec3& x, Tissue tissue, Region reg, bool is_cavity, bool is_locked) {
  mesh.vertices_m.push_back(x);
  mesh.tissue.push_back(tissue);
  region.push_back(reg);
  cavity.push_back(is_cavity ? 1 : 0);
  locked.push_back(is_locked ? 1 : 0);
  wall_partner.push_back(-1);
  return static_cast<std::uint32_t>(mesh.vertices_m.size() - 1);
}

// What an instructor can change when a pathology does not fit the cavity's depth.
constexpr const char* kRoomHint =
    " (a smaller pathology, another location, or a deeper distended cavity, organ ap_depth, would fit)";

double free_depth(const WorkMesh& work, const Placement& place, const std::vector<std::uint8_t>* skip) {
  // One ray: a plain loop over the triangles (Moeller-Trumbore) beats building a tree for it.
  const Vec3 origin = place.origin_m + 1e-6 * place.normal;
  const Vec3& dir = place.normal;
  const auto& x = work.mesh.vertices_m;
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < work.mesh.triangle_count(); ++k) {
    if (skip && k < skip->size() && (*skip)[k]) continue;
    const Triangle& t = work.mesh.triangles[k];
    const double s = ray_triangle(origin, dir, x[t[0]], x[t[1]], x[t[2]]);
    if (s > 0.0 && s < nearest) nearest = s;
  }
  return nearest;
}

namespace {

// The hole the base needs: the pathology's frame at p and the removed ellipse's semi-axes.
struct HolePlan {
  Eigen::Matrix3d R;         // columns ex, ey, ez (the pathology's frame at p)
  double rim_spacing_m = 0;  // mean spacing of the pathology's rim points [m]
  double semi_axis_a_m = 0;  // removed ellipse on the tangent plane [m]
  double semi_axis_b_m = 0;
};

// Where the base sits: Sigma, the rim's mean height over the tangent plane (the local level).
struct SurfaceLevel {
  double sigma_m = 0;  // [m] along the axis from p (negative: below)
  Vec3 origin_m;       // [m] p moved onto Sigma
};

// The two rims in the tangent plane: R_organ projected, R_pathology with its outward normals.
struct ProjectedRims {
  std::vector<Vec2> organ, pathology, pathology_normals;
};

// The relaxation network: pathology surface nodes, then skeleton nodes, then the fixed organ rim.
struct RimNetwork {
  SpringNetwork net;
  std::size_t surface_nodes = 0;
  std::vector<Vec3> start_positions_m;  // before any relaxation [m]
};

// Stage: the hole for the base: the ellipse grown by a gap of about two rim spacings (at least
// 15 %). A myoma cut below its equator overhangs its base: the hole takes in the overhang of its
// lower half, so the fixed organ rim and the strip lie under it rather than through it (a stiff
// myoma is not bent down onto the rim; docs/fusion.md).
HolePlan plan_hole(const Pathology& path, const Placement& place) {
  HolePlan plan;
  plan.R = frame(place);
  const double a = path.socket_semi_axis_x_m, b = path.socket_semi_axis_y_m;
  const auto n_rim = static_cast<double>(path.rim.size());
  plan.rim_spacing_m = 2.0 * std::numbers::pi * std::sqrt(0.5 * (a * a + b * b)) / n_rim;
  const double gap = std::max(2.0 * plan.rim_spacing_m, 0.15 * std::max(a, b));
  double overhang = 1.0;
  if (path.type == PathologyType::myoma && a > 0 && b > 0) {
    for (const Vec3& x : path.surface.vertices_m)
      if (x.z() < 0.5 * path.height_m)
        overhang = std::max(overhang, std::sqrt((x.x() / a) * (x.x() / a) + (x.y() / b) * (x.y() / b)));
  }
  plan.semi_axis_a_m = overhang * a + gap;
  plan.semi_axis_b_m = overhang * b + gap;
  return plan;
}

// Stage: refine around p to the rim's resolution, graded outwards; the origin vertex may have been
// split around, so the placement moves to the nearest free cavity vertex.
Placement refine_at(WorkMesh& w, const Placement& place, const HolePlan& plan) {
  const double spacing = plan.rim_spacing_m, h = std::max(plan.semi_axis_a_m, plan.semi_axis_b_m);
  const double radius = 2.0 * h + 4.0 * spacing;
  refine_around(w, place.origin_m, radius,
                [&](double d) { return d < h + spacing ? 1.2 * spacing : 1.2 * spacing + 0.6 * (d - h - spacing); });
  Placement at = place;
  double best = std::numeric_limits<double>::infinity();
  for (std::uint32_t v = 0; v < w.mesh.vertex_count(); ++v) {
    if (!w.cavity[v] || w.locked[v]) continue;
    const double d = (w.mesh.vertices_m[v] - place.origin_m).squaredNorm();
    if (d < best) best = d, at.vertex = v;
  }
  return at;
}

// Stage: Sigma from the hole's rim (transform T's level).
SurfaceLevel surface_level(const WorkMesh& w, const Placement& place, const HolePlan& plan,
                           const std::vector<std::uint32_t>& rim) {
  SurfaceLevel level;
  for (auto v : rim) level.sigma_m += (plan.R.transpose() * (w.mesh.vertices_m[v] - place.origin_m)).z();
  level.sigma_m /= static_cast<double>(rim.size());
  level.origin_m = place.origin_m + level.sigma_m * plan.R.col(2);
  return level;
}

// Stage: project R_organ onto Sigma by rotating each point about its closest pathology rim segment.
ProjectedRims project_rims(const WorkMesh& w, const Pathology& path, const HolePlan& plan, const SurfaceLevel& level,
                           const std::vector<std::uint32_t>& rim) {
  const std::size_t n = path.rim.size(), m_rim = rim.size();
  ProjectedRims out;
  out.pathology.resize(n);
  out.pathology_normals.resize(n);
  out.organ.resize(m_rim);
  auto& q = out.pathology;
  for (std::size_t j = 0; j < n; ++j) {
    const Vec3& x = path.surface.vertices_m[path.rim[j]];
    q[j] = Vec2(x.x(), x.y());
    Vec2 nn(path.normals[path.rim[j]].x(), path.normals[path.rim[j]].y());
    if (nn.norm() < 1e-6) nn = q[j];
    out.pathology_normals[j] = nn.normalized();
  }
  for (std::size_t i = 0; i < m_rim; ++i) {
    const Vec3 l = plan.R.transpose() * (w.mesh.vertices_m[rim[i]] - level.origin_m);
    double best = std::numeric_limits<double>::infinity();
    Vec2 projected = Vec2(l.x(), l.y());
    for (std::size_t j = 0; j < n; ++j) {
      const Vec3 s0(q[j].x(), q[j].y(), 0), s1(q[(j + 1) % n].x(), q[(j + 1) % n].y(), 0);
      const Vec3 u = (s1 - s0).normalized();
      const double along = std::clamp((l - s0).dot(u), 0.0, (s1 - s0).norm());
      const double d = (l - (s0 + along * u)).norm();
      if (d < best) {
        best = d;
        const Vec3 foot = s0 + (l - s0).dot(u) * u;  // on the segment's line
        const double rho = (l - foot).norm();
        const Vec2 outward(u.y(), -u.x());
        projected = Vec2(foot.x(), foot.y()) + rho * outward;
      }
    }
    out.organ[i] = projected;
  }
  return out;
}

// Stage: merge: the pathology's vertices (transformed) and triangles, the strip; the hole's
// triangles dropped and its rim locked. Returns the fused record without relaxation results.
FusedPathology merge(WorkMesh& w, const Pathology& path, const Placement& place, const HolePlan& plan,
                     const SurfaceLevel& level, const Hole& hole, const RimStrip& strip, FusionStages* stages) {
  const std::vector<std::uint32_t>& rim = hole.rim;
  const std::size_t m_rim = rim.size();
  FusedPathology fused;
  fused.type = path.type;
  fused.params = path.params;
  fused.region = place.region;
  fused.origin_m = place.origin_m;
  fused.axis = plan.R.col(2);
  fused.socket_depth_m = -level.sigma_m;
  fused.height_m = path.height_m;
  fused.hole_semi_axes_m[0] = plan.semi_axis_a_m;
  fused.hole_semi_axes_m[1] = plan.semi_axis_b_m;
  const auto base = static_cast<std::uint32_t>(w.mesh.vertex_count());
  fused.first_vertex = base;
  fused.vertex_count = static_cast<std::uint32_t>(path.surface.vertex_count());
  for (std::size_t v = 0; v < path.surface.vertex_count(); ++v) {
    w.add_vertex(level.origin_m + plan.R * path.surface.vertices_m[v],
                 path.surface.tissue.empty() ? Tissue(path.type == PathologyType::myoma ? Tissue::myoma : Tissue::polyp)
                                             : path.surface.tissue[v],
                 place.region, false, true);
  }
  std::vector<Triangle> kept;
  kept.reserve(w.mesh.triangle_count() + path.surface.triangle_count() + m_rim + path.rim.size());
  for (std::size_t t = 0; t < w.mesh.triangle_count(); ++t)
    if (!hole.removed[t]) kept.push_back(w.mesh.triangles[t]);
  w.mesh.triangles = std::move(kept);
  for (auto v : rim) w.locked[v] = 1;
  for (const Triangle& t : path.surface.triangles) w.mesh.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  if (stages) stages->before_merge = w.mesh;
  auto strip_id = [&](std::uint32_t k) { return k < m_rim ? rim[k] : base + path.rim[k - m_rim]; };
  for (const auto& t : strip.triangles) {
    const Triangle tri{strip_id(t[0]), strip_id(t[1]), strip_id(t[2])};
    w.mesh.triangles.push_back(tri);
    fused.strip.push_back(tri);
  }
  if (stages) stages->rim_connections = w.mesh;
  for (auto v : rim) fused.organ_rim.push_back(v);
  for (auto v : path.rim) fused.pathology_rim.push_back(base + v);
  return fused;
}

// Stage: relax: the pathology's surface and skeleton free, the organ rim fixed, pulled onto the
// rim by zero-length springs, softened until no strip or pathology triangle flips or loses more
// than half its quality (the pull must not crumple the pathology's lower rings onto themselves).
// Records the pull's stiffness and the relaxation's figures in `fused`.
RimNetwork relax_rim_springs(const WorkMesh& w, const Pathology& path, const HolePlan& plan, const SurfaceLevel& level,
                             const RimStrip& strip, FusedPathology& fused) {
  const std::vector<std::uint32_t>& rim = fused.organ_rim;
  const std::size_t m_rim = rim.size();
  const std::uint32_t base = fused.first_vertex;
  RimNetwork out;
  SpringNetwork& net = out.net;
  const std::size_t ns = path.surface.vertex_count();
  out.surface_nodes = ns;
  net.position_m.reserve(ns + path.skeleton_m.size() + m_rim);
  for (std::size_t v = 0; v < ns; ++v) net.position_m.push_back(w.mesh.vertices_m[base + v]);
  for (const auto& s : path.skeleton_m) net.position_m.push_back(level.origin_m + plan.R * s);
  const auto rim_node0 = static_cast<std::uint32_t>(net.position_m.size());
  for (auto v : rim) net.position_m.push_back(w.mesh.vertices_m[v]);
  net.fixed.assign(net.position_m.size(), 0);
  for (std::size_t k = rim_node0; k < net.position_m.size(); ++k) net.fixed[k] = 1;
  const physics::Model& model = path.model;
  for (std::size_t s = 0; s < model.spring_count(); ++s) {
    net.springs.push_back({model.spring_a[s], model.spring_b[s], model.spring_rest_m[s], model.spring_k_n_per_m[s]});
  }
  const std::size_t pathology_springs = net.springs.size();
  const double k_surface = mean_stiffness(model, physics::SpringKind::surface);
  out.start_positions_m = net.position_m;
  std::vector<Triangle> watched;  // strip triangles, then the pathology's, as network node ids
  for (const auto& t : strip.triangles) {
    auto node = [&](std::uint32_t k) { return k < m_rim ? rim_node0 + k : path.rim[k - m_rim]; };
    watched.push_back({node(t[0]), node(t[1]), node(t[2])});
  }
  for (const Triangle& t : path.surface.triangles) watched.push_back(t);
  auto watched_normal = [&](const Triangle& t) {
    const auto& x = net.position_m;
    return Vec3((x[t[1]] - x[t[0]]).cross(x[t[2]] - x[t[0]]));
  };
  auto watched_quality = [&](const Triangle& t) {
    return quality(net.position_m[t[0]], net.position_m[t[1]], net.position_m[t[2]]);
  };
  std::vector<double> quality_before;
  std::vector<Vec3> normal_before;
  for (const Triangle& t : watched) {
    quality_before.push_back(watched_quality(t));
    normal_before.push_back(watched_normal(t));
  }
  const double tolerance = 1e-3 * plan.rim_spacing_m;
  if (path.type == PathologyType::myoma) {  // a stiff myoma keeps its shape: the lining comes to it
    fused.fusion_stiffness_n_per_m = 0.25 * k_surface;
    return out;
  }
  double factor = 0.25;
  RelaxResult relaxed;
  bool relaxed_ok = false;
  double pull = 0.0;
  auto folded = [&]() {
    for (std::size_t k = 0; k < watched.size(); ++k) {
      const Vec3 nrm = watched_normal(watched[k]);
      if (nrm.dot(normal_before[k]) <= 0 || watched_quality(watched[k]) < std::min(0.02, 0.5 * quality_before[k]))
        return true;
    }
    return false;
  };
  for (int attempt = 0; attempt < 4 && !relaxed_ok; ++attempt, factor *= 0.5) {
    pull = factor;
    net.position_m = out.start_positions_m;
    net.springs.resize(pathology_springs);
    for (const auto& c : strip.connections)
      net.springs.push_back({rim_node0 + c[0], path.rim[c[1]], 0.0, factor * k_surface});
    // A fold shows within the first sweeps: checked every 10, so a failing pull costs little.
    relaxed = relax(net, 200, tolerance, folded, 10);
    relaxed_ok = !relaxed.abandoned;
  }
  if (!relaxed_ok) {  // no pull at all: the strip as the DP made it
    pull = 0.0;
    net.position_m = out.start_positions_m;
    net.springs.resize(pathology_springs);
    relaxed = RelaxResult{};
  }
  fused.fusion_stiffness_n_per_m = pull > 0 ? pull * k_surface : 0.25 * k_surface;
  fused.relax_diagnostic_force_n = max_free_force(net);
  fused.relax_iterations = relaxed.iterations;
  fused.relax_residual_n = relaxed.residual_n;
  return out;
}

// Stage: the myoma's pull (Figure 2c): the zero-length springs draw the organ rim onto the
// myoma's rim, base attached. The myoma is rigid (Table 1; sessions fix its nodes), so the lining
// gives way: the organ rim and the cavity around it, within a few rim spacings of the hole, move,
// held by the organ's edge springs at their built lengths; the myoma and everything farther stay.
// The springs have the edges' stiffness, so the gap closes as far as the lining lets it; the pull
// is softened (halved up to three times) if a strip or lining triangle would flip or lose more than
// half its quality, and left out only if even the softest would.
void pull_lining(WorkMesh& w, const HolePlan& plan, const RimStrip& strip, FusedPathology& fused) {
  const std::vector<std::uint32_t>& rim = fused.organ_rim;
  Vec3 centre = Vec3::Zero();  // of the myoma's rim
  for (auto v : fused.pathology_rim) centre += w.mesh.vertices_m[v];
  centre /= static_cast<double>(fused.pathology_rim.size());
  const double reach = std::max(plan.semi_axis_a_m, plan.semi_axis_b_m) + 4.0 * plan.rim_spacing_m;
  auto across = [&](const Vec3& x) { return (x - centre).norm(); };
  // Network nodes: the organ rim, then free lining vertices, then fixed ones around them, then the
  // myoma rim (fixed).
  std::unordered_map<std::uint32_t, std::uint32_t> node_of;
  SpringNetwork net;
  auto add = [&](std::uint32_t v, bool fixed) {
    auto [it, fresh] = node_of.try_emplace(v, static_cast<std::uint32_t>(net.position_m.size()));
    if (fresh) {
      net.position_m.push_back(w.mesh.vertices_m[v]);
      net.fixed.push_back(fixed ? 1 : 0);
    }
    return it->second;
  };
  for (auto v : rim) add(v, false);
  const std::uint32_t first_pathology = fused.first_vertex;
  auto is_lining = [&](std::uint32_t v) { return w.cavity[v] && (!w.locked[v] || node_of.count(v)); };
  std::vector<Triangle> lining;  // organ triangles with a free vertex, as work-mesh ids
  for (const Triangle& t : w.mesh.triangles) {
    bool organ = true, near = false;
    for (auto v : t) {
      organ = organ && v < first_pathology;
      near = near || (is_lining(v) && across(w.mesh.vertices_m[v]) < reach);
    }
    if (organ && near) lining.push_back(t);
  }
  for (const Triangle& t : lining)
    for (auto v : t) add(v, !(is_lining(v) && across(w.mesh.vertices_m[v]) < reach));
  std::unordered_set<std::uint64_t> seen;
  for (const Triangle& t : lining) {
    for (std::size_t e = 0; e < 3; ++e) {
      const std::uint32_t a = t[e], b = t[(e + 1) % 3];
      if (!seen.insert(undirected(a, b)).second) continue;
      const std::uint32_t na = node_of[a], nb = node_of[b];
      net.springs.push_back({na, nb, (net.position_m[na] - net.position_m[nb]).norm(), 1.0});
    }
  }
  // Rails: each free node hangs on a long, stiff spring along the axis, which holds its height and
  // leaves it free across the axis (to first order), so the lining slides in its surface rather
  // than buckling out of it under the rim's compression (springs have no bending stiffness).
  const Vec3 axis = plan.R.col(2);
  const double rail_m = 1.0;
  const std::size_t free_nodes = net.position_m.size();
  for (std::uint32_t node = 0; node < free_nodes; ++node) {
    if (net.fixed[node]) continue;
    const auto ground = static_cast<std::uint32_t>(net.position_m.size());
    net.position_m.push_back(net.position_m[node] + rail_m * axis);
    net.fixed.push_back(1);
    net.springs.push_back({node, ground, rail_m, 100.0});
  }
  const std::size_t organ_springs = net.springs.size();
  std::vector<std::uint32_t> pathology_node(fused.pathology_rim.size());
  for (std::size_t j = 0; j < fused.pathology_rim.size(); ++j) pathology_node[j] = add(fused.pathology_rim[j], true);
  // Watched: the strip and the lining triangles, as network nodes.
  std::vector<Triangle> watched;
  for (const auto& t : fused.strip) watched.push_back({node_of.at(t[0]), node_of.at(t[1]), node_of.at(t[2])});
  for (const Triangle& t : lining) watched.push_back({node_of.at(t[0]), node_of.at(t[1]), node_of.at(t[2])});
  auto normal = [&](const Triangle& t) {
    const auto& x = net.position_m;
    return Vec3((x[t[1]] - x[t[0]]).cross(x[t[2]] - x[t[0]]));
  };
  std::vector<Vec3> normal_before;
  std::vector<double> quality_before;
  for (const Triangle& t : watched) {
    normal_before.push_back(normal(t));
    quality_before.push_back(quality(net.position_m[t[0]], net.position_m[t[1]], net.position_m[t[2]]));
  }
  // A flip of a sliver (quality under 0.02 before: the strip's DP may lay one inverted) is no fold.
  auto folded = [&]() {
    for (std::size_t k = 0; k < watched.size(); ++k) {
      const Triangle& t = watched[k];
      const double q = quality(net.position_m[t[0]], net.position_m[t[1]], net.position_m[t[2]]);
      if ((normal(t).dot(normal_before[k]) <= 0 && quality_before[k] >= 0.02) ||
          q < std::min(0.02, 0.5 * quality_before[k]))
        return true;
    }
    return false;
  };
  const std::vector<Vec3> start = net.position_m;
  const double tolerance = 1e-3 * plan.rim_spacing_m;
  double factor = 1.0;
  for (int attempt = 0; attempt < 4; ++attempt, factor *= 0.5) {
    net.position_m = start;
    net.springs.resize(organ_springs);
    for (const auto& c : strip.connections) net.springs.push_back({c[0], pathology_node[c[1]], 0.0, factor});
    const RelaxResult relaxed = relax(net, 300, tolerance);
    if (relaxed.abandoned || folded()) continue;
    for (const auto& [v, node] : node_of)
      if (!net.fixed[node]) w.mesh.vertices_m[v] = net.position_m[node];
    fused.relax_iterations = relaxed.iterations;
    fused.relax_residual_n = relaxed.residual_n;
    fused.lining_pull = factor;
    return;
  }
  fused.lining_pull = 0.0;
}

}  // namespace

namespace {

// What a collision stage moved: how many points, and the largest move.
struct CollisionOutcome {
  std::size_t corrected = 0;
  double max_move_m = 0.0;  // [m]
};

// The corrections relax to 1e-3 of the rim spacing (~1 um), like the rim springs: far below what
// is seen or felt; 10 nm cost hundreds of sweeps per round.
double clearance_of(const HolePlan& plan) { return std::max(1e-4, 0.5 * plan.rim_spacing_m); }

// Stage: myoma collisions (Table 1): every pathology point fixed; the cavity surface near it is
// pushed out of the myoma and corrected by the organ's edge springs, at most half a wall thickness.
Expected<CollisionOutcome> resolve_myoma_collisions(WorkMesh& w, const Pathology& path, const RimNetwork& network,
                                                    const Hole& hole, const HolePlan& plan, std::uint32_t base,
                                                    const std::string& what) {
  const std::size_t ns = network.surface_nodes;
  const double clearance = clearance_of(plan), collision_tolerance = 1e-3 * plan.rim_spacing_m;
  const TriangleMesh closed =
      closed_pathology(std::vector<Vec3>(network.net.position_m.begin(),
                                         network.net.position_m.begin() + static_cast<std::ptrdiff_t>(ns)),
                       path);
  const MeshQuery myoma(closed);
  const Sphere sphere = enclosing(network.net.position_m, 0, ns);
  const Vec3 centre = sphere.centre;
  const double bound = sphere.radius_m;
  const double reach = bound + 4.0 * plan.rim_spacing_m + w.wall_thickness_m;
  std::vector<std::uint32_t> region_nodes;  // organ vertices that may move
  std::unordered_map<std::uint32_t, std::uint32_t> node_of;
  for (std::uint32_t v = 0; v < base; ++v) {
    if (!w.cavity[v] || w.locked[v] || (v < hole.removed_v.size() && hole.removed_v[v])) continue;
    if ((w.mesh.vertices_m[v] - centre).norm() < reach && !w.locked[v]) {
      node_of[v] = static_cast<std::uint32_t>(region_nodes.size());
      region_nodes.push_back(v);
    }
  }
  std::vector<Vec3> original(region_nodes.size());
  for (std::size_t k = 0; k < region_nodes.size(); ++k) original[k] = w.mesh.vertices_m[region_nodes[k]];
  SpringNetwork organ_net;
  std::vector<std::uint8_t> contact(region_nodes.size(), 0);
  CollisionOutcome outcome;
  for (int round = 0; round < 8; ++round) {
    bool any = false;
    for (std::size_t k = 0; k < region_nodes.size(); ++k) {
      const Vec3 x = w.mesh.vertices_m[region_nodes[k]];
      // Outside the bounding sphere by more than the clearance: neither inside nor too close.
      if ((x - centre).norm() > bound + clearance) continue;
      const auto c = myoma.closest(x);
      if (myoma.inside(x) || c.distance_m < clearance) {
        // Out along the surface normal of the closest point, or radially from the centre.
        Vec3 out = myoma.face_normal(c.triangle);
        if ((x - centre).dot(out) < 0) out = (x - centre).normalized();
        w.mesh.vertices_m[region_nodes[k]] = c.point + clearance * out;
        if (!contact[k]) ++outcome.corrected;
        contact[k] = 1;
        any = true;
      }
    }
    if (!any) break;
    // Relax the organ's edge springs with the contact points held.
    organ_net = SpringNetwork{};
    std::unordered_map<std::uint32_t, std::uint32_t> local_of = node_of;
    organ_net.position_m.reserve(region_nodes.size());
    for (auto v : region_nodes) organ_net.position_m.push_back(w.mesh.vertices_m[v]);
    organ_net.fixed = contact;
    std::unordered_set<std::uint64_t> seen;
    for (const Triangle& t : w.mesh.triangles) {
      for (std::size_t e = 0; e < 3; ++e) {
        const std::uint32_t va = t[e], vb = t[(e + 1) % 3];
        const std::uint64_t key = undirected(va, vb);
        if (!seen.insert(key).second) continue;
        auto ia = local_of.find(va), ib = local_of.find(vb);
        if (ia == local_of.end() && ib == local_of.end()) continue;
        // Edges to vertices outside the region: add the outside vertex as a fixed node.
        for (auto* it : {&ia, &ib}) {
          if (*it == local_of.end()) {
            const std::uint32_t outside = (it == &ia) ? va : vb;
            const auto idx = static_cast<std::uint32_t>(organ_net.position_m.size());
            organ_net.position_m.push_back(w.mesh.vertices_m[outside]);
            organ_net.fixed.push_back(1);
            *it = local_of.emplace(outside, idx).first;
          }
        }
        const Vec3 ra = ia->second < original.size() ? original[ia->second] : organ_net.position_m[ia->second];
        const Vec3 rb = ib->second < original.size() ? original[ib->second] : organ_net.position_m[ib->second];
        organ_net.springs.push_back({ia->second, ib->second, (ra - rb).norm(), 1.0});
      }
    }
    relax(organ_net, 300, collision_tolerance);
    for (std::size_t k = 0; k < region_nodes.size(); ++k) w.mesh.vertices_m[region_nodes[k]] = organ_net.position_m[k];
  }
  for (std::size_t k = 0; k < region_nodes.size(); ++k)
    outcome.max_move_m = std::max(outcome.max_move_m, (w.mesh.vertices_m[region_nodes[k]] - original[k]).norm());
  if (outcome.max_move_m > 0.5 * w.wall_thickness_m) {
    return fail(ErrorKind::does_not_fit, what + " pushes the cavity wall by " + mm(outcome.max_move_m) +
                                             ", more than half the wall thickness " + mm(w.wall_thickness_m) +
                                             ": the cavity is too small for it here");
  }
  return outcome;
}

// Stage: polyp collisions (Table 1): the organ stays; the polyp's points that entered the wall
// (the organ as it was before this fusion, `before`) are pushed back and held, and its springs
// relax around them.
CollisionOutcome resolve_polyp_collisions(const WorkMesh& w, const Pathology& path, const std::vector<Triangle>& before,
                                          const HolePlan& plan, RimNetwork& network) {
  SpringNetwork& net = network.net;
  const std::size_t ns = network.surface_nodes;
  const double clearance = clearance_of(plan), collision_tolerance = 1e-3 * plan.rim_spacing_m;
  // The organ as it was, restricted to the triangles near the polyp: a point whose closest surface
  // is nearer than `reach` finds it among them, so its pseudonormal sign is exact; a point farther
  // than half a wall from every surface is in the free cavity (the height check, or for a bent
  // polyp its planned path, keeps the polyp from crossing a whole wall).
  const double reach = 0.5 * w.wall_thickness_m;
  const Sphere sphere = enclosing(net.position_m, 0, ns);
  const Vec3 centre = sphere.centre;
  const double bound = sphere.radius_m;
  // A triangle within `reach` of a point within `bound` has a corner within bound + reach plus one
  // edge; the longest edge near the polyp covers that (and the rounds move it by a clearance).
  double longest_edge = 0.0;
  for (const Triangle& t : before) {
    bool close = false;
    for (auto v : t) close = close || (w.mesh.vertices_m[v] - centre).norm() < bound + 2.0 * reach;
    if (!close) continue;
    for (std::size_t k = 0; k < 3; ++k)
      longest_edge = std::max(longest_edge, (w.mesh.vertices_m[t[k]] - w.mesh.vertices_m[t[(k + 1) % 3]]).norm());
  }
  TriangleMesh nearby;
  nearby.vertices_m = w.mesh.vertices_m;
  const double keep = bound + reach + longest_edge + clearance;
  for (const Triangle& t : before) {
    bool close = false;
    for (auto v : t) close = close || (w.mesh.vertices_m[v] - centre).norm() < keep;
    if (close) nearby.triangles.push_back(t);
  }
  const std::optional<MeshQuery> organ =
      nearby.triangles.empty() ? std::nullopt : std::optional<MeshQuery>(std::in_place, nearby);
  const std::uint32_t points = path.params.points;
  std::vector<std::uint8_t> contact(ns, 0);
  CollisionOutcome outcome;
  for (int round = 0; round < 8; ++round) {
    bool any = false;
    for (std::uint32_t v = 2 * points; v < ns && organ; ++v) {
      const auto c = organ->closest(net.position_m[v]);
      if (c.distance_m < reach && c.signed_distance_m < clearance) {
        const Vec3 target = c.point + clearance * organ->face_normal(c.triangle);
        outcome.max_move_m = std::max(outcome.max_move_m, (target - network.start_positions_m[v]).norm());
        net.position_m[v] = target;
        if (!contact[v]) ++outcome.corrected;
        contact[v] = 1;
        net.fixed[v] = 1;
        any = true;
      }
    }
    if (!any) break;
    relax(net, 300, collision_tolerance);
  }
  return outcome;
}

// Stage: the relaxed pathology back into the mesh, and its scene springs: the designer's, then the
// zero-length fusion springs.
void write_back(WorkMesh& w, const Pathology& path, const RimNetwork& network, FusedPathology& fused) {
  const std::size_t ns = network.surface_nodes;
  const std::uint32_t base = fused.first_vertex;
  for (std::size_t v = 0; v < ns; ++v) w.mesh.vertices_m[base + v] = network.net.position_m[v];
  for (std::size_t k = 0; k < path.skeleton_m.size(); ++k) fused.skeleton_m.push_back(network.net.position_m[ns + k]);
  const physics::Model& model = path.model;
  for (std::size_t s = 0; s < model.spring_count(); ++s) {
    auto map = [&](std::uint32_t node) {
      return node < ns ? base + node : kSkeletonNode | (node - static_cast<std::uint32_t>(ns));
    };
    fused.springs.push_back({map(model.spring_a[s]), map(model.spring_b[s]), model.spring_rest_m[s],
                             model.spring_k_n_per_m[s], model.spring_c_n_s_per_m[s], model.spring_kind[s],
                             model.spring_material[s]});
  }
}

void add_fusion_springs(const RimStrip& strip, const Pathology& path, FusedPathology& fused) {
  const physics::Material material =
      path.type == PathologyType::myoma ? physics::Material::myoma : physics::Material::polyp;
  for (const auto& c : strip.connections) {
    fused.springs.push_back({fused.organ_rim[c[0]], fused.first_vertex + path.rim[c[1]], 0.0,
                             fused.fusion_stiffness_n_per_m, 0.0, physics::SpringKind::fusion, material});
  }
}

// Stage: the local check: the new surface and what surrounds it must not intersect; all of it when
// the organ was deformed to make room (`whole`).
Status check_fused_surface(const WorkMesh& w, const FusedPathology& fused, const HolePlan& plan, bool whole,
                           const std::string& what) {
  const Sphere sphere = enclosing(w.mesh.vertices_m, fused.first_vertex, fused.vertex_count);
  const Vec3 centre = sphere.centre;
  double bound = sphere.radius_m;
  for (auto v : fused.organ_rim) bound = std::max(bound, (w.mesh.vertices_m[v] - centre).norm());
  TriangleMesh near;
  near.vertices_m = w.mesh.vertices_m;
  for (const Triangle& t : w.mesh.triangles) {
    bool close = false;
    for (auto v : t) close = close || (w.mesh.vertices_m[v] - centre).norm() < bound + 2.0 * plan.rim_spacing_m;
    if (close || whole) near.triangles.push_back(t);
  }
  if (auto hits = self_intersections(near, 1); hits.any()) {
    return fail(ErrorKind::does_not_fit, what + " collides with the cavity wall here (" +
                                             std::to_string(hits.pair_count) +
                                             " intersecting triangle pairs after fusion)");
  }
  return Status::ok();
}

// The height must fit the free cavity depth in front of the origin: from p before the hole is cut,
// from Sigma (`level_m` above p) once it is.
Status check_room(const Pathology& path, double depth_m, std::optional<double> level_m, const std::string& what) {
  if (!level_m) {
    if (!(path.height_m > 0.9 * depth_m)) return Status::ok();
    return fail(ErrorKind::does_not_fit, what + " is larger than the cavity here: height " + mm(path.height_m) +
                                             " exceeds 90 % of the free " + "depth " + mm(depth_m) +
                                             " in front of the wall" + kRoomHint);
  }
  if (!(*level_m + path.height_m > 0.9 * depth_m)) return Status::ok();
  return fail(ErrorKind::does_not_fit, what + " is larger than the cavity here: its top at " +
                                           mm(*level_m + path.height_m) +
                                           " from the wall exceeds 90 % of the free depth " + mm(depth_m) + kRoomHint);
}

// Stage (polyps only): a polyp that does not stand straight in front of its wall is bent along the
// cavity (issue #17), its centreline planned with rays on the scene as it is before this fusion
// (earlier pathologies included). Refused when even bent its length exceeds the free path.
Expected<Pathology> bend_to_fit(const WorkMesh& w, const Pathology& path, const Placement& place, const HolePlan& plan,
                                const std::string& what) {
  const MeshQuery scene(w.mesh);
  const LocalRay ray = [&](const Vec3& origin, const Vec3& direction) {
    const auto hit = scene.ray(place.origin_m + plan.R * origin, plan.R * direction, 1e-7, 1.0);
    return hit ? hit->t : std::numeric_limits<double>::infinity();
  };
  const BendPath bend = plan_bend(ray, path, plan.R.transpose() * Vec3(-w.axis));
  if (bend.free_length_m < path.height_m) {
    return fail(ErrorKind::does_not_fit, what + " does not fit the cavity even bent along it: its length " +
                                             mm(path.height_m) + " exceeds the free path " + mm(bend.free_length_m) +
                                             " from its base along the cavity (a polyp up to " +
                                             mm(bend.free_length_m) + ", another location, or a deeper distended " +
                                             "cavity, organ ap_depth, would fit)");
  }
  return bend_along(path, bend);
}

// Whether a straight polyp whose axis looks out of the external os (no wall ahead) ends inside the
// organ: every ray across the axis from its tip meets a wall. Past the os they leave the scene.
bool straight_tip_in_organ(const WorkMesh& w, const Pathology& path, const Placement& place) {
  const Vec3 tip = place.origin_m + path.height_m * place.normal;
  const Vec3 u = place.normal.unitOrthogonal(), v = place.normal.cross(u);
  Placement probe = place;
  probe.origin_m = tip;
  for (const Vec3& across : {u, v, Vec3(-u), Vec3(-v)}) {
    probe.normal = across;
    if (!std::isfinite(free_depth(w, probe))) return false;
  }
  return true;
}

// Milliseconds since the last lap.
class Laps {
 public:
  double lap() {
    const auto now = std::chrono::steady_clock::now();
    const double ms = std::chrono::duration<double, std::milli>(now - last_).count();
    last_ = now;
    return ms;
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

}  // namespace

Expected<FusedPathology> fuse_pathology(WorkMesh& w, const Pathology& path, const Placement& place,
                                        FusionStages* stages) {
  const std::string what = describe(path) + " at " + to_string(place.region);
  if (place.vertex >= w.mesh.vertex_count() || !w.cavity[place.vertex] || w.locked[place.vertex]) {
    return fail(ErrorKind::internal, what + ": the origin point is not a free point of the cavity surface");
  }
  const HolePlan plan = plan_hole(path, place);
  const bool myoma = path.type == PathologyType::myoma;
  // A myoma makes its room (the cavity gives way to it). A polyp too tall for the depth in front of
  // its wall (from p, or from Sigma once the hole is cut) is bent along the cavity instead of
  // refused; one that fits stands straight, as designed.
  const double depth = myoma ? 0.0 : free_depth(w, place);
  std::optional<Pathology> bent;
  const auto room_or_bend = [&](std::optional<double> level_m) -> Status {
    if (bent) return Status::ok();  // checked against the free path along the cavity
    Status fits = check_room(path, depth, level_m, what);
    if (!place.bend_if_needed) return fits;
    if (fits && (std::isfinite(depth) || straight_tip_in_organ(w, path, place))) return fits;
    auto shaped = bend_to_fit(w, path, place, plan, what);
    if (!shaped) return shaped.error();
    bent = std::move(*shaped);
    return Status::ok();
  };
  if (!myoma) {
    if (auto fits = room_or_bend(std::nullopt); !fits) return fits.error();
  }
  // The scene's triangles before this fusion, for the polyp's collisions (a myoma's are against itself).
  const std::vector<Triangle> before_triangles =
      path.type == PathologyType::polyp ? w.mesh.triangles : std::vector<Triangle>{};
  Laps laps;
  Placement at = refine_at(w, place, plan);
  RoomOutcome room;
  if (myoma) {  // the cavity gives way; the base plane may have moved back along the axis
    auto made = make_room(w, path, place, {plan.R, plan.semi_axis_a_m, plan.semi_axis_b_m, plan.rim_spacing_m}, what);
    if (!made) return made.error();
    room = *made;
    at.origin_m = place.origin_m + room.base_level_m * plan.R.col(2);
  }
  const bool room_made = room.largest_move_m > 1e-6;
  const double refine_ms = laps.lap();
  auto hole = cut_hole(w, at, plan.R, plan.semi_axis_a_m, plan.semi_axis_b_m, what);
  if (!hole) return hole.error();
  const double cut_ms = laps.lap();
  // The base sits on Sigma, so the height counts from there (a large hole on a curved wall lifts it).
  const SurfaceLevel level = surface_level(w, at, plan, hole->rim);
  if (myoma) {  // from its base, after the room was made
    Placement base = place;
    base.origin_m = level.origin_m;
    if (auto fits = check_room(path, free_depth(w, base, &hole->removed), std::nullopt, what); !fits)
      return fits.error();
  } else if (auto fits = room_or_bend(level.sigma_m); !fits) {
    return fits.error();
  }
  const Pathology& shape = bent ? *bent : path;
  const ProjectedRims rims = project_rims(w, shape, plan, level, hole->rim);
  const RimStrip strip = triangulate_rims(rims.organ, rims.pathology, rims.pathology_normals);
  const double strip_ms = laps.lap();
  FusedPathology fused = merge(w, shape, place, plan, level, *hole, strip, stages);
  RimNetwork network = relax_rim_springs(w, shape, plan, level, strip, fused);
  if (myoma) pull_lining(w, plan, strip, fused);
  fused.room_pushed_m = room.pushed_m;
  fused.room_widened_m = room.widened_m;
  fused.room_flattened_m = room.flattened_m;
  const double relax_ms = laps.lap();
  if (path.type == PathologyType::myoma) {
    auto moved = resolve_myoma_collisions(w, path, network, *hole, plan, fused.first_vertex, what);
    if (!moved) {
      fused.collision_corrected = 0;
      return moved.error();
    }
    fused.collision_corrected = moved->corrected;
    fused.collision_max_move_m = moved->max_move_m;
  } else {
    const CollisionOutcome moved = resolve_polyp_collisions(w, shape, before_triangles, plan, network);
    fused.collision_corrected = moved.corrected;
    fused.collision_max_move_m = moved.max_move_m;
    fused.relax_residual_n = max_free_force(network.net);
    fused.bent = bent.has_value();
  }
  write_back(w, shape, network, fused);
  add_fusion_springs(strip, shape, fused);
  if (auto checked = check_fused_surface(w, fused, plan, room_made, what); !checked) return checked.error();
  fused.timings_ms = {refine_ms, cut_ms, strip_ms, relax_ms, laps.lap()};
  if (stages) stages->after_relaxation = w.mesh;
  return fused;
}
std::vector<std::int64_t> compact(WorkMesh& w, std::vector<FusedPathology>& fused) {
  const std::size_t nv = w.mesh.vertex_count();
  std::vector<std::int64_t> map(nv, -1);
  for (const Triangle& t : w.mesh.triangles)
    for (auto v : t) map[v] = 0;
  std::int64_t next = 0;
  for (auto& m : map)
    if (m == 0) m = next++;
  WorkMesh out;
  out.wall_thickness_m = w.wall_thickness_m;
  out.axis = w.axis;
  for (std::size_t v = 0; v < nv; ++v) {
    if (map[v] < 0) continue;
    out.mesh.vertices_m.push_back(w.mesh.vertices_m[v]);
    out.mesh.tissue.push_back(w.mesh.tissue[v]);
    out.region.push_back(w.region[v]);
    out.cavity.push_back(w.cavity[v]);
    out.locked.push_back(w.locked[v]);
    const std::int32_t partner = w.wall_partner[v];
    out.wall_partner.push_back(partner >= 0 && map[static_cast<std::size_t>(partner)] >= 0
                                   ? static_cast<std::int32_t>(map[static_cast<std::size_t>(partner)])
                                   : -1);
  }
  auto remap = [&](std::uint32_t v) { return static_cast<std::uint32_t>(map[v]); };
  for (const Triangle& t : w.mesh.triangles) out.mesh.triangles.push_back({remap(t[0]), remap(t[1]), remap(t[2])});
  for (auto& f : fused) {
    f.first_vertex = remap(f.first_vertex);
    for (auto& v : f.organ_rim) v = remap(v);
    for (auto& v : f.pathology_rim) v = remap(v);
    for (auto& t : f.strip) t = {remap(t[0]), remap(t[1]), remap(t[2])};
    for (auto& s : f.springs) {
      if (!(s.a & kSkeletonNode)) s.a = remap(s.a);
      if (!(s.b & kSkeletonNode)) s.b = remap(s.b);
    }
  }
  w = std::move(out);
  return map;
}

}  // namespace hysim::pathology
