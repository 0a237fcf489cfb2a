// Bending a designed polyp along the cavity (see polyp_bend.hpp and docs/fusion.md).
#include "pathology/polyp_bend.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "pathology/uterus.hpp"

namespace hysim::pathology {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Rotation that turns T toward B by phi (about T x B).
Eigen::Matrix3d turn(const Vec3& t, const Vec3& b, double phi) {
  return Eigen::AngleAxisd(phi, t.cross(b).normalized()).toRotationMatrix();
}

// Largest distance of the polyp's surface points from its axis, per slab [k step, (k + 1) step) of z.
std::vector<double> radius_profile(const Pathology& polyp, double step_m, std::size_t slabs) {
  std::vector<double> radius(slabs, 0.0);
  for (const Vec3& x : polyp.surface.vertices_m) {
    const auto k = static_cast<std::size_t>(std::clamp(std::floor(x.z() / step_m), 0.0, double(slabs - 1)));
    radius[k] = std::max(radius[k], std::hypot(x.x(), x.y()));
  }
  return radius;
}

// The centreline and its frame at sigma along one step's arc.
Eigen::Matrix3d along(const BendPath::Step& step, double sigma, Vec3& centre_m) {
  const Vec3 t = step.frame.col(2);
  if (step.curvature_per_m <= 0.0) {
    centre_m = step.start_m + sigma * t;
    return step.frame;
  }
  const double kappa = step.curvature_per_m, phi = kappa * sigma;
  centre_m = step.start_m + (std::sin(phi) / kappa) * t + ((1.0 - std::cos(phi)) / kappa) * step.towards;
  return turn(t, step.towards, phi) * step.frame;
}

}  // namespace

Eigen::Matrix3d BendPath::frame_at(double s_m, Vec3& centre_m) const {
  if (steps.empty()) {
    centre_m = Vec3(0, 0, s_m);
    return Eigen::Matrix3d::Identity();
  }
  const std::size_t last = steps.size() - 1;
  const auto k = std::min(last, static_cast<std::size_t>(std::max(0.0, std::floor(s_m / step_m))));
  const double sigma = s_m - step_m * static_cast<double>(k);
  if (k == last && sigma > step_m) {  // beyond the end: straight on along the end tangent
    Vec3 end;
    const Eigen::Matrix3d f = along(steps[last], step_m, end);
    centre_m = end + (sigma - step_m) * f.col(2);
    return f;
  }
  return along(steps[k], sigma, centre_m);
}

