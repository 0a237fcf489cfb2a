#include "haptics/scripted_device.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace hysim::haptics {
namespace {

const char* kScript = R"(hysim-device-script 1
# t_ms  event   x_mm y_mm z_mm  qw qx qy qz  buttons [gripper]
0       pose    1    2    3     1  0  0  0   0
10      pose    4    5    6     0  0  0  2   0x3  0.5
20      malformed
30      nan
40      disconnect
60      reconnect
70      pose    7    8    9     1  0  0  0   1
80      stall   50
90      pose    10   11   12    1  0  0  0   0
)";

DeviceSpec actuated_spec() {
  DeviceSpec s;
  s.model_name = "scripted";
  s.max_force_n = 2.0;
  s.actuated_dof = 3;
  return s;
}

TEST(DeviceScript, ParsesEventsInMillimetresToSI) {
  const Expected<DeviceScript> r = parse_device_script(kScript, "s.txt");
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_EQ(r->events.size(), 9u);
  const ScriptEvent& e = r->events[1];
  EXPECT_EQ(e.kind, ScriptEventKind::pose);
  EXPECT_NEAR(e.t_s, 0.010, 1e-15);
  EXPECT_NEAR(e.position_m[2], 0.006, 1e-15);
  EXPECT_NEAR(e.orientation_wxyz[3], 1.0, 1e-15);  // normalised
  EXPECT_EQ(e.buttons, 3u);
  EXPECT_EQ(e.gripper, 0.5);
  EXPECT_EQ(r->events[7].kind, ScriptEventKind::stall);
  EXPECT_NEAR(r->events[7].duration_s, 0.05, 1e-15);
}

TEST(DeviceScript, BadScriptsNameFileAndLine) {
  struct Case {
    const char* text;
    const char* message;
  } cases[] = {
      {"pose 0 0 0\n", "s.txt:1: first line must be 'hysim-device-script 1'"},
      {"hysim-device-script 1\n0 pose 1 2 3 1 0 0 0\n", "s.txt:2: pose takes x_mm"},
      {"hysim-device-script 1\n0 pose 1 2 x 1 0 0 0 0\n", "s.txt:2: pose value 'x'"},
      {"hysim-device-script 1\n0 pose 1 2 3 0 0 0 0 0\n", "quaternion"},
      {"hysim-device-script 1\n0 pose 1 2 3 1 0 0 0 0 1.5\n", "gripper '1.5': allowed [0, 1]"},
      {"hysim-device-script 1\n10 nan\n5 nan\n", "s.txt:3: time 5 ms is before the previous event"},
      {"hysim-device-script 1\n0 explode\n", "unknown event 'explode'"},
      {"hysim-device-script 1\n0 stall -1\n", "stall takes one duration"},
      {"hysim-device-script 1\n0 pose 99999 0 0 1 0 0 0 0\n", "out of range [-10000, 10000]"},
      {"", "empty script"},
  };
  for (const Case& c : cases) {
    const Expected<DeviceScript> r = parse_device_script(c.text, "s.txt");
    ASSERT_FALSE(r) << c.text;
    EXPECT_EQ(r.error().kind, ErrorKind::bad_input);
    EXPECT_NE(r.error().message.find(c.message), std::string::npos) << "got: " << r.error().message;
  }
  EXPECT_FALSE(load_device_script("/nonexistent/script.txt"));
}

TEST(ScriptedDevice, PlaysPosesFaultsAndRecordsEveryForce) {
  const Expected<DeviceScript> r = parse_device_script(kScript, "s.txt");
  ASSERT_TRUE(r) << r.error().message;
  auto recorder = std::make_shared<ScriptRecorder>();
  PolledDeviceConfig c;
  c.reconnect_interval_s = 0.001;
  c.safety.ramp_time_s = 0.0;
  auto device = make_scripted_device(*r, recorder, actuated_spec(), c);
  std::uint64_t seq = 0;
  auto at = [&](double t_ms) {
    ForceCommand cmd;
    cmd.sequence = ++seq;
    cmd.force_n = {0.0, 0.0, -0.2};  // below the ramp-start threshold
    device->command(cmd);
    device->step(t_ms * 1e-3);
  };
  at(0);  // opens, plays the first pose
  DeviceSample s = device->latest();
  EXPECT_TRUE(s.connected);
  EXPECT_NEAR(s.position_m[0], 0.001, 1e-15);
  at(5);
  at(10);
  s = device->latest();
  EXPECT_NEAR(s.position_m[1], 0.005, 1e-15);
  EXPECT_EQ(s.buttons, 3u);
  at(20);
  EXPECT_EQ(device->counters().malformed_reports, 1u);
  at(30);
  EXPECT_EQ(device->counters().non_finite_samples, 1u);
  EXPECT_NEAR(device->latest().position_m[0], 0.004, 1e-15);  // the NaN sample never got through
  at(40);
  EXPECT_EQ(device->state(), DeviceState::disconnected);
  EXPECT_FALSE(device->latest().connected);
  const std::size_t forces_at_disconnect = recorder->forces().size();
  at(50);  // unplugged: nothing is written
  EXPECT_EQ(recorder->forces().size(), forces_at_disconnect);
  at(60);  // reconnect is due: reopens
  EXPECT_EQ(device->state(), DeviceState::connected);
  at(70);
  EXPECT_NEAR(device->latest().position_m[2], 0.009, 1e-15);
  for (double t = 80; t < 130; t += 1) at(t);  // stall until 130 ms: the 90 ms pose waits
  EXPECT_NEAR(device->latest().position_m[2], 0.009, 1e-15);
  at(131);
  EXPECT_NEAR(device->latest().position_m[2], 0.012, 1e-15);
  at(140);
  EXPECT_TRUE(recorder->finished());
  // Every force the device got is recorded with its time; none exceeds the spec.
  const auto forces = recorder->forces();
  ASSERT_FALSE(forces.empty());
  for (std::size_t i = 1; i < forces.size(); ++i) ASSERT_GE(forces[i].time_s, forces[i - 1].time_s);
  for (const ReceivedForce& f : forces) ASSERT_LE(std::fabs(f.force_n[2]), 2.0);
  EXPECT_EQ(forces.back().force_n[2], -0.2);
}

}  // namespace
}  // namespace hysim::haptics
