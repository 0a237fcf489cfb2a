#include "engine/scope.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace hysim::engine {
namespace {

double angle(const Vec3& a, const Vec3& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0));
}

TEST(Scope, ObliqueAngleIsExactForEveryRoll) {
  for (const double oblique : {0.0, 12.0, 30.0}) {
    ScopeConfig c;
    c.oblique_deg = oblique;
    for (double roll = -3.0; roll <= 3.0; roll += 0.5) {
      ScopeState s{.insertion_m = 0.05, .pitch_rad = 0.2, .yaw_rad = -0.1, .roll_rad = roll};
      const auto p = scope_pose(c, s);
      EXPECT_NEAR(angle(p.view_dir, p.shaft_dir), oblique * M_PI / 180, 1e-12);
      EXPECT_NEAR(p.up.dot(p.view_dir), 0.0, 1e-12);
      EXPECT_NEAR(p.up.norm(), 1.0, 1e-12);
    }
  }
}

TEST(Scope, InsertionMovesTipAlongShaftFromFulcrum) {
  ScopeConfig c;
  c.fulcrum_m = {0.01, -0.02, 0.03};
  ScopeState s{.insertion_m = 0.04, .pitch_rad = 0.3, .extension_m = 0.01};
  const auto p = scope_pose(c, s);
  EXPECT_NEAR((p.tip_m - c.fulcrum_m).norm(), 0.04, 1e-12);
  EXPECT_NEAR((p.tip_m - c.fulcrum_m).normalized().dot(p.shaft_dir), 1.0, 1e-12);
  EXPECT_NEAR((p.instrument_tip_m - p.tip_m).norm(), 0.01, 1e-12);
  // Positive pitch tilts toward anterior.
  EXPECT_GT(p.shaft_dir.dot(c.anterior), 0.0);
  // Positive yaw tilts toward the patient's left (entry axis x anterior).
  const auto q = scope_pose(c, {.insertion_m = 0.04, .yaw_rad = 0.3});
  EXPECT_GT(q.shaft_dir.dot(c.entry_axis.cross(c.anterior)), 0.0);
  EXPECT_NEAR(angle(p.shaft_dir, c.entry_axis), 0.3, 1e-12);
}

TEST(Scope, RollingHalfATurnMirrorsTheObliqueView) {
  ScopeConfig c;
  const auto a = scope_pose(c, {.insertion_m = 0.05});
  const auto b = scope_pose(c, {.insertion_m = 0.05, .roll_rad = M_PI});
  EXPECT_NEAR(angle(a.view_dir, b.view_dir), 2 * 30 * M_PI / 180, 1e-9);
}

TEST(Scope, RatesIntegrateAndClamp) {
  ScopeConfig c;
  ScopeState s;
  haptics::DeviceSample d;
  d.translation_rate = {0, 0, 1};
  for (int i = 0; i < 1000; ++i) apply_rates(c, s, d, 0.001);
  EXPECT_NEAR(s.insertion_m, c.insertion_speed_m_per_s * 1.0, 1e-12);
  d.translation_rate = {1, 1, 0};
  for (int i = 0; i < 100000; ++i) apply_rates(c, s, d, 0.001);
  EXPECT_NEAR(std::hypot(s.pitch_rad, s.yaw_rad), c.max_tilt_rad, 1e-12);
  d.translation_rate = {NAN, 5.0, -INFINITY};
  const ScopeState before = s;
  apply_rates(c, s, d, 0.001);
  EXPECT_EQ(s.insertion_m, before.insertion_m);  // non-finite ignored
  EXPECT_LE(std::hypot(s.pitch_rad, s.yaw_rad), c.max_tilt_rad + 1e-12);
}

// The wall's stop puts the tip where it was held: aim_tip inverts scope_pose's tip, keeping roll,
// instrument and gripper, and leaves the state alone for a target it cannot aim at.
TEST(Scope, AimTipPutsTheTipWhereAsked) {
  ScopeConfig c;
  c.fulcrum_m = {0.001, -0.002, 0.0};
  c.entry_axis = Vec3(0, 0.34, 0.94).normalized();
  for (const double pitch : {-0.5, 0.0, 0.3})
    for (const double yaw : {-0.4, 0.1, 0.45}) {  // inside the 0.7 rad tilt cone
      const ScopeState s{.insertion_m = 0.045,
                         .pitch_rad = pitch,
                         .yaw_rad = yaw,
                         .roll_rad = 1.0,
                         .extension_m = 0.01,
                         .gripper = 0.5};
      const Vec3 tip = scope_pose(c, s).tip_m;
      ScopeState t{.roll_rad = 1.0, .extension_m = 0.01, .gripper = 0.5};
      aim_tip(c, t, tip);
      EXPECT_NEAR((scope_pose(c, t).tip_m - tip).norm(), 0.0, 1e-12) << pitch << " " << yaw;
      EXPECT_EQ(t.roll_rad, 1.0);
      EXPECT_EQ(t.extension_m, 0.01);
      EXPECT_EQ(t.gripper, 0.5);
    }
  ScopeState u{.insertion_m = 0.03};
  aim_tip(c, u, c.fulcrum_m);
  aim_tip(c, u, Vec3(NAN, 0, 0));
  EXPECT_EQ(u.insertion_m, 0.03);
}

TEST(Scope, AbsoluteIgnoresNonFinite) {
  ScopeConfig c;
  ScopeState s;
  haptics::DeviceSample d;
  d.position_m = {0.0, 0.0, 0.01};
  apply_absolute(c, s, d);
  EXPECT_NEAR(s.insertion_m, 0.5 * c.max_insertion_m + 0.01, 1e-12);
  d.position_m = {NAN, 0, 0};
  apply_absolute(c, s, d);
  EXPECT_NEAR(s.insertion_m, 0.5 * c.max_insertion_m + 0.01, 1e-12);
}

}  // namespace
}  // namespace hysim::engine
