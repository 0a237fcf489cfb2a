// Room for a myoma of clinical size (room.hpp): three fibre-monotone maps of the work mesh.
#include "pathology/room.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>
#include <unordered_map>
#include <vector>

#include "pathology/uterus.hpp"

namespace hysim::pathology {
namespace {

std::string mm(double metres) {
  std::ostringstream out;
  out.precision(3);
  out << metres * 1e3 << " mm";
  return out.str();
}

double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

// 1 on [lo, hi], falling smoothly to 0 over `ramp` on either side. Its slope is at most 1.5 / ramp.
double plateau(double x, double lo, double hi, double ramp) {
  if (x < lo) return smoothstep(1.0 - (lo - x) / ramp);
  if (x > hi) return smoothstep(1.0 - (x - hi) / ramp);
  return 1.0;
}

// The myoma's radius about its axis per height over its base plane, in bins.
struct Envelope {
  double height_m = 0.0;
  double bin_m = 0.0;
  double max_radius_m = 0.0;
  double widest_at_m = 0.0;  // height of the widest bin
  std::vector<double> radius_m;

  // Largest radius over heights [lo, hi] (0 where the myoma is not).
  double over(double lo, double hi) const {
    lo = std::max(lo, 0.0);
    hi = std::min(hi, height_m);
    if (hi < lo) return 0.0;
    const auto last = static_cast<std::ptrdiff_t>(radius_m.size()) - 1;
    const auto a = std::clamp(static_cast<std::ptrdiff_t>(lo / bin_m), std::ptrdiff_t{0}, last);
    const auto b = std::clamp(static_cast<std::ptrdiff_t>(hi / bin_m), std::ptrdiff_t{0}, last);
    double r = 0.0;
    for (auto k = a; k <= b; ++k) r = std::max(r, radius_m[static_cast<std::size_t>(k)]);
    return r;
  }
};

Envelope envelope_of(const Pathology& path) {
  Envelope env;
  env.height_m = std::max(path.height_m, 1e-6);
  const std::size_t bins = 32;
  env.bin_m = env.height_m / static_cast<double>(bins);
  env.radius_m.assign(bins, 0.0);
  for (const Vec3& x : path.surface.vertices_m) {
    const auto k = std::min(bins - 1, static_cast<std::size_t>(std::max(0.0, x.z()) / env.bin_m));
    env.radius_m[k] = std::max(env.radius_m[k], std::sqrt(x.x() * x.x() + x.y() * x.y()));
  }
  for (std::size_t k = 0; k < bins; ++k) {
    if (env.radius_m[k] > env.max_radius_m) {
      env.max_radius_m = env.radius_m[k];
      env.widest_at_m = (static_cast<double>(k) + 0.5) * env.bin_m;
    }
  }
  return env;
}

// The placement's frame: local = R^T (x - origin); z along the axis into the cavity.
struct Frame {
  Vec3 origin;
  Eigen::Matrix3d R;
  Vec3 local(const Vec3& x) const { return R.transpose() * (x - origin); }
  Vec3 world(const Vec3& l) const { return origin + R * l; }
};

// A map of space as the room's stages define it.
using PointMap = std::function<Vec3(const Vec3&)>;

std::uint64_t undirected(std::uint32_t a, std::uint32_t b) {
  return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
}

// Everything the three maps need about the myoma and the hole.
struct RoomGeometry {
  Frame frame;
  Envelope env;
  double hole_a_m = 0, hole_b_m = 0, hole_reach_m = 0;
  double top_clearance_m = 0, side_clearance_m = 0;
  double wall_m = 0;
};

// Distance of a local point from the axis.
double planar(const Vec3& l) { return std::sqrt(l.x() * l.x() + l.y() * l.y()); }

// Elliptic radius of a local point relative to the hole (1 on its boundary).
double hole_radius(const RoomGeometry& g, const Vec3& l) {
  return std::sqrt((l.x() / g.hole_a_m) * (l.x() / g.hole_a_m) + (l.y() / g.hole_b_m) * (l.y() / g.hole_b_m));
}

bool movable(const WorkMesh& w, std::uint32_t v) { return w.cavity[v] && !w.locked[v]; }

// Stage: the base plane: the mean height of the cavity around the hole's boundary.
double base_level(const WorkMesh& w, const RoomGeometry& g) {
  double sum = 0.0;
  std::size_t count = 0;
  for (std::uint32_t v = 0; v < w.mesh.vertex_count(); ++v) {
    if (!movable(w, v)) continue;
    const Vec3 l = g.frame.local(w.mesh.vertices_m[v]);
    const double e = hole_radius(g, l);
    if (e > 0.85 && e < 1.15 && std::abs(l.z()) < g.hole_reach_m) sum += l.z(), ++count;
  }
  return count ? sum / static_cast<double>(count) : 0.0;
}

// The largest height of the base area over the base plane.
double base_spread(const WorkMesh& w, const RoomGeometry& g, double level) {
  double spread = 0.0;
  for (std::uint32_t v = 0; v < w.mesh.vertex_count(); ++v) {
    if (!movable(w, v)) continue;
    const Vec3 l = g.frame.local(w.mesh.vertices_m[v]);
    if (hole_radius(g, l) < 1.15 && std::abs(l.z()) < g.hole_reach_m)
      spread = std::max(spread, std::abs(l.z() - level));
  }
  return spread;
}

// Stage: flatten: t -> t + (level - t) beta(e) tau(t - level). beta < 1 depends on the point's
// place across the axis only, tau is 1 near the plane and 0 beyond twice `band`; along each
// axis-parallel line the map is monotone (its slope is 1 - beta tau + (level - t) beta tau' >=
// 1 - beta > 0).
PointMap flattening(const RoomGeometry& g, double level, double spread) {
  const double band = std::min(spread, 0.35 * g.wall_m);
  const double beta0 = 0.85;
  const double fade = std::max(0.5, 4e-3 / g.hole_reach_m);  // in elliptic radius units
  return [g, level, band, beta0, fade](const Vec3& x) {
    Vec3 l = g.frame.local(x);
    const double d = l.z() - level;
    if (std::abs(d) >= 2.0 * band) return x;
    const double beta = beta0 * plateau(hole_radius(g, l), 0.0, 1.15, fade);
    const double tau = plateau(d, -band, band, band);
    l.z() -= d * beta * tau;
    return g.frame.world(l);
  };
}

// The wall in front of the myoma: cavity vertices facing back at its base, farther than two side
// clearances above the base plane (nearer ones are the side walls curling round, for the widening),
// within its width at or above their height, closer than its top plus the clearance. Returns the
// push they need and the height of the nearest of them.
struct PushNeed {
  double push_m = 0.0;
  double nearest_m = std::numeric_limits<double>::infinity();
};
bool in_front(const RoomGeometry& g, double z, const Vec3& normal) {
  return z > 2.0 * g.side_clearance_m && normal.dot(g.frame.R.col(2)) < -0.3;
}
PushNeed push_needed(const WorkMesh& w, const RoomGeometry& g, double level, const std::vector<Vec3>& normals) {
  PushNeed need;
  const double h = g.env.height_m, top = h + g.top_clearance_m, c = g.side_clearance_m;
  for (std::uint32_t v = 0; v < w.mesh.vertex_count(); ++v) {
    if (!movable(w, v)) continue;
    const Vec3 l = g.frame.local(w.mesh.vertices_m[v]);
    const double z = l.z() - level;
    if (!in_front(g, z, normals[v]) || z >= top) continue;
    const double blocking = g.env.over(z - c, h) + c;
    if (planar(l) >= blocking) continue;
    need.push_m = std::max(need.push_m, top - z);
    need.nearest_m = std::min(need.nearest_m, z);
  }
  return need;
}

// Stage: push, along every axis-parallel line (a plateau b(r) across the axis, a rising step s(t)
// from z0 to z1 above the base plane): forward t -> t + A b s moves the wall in front away;
// backward t -> t - A b (1 - s) moves the base and what is behind it back instead. Both are
// monotone in t.
PointMap pushing(const RoomGeometry& g, double level, double push_m, double z0, double z1, double fade_m,
                 bool forward) {
  const double reach = g.env.max_radius_m + g.side_clearance_m;
  return [g, level, push_m, z0, z1, fade_m, forward, reach](const Vec3& x) {
    Vec3 l = g.frame.local(x);
    const double b = plateau(planar(l), 0.0, reach, fade_m);
    if (b <= 0.0) return x;
    const double s = smoothstep((l.z() - level - z0) / (z1 - z0));
    l.z() += forward ? push_m * b * s : -push_m * b * (1.0 - s);
    return g.frame.world(l);
  };
}

// The widening's shape: sigma(z) over the height above the base plane (a plateau from below the
// base, where the side walls curl round it, to the top plus the clearance), gamma(r) rising from 0
// on the axis.
struct Widening {
  double below_m = 0.0;  // the plateau starts this far below the base plane
  double ramp_m = 0.0;   // and fades over this
  double core_m = 0.0;   // gamma's scale near the axis
  double height(double z, double top) const { return plateau(z, -below_m, top, ramp_m); }
  double gamma(double r) const { return r / std::hypot(r, core_m); }
};

// The walls beside the myoma and its hole: cavity vertices not facing along the axis as the base
// does, and not in front, closer to the axis than the myoma's width at their height (or, near the
// base plane, than the hole) plus the clearance. Returns the largest push D of the widening that
// takes each of them out (D sigma gamma >= what it lacks); points it cannot reach well
// (sigma gamma < 0.5) are left to the collision step.
double widen_needed(const WorkMesh& w, const RoomGeometry& g, double level, const std::vector<Vec3>& normals,
                    const Widening& shape) {
  const double h = g.env.height_m, top = h + g.top_clearance_m, c = g.side_clearance_m;
  const Vec3 axis = g.frame.R.col(2);
  double d_max = 0.0;
  for (std::uint32_t v = 0; v < w.mesh.vertex_count(); ++v) {
    if (!movable(w, v) || normals[v].dot(axis) > 0.5) continue;
    const Vec3 l = g.frame.local(w.mesh.vertices_m[v]);
    const double z = l.z() - level;
    if (z < -shape.below_m || z > top || in_front(g, z, normals[v])) continue;
    const double r = planar(l);
    double wanted = g.env.over(z - c, z + c);
    if (z < 0.5 * g.hole_reach_m) wanted = std::max(wanted, g.hole_reach_m);
    const double lacks = wanted + c - r;
    if (lacks <= 0.0) continue;
    const double reach = shape.height(z, top) * shape.gamma(r);
    if (reach < 0.5) continue;
    d_max = std::max(d_max, lacks / reach);
  }
  return d_max;
}

// Stage: widen: in every plane across the axis, r -> r + D sigma(t) gamma(r) kappa(r); gamma rises
// from 0 on the axis, kappa is a plateau to `outer` falling over `fade` > 1.5 D, so the radial
// slope stays above 1 - 1.5 D / fade > 0: monotone along every ray from the axis.
PointMap widening(const RoomGeometry& g, double level, double d, const Widening& shape, double outer_m, double fade_m) {
  const double top = g.env.height_m + g.top_clearance_m;
  return [g, level, d, shape, outer_m, fade_m, top](const Vec3& x) {
    Vec3 l = g.frame.local(x);
    const double sigma = shape.height(l.z() - level, top);
    const double r = planar(l);
    if (sigma <= 0.0 || r <= 0.0) return x;
    const double kappa = plateau(r, 0.0, outer_m, fade_m);
    if (kappa <= 0.0) return x;
    const double scale = (r + d * sigma * shape.gamma(r) * kappa) / r;
    l.x() *= scale;
    l.y() *= scale;
    return g.frame.world(l);
  };
}

// Stage: refine where the map bends more than the straight triangles can follow (an edge whose
// midpoint the map takes farther than `tolerance` from the mapped edge's midpoint), by
// longest-edge bisection, then move every vertex. Edges of pathologies and rims stay.
void apply(WorkMesh& w, const PointMap& map, double tolerance) {
  auto& m = w.mesh;
  const std::size_t limit = 3 * m.vertex_count();
  std::vector<Vec3> mapped;
  for (int pass = 0; pass < 16 && m.vertex_count() < limit; ++pass) {
    // Only triangles the map moves can bend.
    mapped.resize(m.vertex_count());
    for (std::size_t v = 0; v < m.vertex_count(); ++v) mapped[v] = map(m.vertices_m[v]);
    auto moved = [&](std::uint32_t v) { return mapped[v] != m.vertices_m[v]; };
    std::vector<std::uint32_t> bent;
    for (std::uint32_t t = 0; t < m.triangles.size(); ++t) {
      const Triangle& tri = m.triangles[t];
      if (!moved(tri[0]) && !moved(tri[1]) && !moved(tri[2])) continue;
      for (std::size_t k = 0; k < 3; ++k) {
        const std::uint32_t a = tri[k], b = tri[(k + 1) % 3];
        if ((map(0.5 * (m.vertices_m[a] + m.vertices_m[b])) - 0.5 * (mapped[a] + mapped[b])).norm() > tolerance) {
          bent.push_back(t);
          break;
        }
      }
    }
    if (bent.empty()) break;
    std::unordered_map<std::uint64_t, std::array<std::int64_t, 2>> edges;
    edges.reserve(2 * m.triangle_count());
    for (std::uint32_t t = 0; t < m.triangles.size(); ++t) {
      const Triangle& tri = m.triangles[t];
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
    // Each bent triangle splits the end of its longest-edge propagation path (Rivara).
    std::vector<std::uint64_t> splits;
    for (const std::uint32_t t : bent) {
      std::int64_t at = t;
      for (int step = 0; step < 8; ++step) {
        const std::uint64_t key = longest_of(at);
        const auto& pair = edges[key];
        const std::int64_t other = pair[0] == at ? pair[1] : pair[0];
        if (other < 0 || longest_of(other) == key) {
          splits.push_back(key);
          break;
        }
        at = other;
      }
    }
    std::sort(splits.begin(), splits.end());
    splits.erase(std::unique(splits.begin(), splits.end()), splits.end());
    std::vector<std::uint8_t> touched(m.triangle_count(), 0);
    std::size_t done = 0;
    for (const std::uint64_t key : splits) {
      const auto a = static_cast<std::uint32_t>(key >> 32), b = static_cast<std::uint32_t>(key & 0xffffffffu);
      if (w.locked[a] || w.locked[b]) continue;
      const auto pair = edges[key];
      if (pair[1] < 0 || touched[static_cast<std::size_t>(pair[0])] || touched[static_cast<std::size_t>(pair[1])])
        continue;
      const bool cavity = w.cavity[a] && w.cavity[b];
      const std::uint32_t mid =
          w.add_vertex(0.5 * (m.vertices_m[a] + m.vertices_m[b]), m.tissue[a], w.region[a], cavity, false);
      w.wall_partner[mid] = cavity ? w.wall_partner[a] : -1;
      for (auto t : pair) {
        touched[static_cast<std::size_t>(t)] = 1;
        Triangle& tri = m.triangles[static_cast<std::size_t>(t)];
        while (!((tri[0] == a && tri[1] == b) || (tri[0] == b && tri[1] == a))) tri = {tri[1], tri[2], tri[0]};
        const Triangle old = tri;
        tri = {old[0], mid, old[2]};
        m.triangles.push_back({mid, old[1], old[2]});
      }
      ++done;
    }
    if (done == 0) break;
  }
  for (auto& x : m.vertices_m) x = map(x);
}

}  // namespace

double room_top_clearance_m(double height_m) { return std::max(0.002, height_m / 0.85 - height_m); }
double room_side_clearance_m(double diameter_m) { return std::max(0.0015, 0.05 * diameter_m); }

Expected<RoomOutcome> make_room(WorkMesh& w, const Pathology& path, const Placement& place, const RoomRequest& request,
                                const std::string& what) {
  RoomGeometry g;
  g.frame = {place.origin_m, request.frame};
  g.env = envelope_of(path);
  g.hole_a_m = request.hole_semi_axis_a_m;
  g.hole_b_m = request.hole_semi_axis_b_m;
  g.hole_reach_m = std::max(g.hole_a_m, g.hole_b_m);
  g.top_clearance_m = room_top_clearance_m(path.height_m);
  g.side_clearance_m = room_side_clearance_m(path.max_width_m > 0 ? path.max_width_m : 2.0 * g.env.max_radius_m);
  g.wall_m = w.wall_thickness_m;
  const std::vector<Vec3> before = w.mesh.vertices_m;

  RoomOutcome out;

  // The external os (the organ frame's origin) stays where the hysteroscope enters: the maps fade
  // out before it, or the push moves the base back instead of the wall in front.
  const Vec3 os = g.frame.local(Vec3::Zero());
  const double os_r = planar(os);
  Widening shape;
  shape.below_m = 0.5 * g.hole_reach_m;
  shape.ramp_m = std::max(0.003, 0.35 * g.env.height_m);
  shape.core_m = 0.15 * g.env.max_radius_m;
  const double top = g.env.height_m + g.top_clearance_m;
  // Beyond its width the place is a poor one (a fold or a corner of the cavity): another is tried.
  const double largest_widen = kMaxRoomPushM;
  const double tolerance = std::max(1.5e-4, 0.07 * request.rim_spacing_m);
  double level = 0.0;
  for (int round = 0; round < 4; ++round) {
    bool moved = false;
    // Widen: the side walls out of the hole's and the myoma's way.
    const double d = widen_needed(w, g, level, vertex_normals(w.mesh), shape);
    if (d > largest_widen)
      return fail(ErrorKind::does_not_fit, what + " would need the walls beside it widened by " + mm(d) +
                                               " here, more than its width: choose another location or size");
    if (d > 1e-5) {
      double outer = std::max(g.env.max_radius_m, g.hole_reach_m) + g.side_clearance_m + 1.2 * g.wall_m;
      const double fade = 1.6 * d + 0.002;
      const double os_z = os.z() - level;
      if (os_z > -shape.below_m - shape.ramp_m && os_z < top + shape.ramp_m)
        outer = std::min(outer, os_r - 0.005 - fade);
      if (outer < std::max(g.env.max_radius_m, g.hole_reach_m) + g.side_clearance_m)
        return fail(ErrorKind::does_not_fit, what + " needs the walls beside it widened by " + mm(d) +
                                                 ", which would move the cervix: choose another location or size");
      apply(w, widening(g, level, d, shape, outer, fade), tolerance);
      out.widened_m += d;
      moved = true;
    }
    // The base plane, and the base area drawn onto it, once the side walls are out of the way.
    if (round == 0) {
      level = base_level(w, g);
      out.flattened_m = base_spread(w, g, level);
      if (out.flattened_m > 1e-5) apply(w, flattening(g, level, out.flattened_m), tolerance);
    }
    // Push: the wall in front away, or the base and what is behind it back, whichever leaves the
    // external os where it is (the step between them passes beside it).
    const PushNeed need = push_needed(w, g, level, vertex_normals(w.mesh));
    if (need.push_m > 1e-5) {
      const double reach = g.env.max_radius_m + g.side_clearance_m;
      const double os_z = os.z() - level, margin = 0.004;
      double z1 = std::max(need.nearest_m, 1e-4), z0 = std::min(0.5 * z1, g.side_clearance_m);
      double fade = std::max({need.push_m, 0.5 * reach, 0.004});
      const bool beside = os_r > reach + fade + margin;
      bool forward = true;
      if (!beside) {
        if (os_z + margin < z1 && os_z + margin > z0 - margin) {
          z0 = std::max(z0, os_z + margin);  // forward, the step above the os
        } else if (os_z - margin > z0 && os_z - margin < z1 + margin) {
          z1 = std::min(z1, os_z - margin);  // backward, the step below it
          forward = false;
        } else {
          forward = os_z < z0;  // the os on the side that stays
        }
        if (z1 - z0 < 1e-3) fade = std::min(fade, os_r - reach - margin);
      }
      if (fade < 0.002 || z1 - z0 < 1e-4)
        return fail(ErrorKind::does_not_fit, what + " needs the wall in front of it pushed by " + mm(need.push_m) +
                                                 ", which would move the cervix: choose another location or size");
      apply(w, pushing(g, level, need.push_m, z0, z1, fade, forward), tolerance);
      if (!forward) level -= need.push_m;  // the base moved back with the plane
      out.pushed_m += need.push_m;
      moved = true;
    }
    out.rounds = round + 1;
    if (!moved) break;
  }
  out.base_level_m = level;
  if (out.pushed_m > kMaxRoomPushM || out.widened_m > kMaxRoomPushM)
    return fail(ErrorKind::does_not_fit, what + " would need the uterus enlarged by " +
                                             mm(std::max(out.pushed_m, out.widened_m)) + ", more than " +
                                             mm(kMaxRoomPushM) + ": choose another location or size");
  for (std::uint32_t v = 0; v < before.size(); ++v) {
    const double move = (w.mesh.vertices_m[v] - before[v]).norm();
    if (w.locked[v] && move > 1e-7)
      return fail(ErrorKind::does_not_fit,
                  what + " needs room that would move an earlier pathology: choose another location or size");
    if (before[v].norm() < 0.010 && move > 1e-4)
      return fail(ErrorKind::does_not_fit,
                  what + " needs room that would move the external os: choose another location or size");
    out.largest_move_m = std::max(out.largest_move_m, move);
  }
  return out;
}

}  // namespace hysim::pathology