namespace {

// One plan; `avoid` (if not zero) excludes the turns toward its side (the second pass of plan_bend).
BendPath plan_once(const LocalRay& ray, const Pathology& polyp, const Vec3& down, const Vec3& avoid) {
  const double length = polyp.height_m;
  BendPath path;
  path.step_m = std::max(length / 48.0, 0.25e-3);
  const auto n_steps = static_cast<std::size_t>(std::ceil(length / path.step_m));
  // A little above the socket: the rim and its neighbouring ring stay as designed.
  path.start_m = std::clamp(0.1 * length, 0.5e-3, 2e-3);
  const std::vector<double> radius = radius_profile(polyp, path.step_m, n_steps + 1);
  auto local_radius = [&](std::size_t k) {
    double r = 0.0;
    for (std::size_t j = (k > 0 ? k - 1 : 0); j <= std::min(k + 2, n_steps); ++j) r = std::max(r, radius[j]);
    return std::max(r, 0.2e-3);
  };
  // Free room along d from c for a body of radius r: the centre ray and four at half the radius
  // around it (a thin ray slips along a wall the polyp's body cannot).
  auto thick_room = [&](const Vec3& c, const Vec3& d, double r) {
    const Vec3 u = d.unitOrthogonal(), v = d.cross(u);
    double room = ray(c, d);
    for (const Vec3& off : {u, Vec3(-u), v, Vec3(-v)}) room = std::min(room, ray(c + 0.5 * r * off, d));
    return room;
  };
  Vec3 c = Vec3::Zero();
  Eigen::Matrix3d frame = Eigen::Matrix3d::Identity();
  const Vec3 axis0 = Vec3::UnitZ();
  path.free_length_m = 0.0;
  for (std::size_t k = 0; k < n_steps; ++k) {
    const double s = path.step_m * static_cast<double>(k);
    const double r = local_radius(k);
    const double remaining = length - s;
    BendPath::Step step;
    step.start_m = c;
    step.frame = frame;
    const Vec3 t = frame.col(2);
    const double ahead = thick_room(c, t, r);
    if (s >= path.start_m && ahead < remaining + r) {
      // The candidate directions within 90 degrees of the tangent, scored by the room they have up
      // to what the rest of the polyp needs, weighted toward the os (a pedunculated polyp hangs
      // down the cavity, Table 1; a cervical one lies toward the external os); the smallest turn
      // wins a tie.
      const double enough = remaining + r;
      auto score = [&](const Vec3& d, double room) {
        return std::min(room, enough) * (1.0 + 0.5 * std::max(0.0, d.dot(down)));
      };
      Vec3 best = t;
      double best_score = score(t, ahead);
      for (int a = 1; a <= 6; ++a) {
        const double alpha = 15.0 * a * kDeg;
        for (int b = 0; b < 12; ++b) {
          const double beta = 30.0 * b * kDeg;
          const Vec3 d =
              std::cos(alpha) * t + std::sin(alpha) * (std::cos(beta) * frame.col(0) + std::sin(beta) * frame.col(1));
          if (d.dot(axis0) < std::cos(120.0 * kDeg)) continue;  // not back toward its own wall
          if (d.dot(avoid) > 0.0) continue;
          if (!(score(d, ray(c, d)) > best_score)) continue;  // the thin ray bounds the thick one
          const double value = score(d, thick_room(c, d, r));
          if (value > best_score) best_score = value, best = d;
        }
      }
      const double wanted = std::acos(std::clamp(best.dot(t), -1.0, 1.0));
      if (wanted > 1e-9) {
        step.towards = (best - best.dot(t) * t).normalized();
        // Never tighter than 1.3 x the radius here: the inner side of a ring keeps a positive length.
        step.curvature_per_m = std::min(1.0 / (1.3 * r), wanted / path.step_m);
      }
    }
    // Advance along the step's arc; the step is free if the polyp's front (half its radius ahead of
    // the centreline) stays off the wall.
    Vec3 next;
    const Eigen::Matrix3d next_frame = [&] {
      if (step.curvature_per_m <= 0.0) {
        next = c + path.step_m * t;
        return frame;
      }
      const double phi = step.curvature_per_m * path.step_m;
      next = c + (std::sin(phi) / step.curvature_per_m) * t +
             ((1.0 - std::cos(phi)) / step.curvature_per_m) * step.towards;
      return Eigen::Matrix3d(turn(t, step.towards, phi) * frame);
    }();
    const Vec3 chord = next - c;
    if (ray(c, chord.normalized()) < chord.norm() + 0.5 * r) break;
    // Still in the cavity: every ray across the tangent meets a wall (past the external os they
    // leave the scene; the polyp stays inside the organ).
    bool enclosed = true;
    for (int side = 0; side < 4; ++side) {
      const Vec3 across = (side < 2 ? 1.0 : -1.0) * next_frame.col(side % 2);
      step.across_m[static_cast<std::size_t>(side)] = ray(next, across);
      enclosed = enclosed && std::isfinite(step.across_m[static_cast<std::size_t>(side)]);
    }
    if (!enclosed) break;
    // Nor onto itself: away from the centreline's earlier parts by both radii (neighbours along the
    // arc, within pi times the radii, are exempt).
    bool clear = true;
    for (std::size_t j = 0; j + 1 < k && clear; ++j) {
      const double rj = local_radius(j), arc = s + path.step_m - path.step_m * static_cast<double>(j);
      if (arc > std::numbers::pi * (r + rj)) clear = (next - path.steps[j].start_m).norm() > r + rj;
    }
    if (!clear) break;
    if (step.curvature_per_m > 0.0 && path.first_turn.isZero()) path.first_turn = step.towards;
    path.steps.push_back(step);
    path.free_length_m = s + path.step_m;
    c = next;
    frame = next_frame;
  }
  path.free_length_m = std::min(path.free_length_m, length);
  if (path.steps.size() == n_steps) path.free_length_m = length;
  path.turn_rad = std::acos(std::clamp(frame.col(2).dot(axis0), -1.0, 1.0));
  return path;
}

}  // namespace

