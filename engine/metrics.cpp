#include "engine/metrics.hpp"

#include <algorithm>
#include <cmath>

namespace hysim::engine {

MetricsRecorder::MetricsRecorder(const MetricsConfig& config, const std::vector<std::string>& targets)
    : config_(config),
      path_gain_(config.path_filter_s > 0.0 ? 1.0 - std::exp(-config.tick_s / config.path_filter_s) : 1.0) {
  for (const auto& name : targets) metrics_.targets.push_back({name, false, -1.0});
  trace_.reserve(config_.trace_capacity);
}

void MetricsRecorder::observe(const TickObservation& obs) {
  const double dt = config_.tick_s;
  ++ticks_;
  metrics_.duration_s = static_cast<double>(ticks_) * dt;
  if (!have_previous_) path_filtered_ = path_anchor_ = obs.scope_tip_m;
  path_filtered_ += (obs.scope_tip_m - path_filtered_) * path_gain_;
  if (const double step = (path_filtered_ - path_anchor_).norm(); step >= config_.path_dead_band_m) {
    metrics_.scope_path_length_m += step;
    path_anchor_ = path_filtered_;
  }
  if (have_previous_) {
    // Angle between successive view directions, per tick, as an angular speed.
    const double c = std::clamp(obs.view_dir.normalized().dot(previous_dir_.normalized()), -1.0, 1.0);
    const double w = std::acos(c) / dt;
    angular_speed_sq_sum_ += w * w;
    metrics_.camera_steadiness_rad_per_s = std::sqrt(angular_speed_sq_sum_ / static_cast<double>(ticks_ - 1));
  }
  // The horizon: image-up against anterior, both projected across the optical axis.
  const Eigen::Vector3d axis = obs.view_dir.normalized();
  const Eigen::Vector3d up = obs.image_up - obs.image_up.dot(axis) * axis;
  const Eigen::Vector3d ant = obs.anterior - obs.anterior.dot(axis) * axis;
  if (up.squaredNorm() > 1e-12 && ant.squaredNorm() > 1e-12)
    misalignment_sum_rad_ += std::acos(std::clamp(up.normalized().dot(ant.normalized()), -1.0, 1.0));
  metrics_.camera_misalignment_rad = misalignment_sum_rad_ / static_cast<double>(ticks_);
  previous_tip_ = obs.scope_tip_m;
  previous_dir_ = obs.view_dir;
  have_previous_ = true;

  const double f = std::isfinite(obs.contact_force_n) ? obs.contact_force_n : 0.0;
  metrics_.max_force_n = std::max(metrics_.max_force_n, f);
  if (f > 0.0) {
    ++contact_ticks_;
    force_sum_ += f;
    metrics_.mean_contact_force_n = force_sum_ / static_cast<double>(contact_ticks_);
  }
  if (f > config_.safety_force_n) metrics_.time_above_safety_s += dt;
  // A perforation-risk contact is counted once per press: the wall force rising above the
  // threshold, and over only once the force has stayed below its release level for the hold time
  // (hysteresis in force and in time).
  if (above_perforation_) {
    below_release_s_ =
        f < config_.perforation_release_fraction * config_.perforation_force_n ? below_release_s_ + dt : 0.0;
    if (below_release_s_ >= config_.perforation_release_hold_s) above_perforation_ = false;
  } else if (obs.wall_contact && f > config_.perforation_force_n) {
    ++metrics_.perforation_risk_contacts;
    above_perforation_ = true;
    below_release_s_ = 0.0;
  }
  metrics_.fluid_used_m3 += std::max(0.0, obs.inflow_m3_per_s) * dt;

  // Keep a decimated trace: when full, drop every other sample and double the stride.
  if (ticks_ % trace_stride_ == 0) {
    if (trace_.size() == config_.trace_capacity && config_.trace_capacity >= 2) {
      std::size_t j = 0;
      for (std::size_t i = 0; i < trace_.size(); i += 2) trace_[j++] = trace_[i];
      trace_.resize(j);
      trace_stride_ *= 2;
    }
    if (trace_.size() < config_.trace_capacity)
      trace_.push_back({metrics_.duration_s, f, obs.pressure_pa, obs.scope_tip_m, obs.removed_m3, obs.deficit_m3});
  }
}

void MetricsRecorder::target_in_view(std::size_t target) {
  if (target >= metrics_.targets.size()) return;
  auto& t = metrics_.targets[target];
  if (!t.seen) {
    t.seen = true;
    t.first_seen_s = metrics_.duration_s;
  }
}

}  // namespace hysim::engine
