#include "engine/scope.hpp"

#include <algorithm>
#include <cmath>

namespace hysim::engine {

namespace {
double finite_or_zero(double v) { return std::isfinite(v) ? std::clamp(v, -1.0, 1.0) : 0.0; }
}  // namespace

void clamp_state(const ScopeConfig& c, ScopeState& s) {
  s.insertion_m = std::clamp(s.insertion_m, 0.0, c.max_insertion_m);
  // Tilt limited on a circle, so diagonal moves do not exceed the cone about the entry axis.
  const double tilt = std::hypot(s.pitch_rad, s.yaw_rad);
  if (tilt > c.max_tilt_rad) {
    s.pitch_rad *= c.max_tilt_rad / tilt;
    s.yaw_rad *= c.max_tilt_rad / tilt;
  }
  s.roll_rad = std::remainder(s.roll_rad, 2.0 * M_PI);
  s.extension_m = std::clamp(s.extension_m, 0.0, c.max_extension_m);
  s.gripper = std::clamp(s.gripper, 0.0, 1.0);
}

ScopePose scope_pose(const ScopeConfig& c, const ScopeState& s) {
  const Vec3 axis = c.entry_axis.normalized();
  const Vec3 anterior = (c.anterior - c.anterior.dot(axis) * axis).normalized();
  const Vec3 left = axis.cross(anterior);
  // Shaft: the entry axis tilted by pitch about `left` (toward anterior) and by yaw about
  // `anterior` (toward left).
  const Eigen::AngleAxisd pitch(s.pitch_rad, left), yaw(-s.yaw_rad, anterior);
  const Eigen::Matrix3d tilt = (yaw * pitch).toRotationMatrix();
  ScopePose p;
  p.shaft_dir = tilt * axis;
  const Vec3 up0 = tilt * anterior;
  // Lens roll about the shaft turns both the image-up and the oblique direction.
  const Eigen::AngleAxisd roll(s.roll_rad, p.shaft_dir);
  const Vec3 up_rolled = roll * up0;
  // A 30 degree scope looks 30 degrees off-axis toward its "up" marker (the light-post side).
  const double a = c.oblique_deg * M_PI / 180.0;
  p.view_dir = (std::cos(a) * p.shaft_dir + std::sin(a) * up_rolled).normalized();
  p.up = (std::cos(a) * up_rolled - std::sin(a) * p.shaft_dir).normalized();
  p.tip_m = c.fulcrum_m + s.insertion_m * p.shaft_dir;
  // The working channel runs along the shaft: the instrument leaves the tip along the shaft axis.
  p.instrument_tip_m = p.tip_m + s.extension_m * p.shaft_dir;
  return p;
}

void apply_rates(const ScopeConfig& c, ScopeState& s, const haptics::DeviceSample& d, double dt) {
  s.insertion_m += finite_or_zero(d.translation_rate[2]) * c.insertion_speed_m_per_s * dt;
  s.pitch_rad += finite_or_zero(d.translation_rate[1]) * c.tilt_speed_rad_per_s * dt;
  s.yaw_rad += finite_or_zero(d.translation_rate[0]) * c.tilt_speed_rad_per_s * dt;
  s.roll_rad += finite_or_zero(d.rotation_rate[2]) * c.roll_speed_rad_per_s * dt;
  s.extension_m += finite_or_zero(d.rotation_rate[0]) * c.extension_speed_m_per_s * dt;
  if (std::isfinite(d.gripper)) s.gripper = d.gripper;
  clamp_state(c, s);
}

void aim_tip(const ScopeConfig& c, ScopeState& s, const Vec3& tip_m) {
  // scope_pose's shaft is cos(pitch) (cos(yaw) axis + sin(yaw) left) + sin(pitch) anterior.
  const Vec3 to_tip = tip_m - c.fulcrum_m;
  const double insertion = to_tip.norm();
  if (!to_tip.allFinite() || !(insertion > 1e-9)) return;
  const Vec3 axis = c.entry_axis.normalized();
  const Vec3 anterior = (c.anterior - c.anterior.dot(axis) * axis).normalized();
  const Vec3 left = axis.cross(anterior);
  const Vec3 d = to_tip / insertion;
  s.insertion_m = insertion;
  s.pitch_rad = std::asin(std::clamp(d.dot(anterior), -1.0, 1.0));
  s.yaw_rad = std::atan2(d.dot(left), d.dot(axis));
  clamp_state(c, s);
}

void apply_absolute(const ScopeConfig& c, ScopeState& s, const haptics::DeviceSample& d) {
  for (const double v : d.position_m)
    if (!std::isfinite(v)) return;
  for (const double v : d.orientation_wxyz)
    if (!std::isfinite(v)) return;
  // Device z (toward the patient) is insertion around mid-depth; x/y move the handle sideways, which
  // tilts the shaft about the fulcrum with a lever arm of the current insertion (at least 2 cm).
  s.insertion_m = 0.5 * c.max_insertion_m + d.position_m[2];
  const double lever = std::max(0.02, s.insertion_m);
  s.yaw_rad = std::atan2(d.position_m[0], lever);
  s.pitch_rad = std::atan2(d.position_m[1], lever);
  const Eigen::Quaterniond q(d.orientation_wxyz[0], d.orientation_wxyz[1], d.orientation_wxyz[2],
                             d.orientation_wxyz[3]);
  if (q.norm() > 1e-9) {
    // Roll = rotation of the handle about its own long axis (device z).
    const Eigen::Quaterniond u = q.normalized();
    s.roll_rad = 2.0 * std::atan2(u.z(), u.w());
  }
  if (std::isfinite(d.gripper)) s.gripper = d.gripper;
  clamp_state(c, s);
}

}  // namespace hysim::engine
