#include "engine/bleeding.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "base/checksum.hpp"

namespace hysim::engine {

namespace {

//! Blood crossed by the segment [eye, eye + d dir] through a plume (centre, radius r), per unit of
//! its mean fraction [m]. The plume is densest at its centre: fraction 2.5 f (1 - rho^2/r^2) has
//! mean f over the sphere, so the chord at distance b from the centre is weighted by
//! (5/3)(1 - b^2/r^2): exact for a whole chord, its share for a part.
double plume_path(const Vec3& eye, const Vec3& dir, double d, const Vec3& centre, double r) {
  const Vec3 oc = eye - centre;
  const double b = oc.dot(dir);
  const double disc = r * r - (oc.squaredNorm() - b * b);
  if (disc <= 0.0) return 0.0;
  const double root = std::sqrt(disc);
  const double t0 = std::max(0.0, -b - root), t1 = std::min(d, -b + root);
  return std::max(0.0, t1 - t0) * (5.0 / 3.0) * disc / (r * r);
}

double plume_volume_m3(double radius_m) { return 4.0 / 3.0 * std::numbers::pi * radius_m * radius_m * radius_m; }

}  // namespace

Bleeding::Bleeding(const BleedingConfig& config, std::uint64_t session_seed)
    : config_(config), rng_(base::derive_seed(session_seed, "bleeding")) {
  cavity_m3_ = config_.cavity_base_volume_m3;
  // The cut volume at which each tissue's first bleeder opens.
  for (std::size_t t = 0; t < kVascularTissueCount; ++t)
    next_m3_[t] = -tissue(static_cast<VascularTissue>(t)).cut_per_bleeder_m3 * std::log(1.0 - rng_.uniform01());
}

const TissueBleeding& Bleeding::tissue(VascularTissue t) const {
  switch (t) {
    case VascularTissue::endometrium:
      return config_.endometrium;
    case VascularTissue::myometrium:
      return config_.myometrium;
    case VascularTissue::stalk:
      return config_.stalk;
  }
  return config_.endometrium;
}

BloodSource Bleeding::source(double p) {
  BloodSource s;
  for (std::size_t i = 0; i < count_; ++i) {
    Bleeder& b = bleeders_[i];
    b.flowing = b.open() && p < b.venous_pressure_pa;
    if (!b.flowing) continue;
    s.conductance_m3_per_s_pa += b.conductance_m3_per_s_pa;
    s.driven_m3_per_s += b.conductance_m3_per_s_pa * b.venous_pressure_pa;
  }
  return s;
}

void Bleeding::flow(const Distension& d, double dt) {
  const double p = d.last_tick().mean_pressure_pa;
  // Plumes spread into the mixed fluid; the mixed fluid is exchanged by what leaves the cavity.
  const double spread = 1.0 - std::exp(-dt / config_.plume_spread_s);
  cavity_m3_ = config_.cavity_base_volume_m3 + std::max(0.0, d.volume_m3());
  const double exchange = d.last_tick().out_of_cavity_m3_per_s / cavity_m3_;
  mixed_m3_ *= std::exp(-std::max(0.0, exchange) * dt);
  for (std::size_t i = 0; i < count_; ++i) {
    Bleeder& b = bleeders_[i];
    const double moved = b.plume_m3 * spread;
    b.plume_m3 -= moved;
    mixed_m3_ += moved;
    if (!b.flowing) continue;
    const double q = std::max(0.0, b.conductance_m3_per_s_pa * (b.venous_pressure_pa - p)) * dt;
    b.plume_m3 += q;
    b.bled_m3 += q;
    bled_m3_ += q;
  }
}

void Bleeding::open(std::span<const CutWound> wounds, double t_s) {
  for (const CutWound& w : wounds) {
    if (!(w.volume_m3 > 0.0)) continue;
    const auto t = static_cast<std::size_t>(w.tissue);
    cut_m3_[t] += w.volume_m3;
    // A Poisson process in the volume cut: one bleeder each time it passes the drawn volume.
    while (cut_m3_[t] >= next_m3_[t]) {
      cut_m3_[t] -= next_m3_[t];
      next_m3_[t] = -tissue(w.tissue).cut_per_bleeder_m3 * std::log(1.0 - rng_.uniform01());
      // Rate log-uniform in its range, venous pressure uniform: both drawn, in this order.
      const TissueBleeding& look = tissue(w.tissue);
      const double rate =
          look.rate_min_m3_per_s * std::pow(look.rate_max_m3_per_s / look.rate_min_m3_per_s, rng_.uniform01());
      const double venous = rng_.uniform(look.venous_min_pa, look.venous_max_pa);
      open_bleeder(w.position_m, w.tissue, rate, venous, t_s);
    }
  }
}

void Bleeding::open_bleeder(const Vec3& at, VascularTissue t, double rate, double venous, double t_s) {
  if (!(rate > 0.0) || !(venous > 0.0) || !std::isfinite(rate) || !std::isfinite(venous)) return;
  if (count_ == kMaxBleeders) {
    // Full: the newest bleeder takes the vessel's flow as well.
    bleeders_[count_ - 1].conductance_m3_per_s_pa += rate / bleeders_[count_ - 1].venous_pressure_pa;
    return;
  }
  Bleeder& b = bleeders_[count_++];
  b = Bleeder{};
  b.position_m = at;
  b.tissue = t;
  b.conductance_m3_per_s_pa = rate / venous;
  b.venous_pressure_pa = venous;
  b.opened_t_s = t_s;
}

void Bleeding::coagulate(const Vec3& loop_centre_m, double loop_radius_m, double dt, double t_s) {
  const double reach = loop_radius_m + config_.coag_reach_m;
  for (std::size_t i = 0; i < count_; ++i) {
    Bleeder& b = bleeders_[i];
    if (!b.open() || (b.position_m - loop_centre_m).squaredNorm() > reach * reach) continue;
    b.coag_s += dt;
    if (b.coag_s >= config_.coag_time_s - 1e-12) {
      b.stopped_t_s = t_s;
      b.flowing = false;
    }
  }
}

double Bleeding::optical_depth(const Vec3& eye, const Vec3& dir, double d) const {
  double depth = mixed_fraction() * d;
  for (std::size_t i = 0; i < count_; ++i) {
    const double c = plume_fraction(i);
    if (c > 0.0) depth += c * plume_path(eye, dir, d, bleeders_[i].position_m, config_.plume_radius_m);
  }
  return config_.blood_extinction_per_m * depth;
}

double Bleeding::view_transmittance(const Vec3& eye, const Vec3& view_dir) const {
  return std::exp(-optical_depth(eye, view_dir.normalized(), config_.view_distance_m));
}

void Bleeding::observe_view(const Vec3& eye, const Vec3& view_dir, double dt) {
  if (view_transmittance(eye, view_dir) < config_.clouded_transmittance) clouded_s_ += dt;
}

double Bleeding::mixed_fraction() const { return std::min(1.0, mixed_m3_ / cavity_m3_); }

double Bleeding::plume_fraction(std::size_t i) const {
  return i < count_ ? std::min(1.0, bleeders_[i].plume_m3 / plume_volume_m3(config_.plume_radius_m)) : 0.0;
}

std::uint32_t Bleeding::stopped() const {
  std::uint32_t n = 0;
  for (std::size_t i = 0; i < count_; ++i) n += bleeders_[i].open() ? 0u : 1u;
  return n;
}

std::uint32_t Bleeding::flowing() const {
  std::uint32_t n = 0;
  for (std::size_t i = 0; i < count_; ++i) n += bleeders_[i].flowing ? 1u : 0u;
  return n;
}

std::uint64_t Bleeding::hash(std::uint64_t seed) const {
  base::StateHasher h;
  h.update(std::as_bytes(std::span(&seed, 1)));
  for (std::size_t i = 0; i < count_; ++i) {
    const Bleeder& b = bleeders_[i];
    const double s[] = {b.position_m.x(),
                        b.position_m.y(),
                        b.position_m.z(),
                        b.conductance_m3_per_s_pa,
                        b.venous_pressure_pa,
                        b.stopped_t_s,
                        b.coag_s,
                        b.plume_m3,
                        b.bled_m3};
    h.update(std::as_bytes(std::span(s)));
  }
  const double totals[] = {mixed_m3_, clouded_s_, bled_m3_, static_cast<double>(count_)};
  h.update(std::as_bytes(std::span(totals)));
  return h.digest();
}

}  // namespace hysim::engine
