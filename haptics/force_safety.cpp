#include "haptics/force_safety.hpp"

#include <algorithm>
#include <cmath>

namespace hysim::haptics {
namespace {

double norm(const std::array<double, 3>& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

bool finite(const std::array<double, 3>& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

// Scales v down to magnitude limit (direction kept); a non-positive limit allows nothing.
bool clamp_magnitude(std::array<double, 3>& v, double limit) {
  const double n = norm(v);
  if (!(limit > 0.0)) {
    const bool nonzero = n > 0.0;
    v = {0.0, 0.0, 0.0};
    return nonzero;
  }
  if (n <= limit) return false;
  const double s = limit / n;
  for (double& x : v) x *= s;
  return true;
}

}  // namespace

const char* to_string(SafetyState state) {
  switch (state) {
    case SafetyState::not_open:
      return "not open";
    case SafetyState::no_command:
      return "no command";
    case SafetyState::watchdog:
      return "watchdog (loop stalled)";
    case SafetyState::non_finite:
      return "non-finite command";
    case SafetyState::waiting_for_small:
      return "waiting for a small command";
    case SafetyState::ramping:
      return "ramping in";
    case SafetyState::active:
      return "active";
  }
  return "unknown";
}

ForceSafety::ForceSafety(const SafetyConfig& config) : config_(config) {}

void ForceSafety::on_connect(double now_s) {
  open_ = true;
  phase_ = Phase::waiting_for_small;
  ramp_start_s_ = now_s;
  // A command issued before this connect does not count as a heartbeat (last_sequence_ kept).
  seen_command_ = false;
}

void ForceSafety::on_disconnect() { open_ = false; }

SafeOutput ForceSafety::filter(const ForceCommand& newest, double now_s) {
  SafeOutput out;
  if (!open_) return out;  // never anything for a device that is not open
  // Heartbeat: a new (non-zero) sequence number means the loop is alive.
  if (newest.sequence != 0 && newest.sequence != last_sequence_) {
    seen_command_ = true;
    last_sequence_ = newest.sequence;
    last_command_s_ = now_s;
  }
  if (!seen_command_) {
    out.state = SafetyState::no_command;
    return out;
  }
  if (now_s - last_command_s_ > config_.watchdog_s) {
    // The loop stalled: zero now, and ramp in again when it comes back.
    phase_ = Phase::waiting_for_small;
    out.state = SafetyState::watchdog;
    return out;
  }
  if (!finite(newest.force_n) || !finite(newest.torque_nm)) {
    phase_ = Phase::waiting_for_small;
    out.state = SafetyState::non_finite;
    return out;
  }
  out.force_n = newest.force_n;
  out.torque_nm = newest.torque_nm;
  out.clamped = clamp_magnitude(out.force_n, config_.max_force_n);
  out.clamped = clamp_magnitude(out.torque_nm, config_.max_torque_nm) || out.clamped;
  if (phase_ == Phase::waiting_for_small) {
    // Ramp only from a small command, so reconnecting inside a wall never kicks the hand.
    if (norm(newest.force_n) > config_.ramp_start_force_n) {
      out.force_n = {0.0, 0.0, 0.0};
      out.torque_nm = {0.0, 0.0, 0.0};
      out.state = SafetyState::waiting_for_small;
      return out;
    }
    phase_ = Phase::ramping;
    ramp_start_s_ = now_s;
  }
  if (phase_ == Phase::ramping) {
    const double gain = config_.ramp_time_s > 0.0 ? (now_s - ramp_start_s_) / config_.ramp_time_s : 1.0;
    if (gain >= 1.0) {
      phase_ = Phase::active;
    } else {
      const double g = std::max(0.0, gain);
      for (double& x : out.force_n) x *= g;
      for (double& x : out.torque_nm) x *= g;
      out.state = SafetyState::ramping;
      return out;
    }
  }
  out.state = SafetyState::active;
  return out;
}

}  // namespace hysim::haptics
