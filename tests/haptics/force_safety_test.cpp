#include "haptics/force_safety.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace hysim::haptics {
namespace {

SafetyConfig config() {
  SafetyConfig c;
  c.max_force_n = 3.0;
  c.max_torque_nm = 0.1;
  c.ramp_time_s = 1.0;
  c.ramp_start_force_n = 0.25;
  c.watchdog_s = 0.005;
  return c;
}

ForceCommand cmd(std::uint64_t seq, double fx, double fy = 0.0, double fz = 0.0) {
  ForceCommand c;
  c.sequence = seq;
  c.force_n = {fx, fy, fz};
  return c;
}

double norm(const std::array<double, 3>& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

// Connects, ramps in with a zero command, and returns at full gain (time 2 s).
ForceSafety ramped() {
  ForceSafety s(config());
  s.on_connect(0.0);
  std::uint64_t seq = 1;
  for (double t = 0.0; t <= 1.2; t += 0.001) s.filter(cmd(seq++, 0.0), t);
  return s;
}

TEST(Safety, NothingIsSentToADeviceThatIsNotOpen) {
  ForceSafety s(config());
  const SafeOutput out = s.filter(cmd(1, 1.0), 0.0);
  EXPECT_EQ(out.state, SafetyState::not_open);
  EXPECT_EQ(norm(out.force_n), 0.0);
  ForceSafety r = ramped();
  r.on_disconnect();
  EXPECT_EQ(norm(r.filter(cmd(99999, 1.0), 2.0).force_n), 0.0);
}

TEST(Safety, ClampsToMaxForceKeepingDirection) {
  ForceSafety s = ramped();
  const SafeOutput out = s.filter(cmd(5000, 30.0, 40.0, 0.0), 1.3);  // 50 N
  EXPECT_EQ(out.state, SafetyState::active);
  EXPECT_TRUE(out.clamped);
  EXPECT_NEAR(norm(out.force_n), 3.0, 1e-12);
  EXPECT_NEAR(out.force_n[0] / out.force_n[1], 0.75, 1e-12);
  ForceCommand t = cmd(5001, 0.0);
  t.torque_nm = {0.0, 0.0, -1.0};
  EXPECT_NEAR(s.filter(t, 1.301).torque_nm[2], -0.1, 1e-12);
  // Below the limit the command passes unchanged.
  const SafeOutput small = s.filter(cmd(5002, 1.0, -2.0, 0.5), 1.302);
  EXPECT_FALSE(small.clamped);
  EXPECT_EQ(small.force_n, (std::array<double, 3>{1.0, -2.0, 0.5}));
}

TEST(Safety, RampWaitsForASmallCommandThenRampsLinearly) {
  ForceSafety s(config());
  s.on_connect(0.0);
  // A large command right after connect: nothing, however long it lasts.
  std::uint64_t seq = 1;
  for (double t = 0.0; t < 2.0; t += 0.001) {
    const SafeOutput out = s.filter(cmd(seq++, 2.0), t);
    ASSERT_EQ(norm(out.force_n), 0.0) << t;
    ASSERT_EQ(out.state, SafetyState::waiting_for_small);
  }
  // The command becomes small at t = 2 s: the ramp starts there, gain 0 -> 1 over 1 s.
  EXPECT_EQ(s.filter(cmd(seq++, 0.1), 2.0).state, SafetyState::ramping);
  const SafeOutput quarter = s.filter(cmd(seq++, 2.0), 2.25);
  EXPECT_EQ(quarter.state, SafetyState::ramping);
  EXPECT_NEAR(quarter.force_n[0], 0.5, 1e-9);
  EXPECT_NEAR(s.filter(cmd(seq++, 2.0), 2.75).force_n[0], 1.5, 1e-9);
  const SafeOutput full = s.filter(cmd(seq++, 2.0), 3.0001);
  EXPECT_EQ(full.state, SafetyState::active);
  EXPECT_EQ(full.force_n[0], 2.0);
}

TEST(Safety, WatchdogZeroesWhenTheLoopStopsSendingAndRampsAgainAfter) {
  ForceSafety s = ramped();
  EXPECT_EQ(s.filter(cmd(7000, 2.0), 1.300).force_n[0], 2.0);
  // Same sequence number: the loop is not sending. Within 5 ms still passes, beyond: zero.
  EXPECT_EQ(s.filter(cmd(7000, 2.0), 1.304).force_n[0], 2.0);
  const SafeOutput stalled = s.filter(cmd(7000, 2.0), 1.306);
  EXPECT_EQ(stalled.state, SafetyState::watchdog);
  EXPECT_EQ(norm(stalled.force_n), 0.0);
  // The loop resumes with a large force: it must come back through the ramp, not as a step.
  EXPECT_EQ(norm(s.filter(cmd(7001, 2.0), 1.400).force_n), 0.0);
  EXPECT_EQ(s.filter(cmd(7002, 0.0), 1.401).state, SafetyState::ramping);
}

TEST(Safety, NeverAnyCommandMeansZero) {
  ForceSafety s(config());
  s.on_connect(0.0);
  const SafeOutput out = s.filter(ForceCommand{}, 0.5);  // sequence 0: the loop never sent one
  EXPECT_EQ(out.state, SafetyState::no_command);
  EXPECT_EQ(norm(out.force_n), 0.0);
}

TEST(Safety, NaNOrInfinityZeroesTheWholeCommand) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  ForceSafety s = ramped();
  SafeOutput out = s.filter(cmd(8000, 1.0, nan, 1.0), 1.3);
  EXPECT_EQ(out.state, SafetyState::non_finite);
  EXPECT_EQ(out.force_n, (std::array<double, 3>{0, 0, 0}));
  ForceCommand t = cmd(8001, 1.0);
  t.torque_nm = {0, inf, 0};
  out = s.filter(t, 1.301);
  EXPECT_EQ(out.state, SafetyState::non_finite);
  EXPECT_EQ(out.force_n, (std::array<double, 3>{0, 0, 0}));
  for (double v : out.force_n) EXPECT_TRUE(std::isfinite(v));
}

TEST(Safety, ReconnectRampsInAgain) {
  ForceSafety s = ramped();
  EXPECT_EQ(s.filter(cmd(9000, 2.0), 1.3).force_n[0], 2.0);
  s.on_disconnect();
  s.on_connect(5.0);
  // The loop still asks for 2 N: after the reconnect the device gets nothing until it is small.
  EXPECT_EQ(norm(s.filter(cmd(9001, 2.0), 5.001).force_n), 0.0);
  EXPECT_EQ(s.filter(cmd(9002, 0.1), 5.002).state, SafetyState::ramping);
}

TEST(Safety, CommandFromBeforeTheConnectIsNoHeartbeat) {
  ForceSafety s = ramped();
  s.filter(cmd(100, 0.0), 1.3);
  s.on_disconnect();
  s.on_connect(10.0);
  // The loop stalled before the reconnect (same sequence): the watchdog holds zero.
  EXPECT_EQ(s.filter(cmd(100, 0.0), 10.0).state, SafetyState::no_command);
}

}  // namespace
}  // namespace hysim::haptics