BendPath plan_bend(const LocalRay& ray, const Pathology& polyp, const Vec3& down) {
  BendPath path = plan_once(ray, polyp, down, Vec3::Zero());
  if (path.free_length_m >= polyp.height_m || path.first_turn.isZero()) return path;
  // Blocked after turning one way (e.g. toward the external os, out of the organ): the other way
  // along the cavity may hold it.
  BendPath other = plan_once(ray, polyp, down, path.first_turn);
  return other.free_length_m > path.free_length_m ? other : path;
}

namespace {

// The cross-section's fit per step: offsets o1, o2 and factors f1, f2 (see bend_along).
struct Fit {
  double o1 = 0, o2 = 0, f1 = 1, f2 = 1;
};

std::vector<Fit> fit_to_room(const Pathology& polyp, const BendPath& path) {
  const std::size_t n = path.steps.size();
  std::vector<double> e1(n, 0.0), e2(n, 0.0);  // the design's half-extents along x and y per slab
  for (const Vec3& x : polyp.surface.vertices_m) {
    const double k = std::floor(x.z() / path.step_m);
    if (k < 0.0 || k >= static_cast<double>(n)) continue;
    const auto j = static_cast<std::size_t>(k);
    e1[j] = std::max(e1[j], std::abs(x.x()));
    e2[j] = std::max(e2[j], std::abs(x.y()));
  }
  // Per step: the smallest shift off the nearer wall that holds the cross-section, and a squeeze only
  // where even centred it does not fit (a squeeze on one axis widens the other, up to its room).
  const double margin = 0.3e-3;
  auto axis_fit = [&](double plus, double minus, double extent, double& offset, double& factor) {
    if (!(std::isfinite(plus) && std::isfinite(minus)) || extent <= 0.0) return;
    const double half = 0.5 * (plus + minus) - margin;
    factor = std::clamp(half / extent, 0.35, 1.0);
    const double e = factor * extent;
    offset = std::clamp(0.0, e - (minus - margin), (plus - margin) - e);
    if (e - (minus - margin) > (plus - margin) - e) offset = 0.5 * (plus - minus);
  };
  std::vector<Fit> raw(n);
  for (std::size_t k = 0; k < n; ++k) {
    const auto& a = path.steps[k].across_m;
    Fit& f = raw[k];
    if (path.step_m * static_cast<double>(k + 1) <= path.start_m) continue;
    axis_fit(a[0], a[2], e1[k], f.o1, f.f1);
    axis_fit(a[1], a[3], e2[k], f.o2, f.f2);
    if (f.f1 < 1.0 && f.f2 >= 1.0 && e2[k] > 0)
      f.f2 = std::clamp(1.0 / f.f1, 1.0, std::max(1.0, (0.5 * (a[1] + a[3]) - margin) / e2[k]));
    if (f.f2 < 1.0 && f.f1 >= 1.0 && e1[k] > 0)
      f.f1 = std::clamp(1.0 / f.f2, 1.0, std::max(1.0, (0.5 * (a[0] + a[2]) - margin) / e1[k]));
  }
  // Ramped: a shift or squeeze a step needs is reached there and fades out along s with a slope of at
  // most 0.5 (shift) or 0.25 per mm (factor), from zero at the start: the upper envelope.
  std::vector<Fit> fit(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double sk = path.step_m * (static_cast<double>(k) + 0.5);
    double up1 = 0, dn1 = 0, up2 = 0, dn2 = 0, sq1 = 0, sq2 = 0, wd1 = 0, wd2 = 0;
    for (std::size_t j = 0; j < n; ++j) {
      const double d = std::abs(sk - path.step_m * (static_cast<double>(j) + 0.5));
      up1 = std::max(up1, raw[j].o1 - 0.5 * d), dn1 = std::max(dn1, -raw[j].o1 - 0.5 * d);
      up2 = std::max(up2, raw[j].o2 - 0.5 * d), dn2 = std::max(dn2, -raw[j].o2 - 0.5 * d);
      sq1 = std::max(sq1, (1.0 - raw[j].f1) - 250.0 * d), sq2 = std::max(sq2, (1.0 - raw[j].f2) - 250.0 * d);
      wd1 = std::max(wd1, (raw[j].f1 - 1.0) - 250.0 * d), wd2 = std::max(wd2, (raw[j].f2 - 1.0) - 250.0 * d);
    }
    const double from_start = std::max(0.0, sk - path.start_m);
    auto cap = [&](double v, double slope) { return std::min(v, slope * from_start); };
    fit[k] = {cap(up1, 0.5) - cap(dn1, 0.5), cap(up2, 0.5) - cap(dn2, 0.5),
              1.0 - cap(sq1, 250.0) + (sq1 > 0 ? 0.0 : cap(wd1, 250.0)),
              1.0 - cap(sq2, 250.0) + (sq2 > 0 ? 0.0 : cap(wd2, 250.0))};
  }
  return fit;
}

}  // namespace

