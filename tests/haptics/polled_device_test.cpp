// The device I/O layer over the mock backend: every safety rule as seen by the hardware, and
// disconnect / reconnect / stall / malformed / NaN, stepped deterministically; then the real thread.
#include "haptics/polled_device.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "haptics/device_handler.hpp"
#include "haptics/mock_device.hpp"
#include "haptics/support/test_data.hpp"

namespace hysim::haptics {
namespace {

constexpr double kDt = 0.001;  // 1 kHz I/O steps [s]

DeviceSpec spec() {
  DeviceSpec s;
  s.model_name = "mock instrument";
  s.max_force_n = 3.0;
  s.actuated_dof = 3;
  return s;
}

PolledDeviceConfig config(double stall_timeout_s = 0.0) {
  PolledDeviceConfig c;
  c.reconnect_interval_s = 0.01;
  c.stall_timeout_s = stall_timeout_s;
  c.safety.ramp_time_s = 0.1;
  c.safety.watchdog_s = 0.005;
  return c;
}

double norm(const std::array<double, 3>& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

// A device driven by a simulated 1 kHz loop: each tick the loop sends a command, the I/O steps.
struct Rig {
  std::shared_ptr<MockHardware> hw = std::make_shared<MockHardware>();
  std::unique_ptr<PolledDevice> device;
  double t = 0.0;
  std::uint64_t seq = 0;
  explicit Rig(const Profile* profile = nullptr, double stall_timeout_s = 0.0)
      : device(make_mock_device(hw, spec(), config(stall_timeout_s), profile)) {}
  void tick(const std::array<double, 3>& force, bool loop_alive = true) {
    if (loop_alive) {
      ForceCommand c;
      c.sequence = ++seq;
      c.time_s = t;
      c.force_n = force;
      device->command(c);
    }
    device->step(t);
    t += kDt;
  }
  void run(double seconds, const std::array<double, 3>& force, bool loop_alive = true) {
    const int n = static_cast<int>(std::lround(seconds / kDt));
    for (int i = 0; i < n; ++i) tick(force, loop_alive);
  }
  std::array<double, 3> last_force() const {
    auto f = hw->forces();
    return f.empty() ? std::array<double, 3>{-1, -1, -1} : f.back().force_n;
  }
};

TEST(PolledDevice, DeliversSamplesToTheLoop) {
  Rig rig;
  DeviceSample s;
  s.position_m = {0.01, 0.02, 0.03};
  s.buttons = 2;
  rig.hw->set_sample(s);
  rig.tick({0, 0, 0});
  rig.tick({0, 0, 0});
  const DeviceSample got = rig.device->latest();
  EXPECT_TRUE(got.connected);
  EXPECT_EQ(got.position_m, s.position_m);
  EXPECT_EQ(got.buttons, 2u);
  EXPECT_GT(got.sequence, 0u);
  EXPECT_EQ(rig.device->state(), DeviceState::connected);
}

TEST(PolledDevice, HardwareNeverReceivesMoreThanMaxForce) {
  Rig rig;
  rig.run(0.2, {0, 0, 0});
  rig.run(0.2, {0, 0, -40.0});  // the physics asks for 40 N
  for (const ReceivedForce& f : rig.hw->forces()) ASSERT_LE(norm(f.force_n), 3.0 + 1e-12);
  EXPECT_NEAR(rig.last_force()[2], -3.0, 1e-12);
}

TEST(PolledDevice, ForcesRampInAfterConnect) {
  Rig rig;
  rig.run(0.05, {0, 0, 2.0});  // large from the start: held at zero
  for (const ReceivedForce& f : rig.hw->forces()) ASSERT_EQ(norm(f.force_n), 0.0);
  rig.run(0.001, {0, 0, 0.0});  // small: the ramp starts
  rig.run(0.05, {0, 0, 2.0});   // half way through the 0.1 s ramp
  EXPECT_GT(rig.last_force()[2], 0.5);
  EXPECT_LT(rig.last_force()[2], 1.5);
  rig.run(0.1, {0, 0, 2.0});
  EXPECT_EQ(rig.last_force()[2], 2.0);
}

TEST(PolledDevice, WatchdogZeroesTheHardwareWhenTheLoopStalls) {
  Rig rig;
  rig.run(0.01, {0, 0, 0});
  rig.run(0.2, {1.0, 0, 0});
  ASSERT_EQ(rig.last_force()[0], 1.0);
  rig.run(0.004, {1.0, 0, 0}, false);  // loop silent for 4 ms: still within the watchdog
  EXPECT_EQ(rig.last_force()[0], 1.0);
  rig.run(0.003, {1.0, 0, 0}, false);  // 7 ms: zero
  EXPECT_EQ(norm(rig.last_force()), 0.0);
  EXPECT_EQ(rig.device->last_safety_state(), SafetyState::watchdog);
}

TEST(PolledDevice, NaNCommandReachesTheHardwareAsZero) {
  Rig rig;
  rig.run(0.01, {0, 0, 0});
  rig.run(0.2, {1.0, 0, 0});
  rig.tick({1.0, std::nan(""), 0});
  EXPECT_EQ(rig.last_force(), (std::array<double, 3>{0, 0, 0}));
}

TEST(PolledDevice, DisconnectZeroesForcesShowsStatusAndReconnectResumes) {
  Rig rig;
  rig.run(0.01, {0, 0, 0});
  rig.run(0.2, {0, 2.0, 0});
  ASSERT_EQ(rig.last_force()[1], 2.0);
  rig.hw->disconnect();
  rig.tick({0, 2.0, 0});
  // The last thing the device got is zero; the loop sees it is gone; the session has a message.
  EXPECT_EQ(norm(rig.last_force()), 0.0);
  EXPECT_FALSE(rig.device->latest().connected);
  EXPECT_EQ(rig.device->state(), DeviceState::disconnected);
  EXPECT_NE(status_message(*rig.device).find("disconnected"), std::string::npos);
  EXPECT_EQ(rig.device->counters().disconnects, 1u);
  const std::size_t sent = rig.hw->forces().size();
  rig.run(0.1, {0, 2.0, 0});  // unplugged for a while: nothing is written
  EXPECT_EQ(rig.hw->forces().size(), sent);
  EXPECT_EQ(rig.hw->writes_while_closed(), 0u);
  // Replug: it reopens, reports again, and forces ramp in from zero, not as a 2 N step.
  rig.hw->reconnect();
  rig.run(0.05, {0, 2.0, 0});
  EXPECT_EQ(rig.device->state(), DeviceState::connected);
  EXPECT_TRUE(rig.device->latest().connected);
  EXPECT_EQ(rig.device->counters().reconnects, 1u);
  EXPECT_EQ(norm(rig.last_force()), 0.0);  // still waiting for a small command
  rig.run(0.001, {0, 0, 0});
  rig.run(0.2, {0, 2.0, 0});
  EXPECT_EQ(rig.last_force()[1], 2.0);
}

TEST(PolledDevice, StoppingLeavesTheDeviceAtZeroForce) {
  Rig rig;
  rig.run(0.01, {0, 0, 0});
  rig.run(0.2, {2.0, 0, 0});
  ASSERT_EQ(rig.last_force()[0], 2.0);
  rig.device->stop();
  EXPECT_EQ(norm(rig.last_force()), 0.0);
  EXPECT_FALSE(rig.hw->is_open());
}

TEST(PolledDevice, StalledInputZeroesForcesUntilInputResumes) {
  Rig rig(nullptr, 0.05);
  DeviceSample s;
  rig.run(0.01, {0, 0, 0});
  for (int i = 0; i < 200; ++i) {  // a streaming device: a new sample every tick
    rig.hw->set_sample(s);
    rig.tick({1.0, 0, 0});
  }
  ASSERT_EQ(rig.last_force()[0], 1.0);
  rig.hw->stall(true);
  rig.run(0.06, {1.0, 0, 0});  // beyond the 50 ms stall timeout
  EXPECT_EQ(rig.device->state(), DeviceState::stalled);
  EXPECT_EQ(norm(rig.last_force()), 0.0);
  EXPECT_FALSE(rig.device->latest().connected);
  rig.hw->stall(false);
  rig.hw->set_sample(s);
  rig.tick({1.0, 0, 0});
  EXPECT_EQ(rig.device->state(), DeviceState::connected);
  EXPECT_EQ(norm(rig.last_force()), 0.0);  // ramps in again
}

TEST(PolledDevice, MalformedReportsAreCountedAndIgnored) {
  ProfileSet set = test::shipped_profiles();
  const Profile* sm = find_profile(set, "spacemouse");
  ASSERT_NE(sm, nullptr);
  Rig rig(sm);
  rig.tick({0, 0, 0});
  rig.hw->push_report({0x01, 0x64, 0x00, 0xce, 0xff, 0x5e, 0x01});  // real report: good
  rig.hw->push_report({0x01, 0x64});                                // truncated
  rig.hw->push_report({0x42, 0x00, 0x00});                          // unknown report ID
  rig.run(0.005, {0, 0, 0});
  EXPECT_EQ(rig.device->counters().malformed_reports, 2u);
  EXPECT_NEAR(rig.device->latest().translation_rate[0], 100.0 / 350.0, 1e-12);
  EXPECT_EQ(rig.device->state(), DeviceState::connected);
}

TEST(PolledDevice, NaNSampleNeverReachesTheLoop) {
  Rig rig;
  DeviceSample s;
  s.position_m = {0.001, 0.002, 0.003};
  rig.hw->set_sample(s);
  rig.tick({0, 0, 0});
  rig.hw->inject_nan();
  rig.tick({0, 0, 0});
  const DeviceSample got = rig.device->latest();
  EXPECT_EQ(got.position_m, s.position_m);
  EXPECT_EQ(rig.device->counters().non_finite_samples, 1u);
}

TEST(PolledDevice, RealThreadStartsStopsAndJoinsCleanly) {
  auto hw = std::make_shared<MockHardware>();
  auto device = make_mock_device(hw, spec(), config());
  ASSERT_TRUE(device->start());
  // The "loop": commands and reads from this thread while the I/O thread runs; the hardware is
  // unplugged and replugged meanwhile (waits are bounded, never asserted on wall-clock time).
  DeviceSample s;
  std::uint64_t seq = 0;
  auto loop_until = [&](auto done, double timeout_s) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (!done() && std::chrono::steady_clock::now() < until) {
      ForceCommand cmd;
      cmd.sequence = ++seq;
      cmd.force_n = {seq % 2 ? 0.1 : 5.0, 0, 0};
      device->command(cmd);
      s.position_m[0] += 1e-6;
      hw->set_sample(s);
      (void)device->latest();
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return done();
  };
  ASSERT_TRUE(loop_until([&] { return device->latest().connected; }, 10.0));
  hw->disconnect();
  ASSERT_TRUE(loop_until([&] { return device->state() == DeviceState::disconnected; }, 10.0));
  hw->reconnect();
  ASSERT_TRUE(loop_until([&] { return device->counters().reconnects >= 1 && device->latest().connected; }, 10.0));
  loop_until([] { return false; }, 0.05);
  device->stop();
  EXPECT_FALSE(hw->is_open());
  EXPECT_EQ(device->counters().disconnects, 1u);
  EXPECT_EQ(hw->writes_while_closed(), 0u);
  const auto forces = hw->forces();
  ASSERT_FALSE(forces.empty());
  for (const ReceivedForce& f : forces) ASSERT_LE(norm(f.force_n), 3.0);
  EXPECT_EQ(norm(forces.back().force_n), 0.0);  // stop() leaves it at zero
}

TEST(NullDevice, IsSafeToUse) {
  NullDevice d("nothing here");
  EXPECT_EQ(d.state(), DeviceState::absent);
  EXPECT_FALSE(d.latest().connected);
  d.command(ForceCommand{});
  EXPECT_TRUE(d.start());
  d.stop();
  EXPECT_NE(status_message(d).find("no device"), std::string::npos);
}

}  // namespace
}  // namespace hysim::haptics

namespace hysim::haptics {
namespace {

TEST(DeviceHandlerNoHardware, HandsOutANullDeviceNeverANullPointer) {
  DeviceHandler handler(test::shipped_profiles());
  bool instrument_connected = false;
  for (const DeviceCandidate& c : handler.enumerate())
    instrument_connected = instrument_connected || (c.profile && c.profile->spec.role != Role::endoscope);
  if (instrument_connected) GTEST_SKIP() << "a haptic instrument is connected to this machine";
  std::unique_ptr<Device> d = handler.open_role(Role::instrument);
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->state(), DeviceState::absent);
  EXPECT_EQ(d->info().backend, "null");
  // An unmatched candidate also yields a null device with the reason.
  DeviceCandidate unknown;
  unknown.backend = "hidapi";
  unknown.path = "/dev/hidraw99";
  std::unique_ptr<Device> n = handler.open(unknown);
  ASSERT_NE(n, nullptr);
  EXPECT_EQ(n->state(), DeviceState::absent);
  EXPECT_NE(static_cast<NullDevice&>(*n).reason().find("no profile"), std::string::npos);
}

}  // namespace
}  // namespace hysim::haptics