Pathology bend_along(const Pathology& polyp, const BendPath& path) {
  Pathology bent = polyp;
  const std::vector<Fit> fit = fit_to_room(polyp, path);
  // The fit at arc length s: linear between the steps' middles.
  auto fit_at = [&](double s) {
    if (fit.empty()) return Fit{};
    const double u = std::clamp(s / path.step_m - 0.5, 0.0, static_cast<double>(fit.size() - 1));
    const auto k = std::min(static_cast<std::size_t>(u), fit.size() - 1);
    const std::size_t k1 = std::min(k + 1, fit.size() - 1);
    const double t = u - static_cast<double>(k);
    return Fit{(1 - t) * fit[k].o1 + t * fit[k1].o1, (1 - t) * fit[k].o2 + t * fit[k1].o2,
               (1 - t) * fit[k].f1 + t * fit[k1].f1, (1 - t) * fit[k].f2 + t * fit[k1].f2};
  };
  auto map = [&](const Vec3& x) -> Vec3 {
    if (!(x.z() > path.start_m)) return x;
    Vec3 centre;
    const Eigen::Matrix3d f = path.frame_at(x.z(), centre);
    const Fit g = fit_at(x.z());
    return centre + (g.o1 + g.f1 * x.x()) * f.col(0) + (g.o2 + g.f2 * x.y()) * f.col(1);
  };
  for (Vec3& x : bent.surface.vertices_m) x = map(x);
  for (Vec3& x : bent.skeleton_m) x = map(x);
  bent.normals = vertex_normals(bent.surface);
  // The bent shape is the rest shape (docs/fusion.md): the springs rest where the polyp lies, so a
  // session's polyp does not spring back against the wall it was bent along.
  physics::Model& model = bent.model;
  const std::size_t nv = bent.surface.vertex_count();
  for (std::size_t n = 0; n < nv + bent.skeleton_m.size(); ++n) {
    const Vec3& q = n < nv ? bent.surface.vertices_m[n] : bent.skeleton_m[n - nv];
    for (int c = 0; c < 3; ++c) model.rest_position_m[3 * n + static_cast<std::size_t>(c)] = q[c];
  }
  for (std::size_t s = 0; s < model.spring_count(); ++s)
    model.spring_rest_m[s] = (model.rest_position(model.spring_a[s]) - model.rest_position(model.spring_b[s])).norm();
  return bent;
}

}  // namespace hysim::pathology
