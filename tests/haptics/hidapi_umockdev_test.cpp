// The real hidapi hidraw backend end to end, without hardware: the outer tests re-execute this
// binary under umockdev-run (a recorded SpaceNavigator: sysfs, report-descriptor ioctls, a script
// of reads and writes) with a filter selecting one inner test. Inner tests are DISABLED_ so that a
// plain run never executes them outside the testbed.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "haptics/device_handler.hpp"
#include "haptics/hid_backend.hpp"
#include "haptics/hid_descriptor.hpp"
#include "haptics/support/test_data.hpp"

namespace hysim::haptics {
namespace {

namespace fs = std::filesystem;

std::string find_in_path(const std::string& exe) {
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "/usr/bin:/bin");
  for (std::string dir; std::getline(dirs, dir, ':');)
    if (!dir.empty() && ::access((dir + "/" + exe).c_str(), X_OK) == 0) return dir + "/" + exe;
  return "";
}

std::string quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// Runs this test binary under umockdev-run with script, filtered to inner test `inner`.
void run_inner(const std::string& script, const std::string& inner) {
  const std::string umockdev = find_in_path("umockdev-run");
  if (umockdev.empty())
    GTEST_SKIP() << "umockdev-run not installed (Debian package umockdev): hidapi end-to-end test skipped";
  const std::string self = fs::read_symlink("/proc/self/exe").string();
  const std::string dir = test::spacenavigator_dir();
  const fs::path log = fs::temp_directory_path() / ("hysim-umockdev-" + std::to_string(::getpid()) + ".log");
  // umockdev LD_PRELOADs its library: ASan must not insist on being first in the link order.
  std::string asan = std::getenv("ASAN_OPTIONS") ? std::getenv("ASAN_OPTIONS") : "";
  asan += (asan.empty() ? "" : ":") + std::string("verify_asan_link_order=0");
  const std::string cmd = "env ASAN_OPTIONS=" + quote(asan) + " HYSIM_UMOCKDEV_INNER=1 " + quote(umockdev) + " -d " +
                          quote(dir + "/device.umockdev") + " -i /dev/hidraw0=" + quote(dir + "/device.ioctl") +
                          " -s /dev/hidraw0=" + quote(dir + "/" + script) + " -- " + quote(self) +
                          " --gtest_also_run_disabled_tests --gtest_filter=" + quote("UmockdevInner." + inner) + " > " +
                          quote(log.string()) + " 2>&1";
  const int rc = std::system(cmd.c_str());
  const std::string output = test::read_text(log.string());
  fs::remove(log);
  EXPECT_EQ(rc, 0) << output;
  EXPECT_NE(output.find("[  PASSED  ] 1 test"), std::string::npos) << output;
}

TEST(HidapiUmockdev, EnumerateOpenReadDecodeAndDetectDisconnect) {
  run_inner("read.script", "DISABLED_ReadAndDisconnect");
}

TEST(HidapiUmockdev, WritesTheLedOutputReportBeforeReportsFlow) {
  run_inner("led-then-read.script", "DISABLED_LedThenRead");
}

// --- inner tests: only meaningful inside the umockdev testbed ---

bool inside_testbed() { return std::getenv("HYSIM_UMOCKDEV_INNER") && std::getenv("UMOCKDEV_DIR"); }

// Waits until pred() or timeout [s].
template <class Pred>
bool wait_for(Pred pred, double timeout_s) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < until) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return pred();
}

bool got_all_three_reports(Device& d) {
  const DeviceSample s = d.latest();
  return s.buttons == 1 && s.translation_rate[2] > 0.0 && s.rotation_rate[0] < 0.0;
}

void expect_recorded_values(const DeviceSample& s) {
  // translation (100, -50, 350), rotation (-30, 0, 7) counts; button 1.
  EXPECT_TRUE(s.connected);
  EXPECT_NEAR(s.translation_rate[0], 100.0 / 350.0, 1e-12);
  EXPECT_NEAR(s.translation_rate[1], -50.0 / 350.0, 1e-12);
  EXPECT_NEAR(s.translation_rate[2], 1.0, 1e-12);
  EXPECT_NEAR(s.rotation_rate[0], -30.0 / 350.0, 1e-12);
  EXPECT_EQ(s.rotation_rate[1], 0.0);
  EXPECT_NEAR(s.rotation_rate[2], 7.0 / 350.0, 1e-12);
  EXPECT_EQ(s.buttons, 1u);
}

TEST(UmockdevInner, DISABLED_ReadAndDisconnect) {
  ASSERT_TRUE(inside_testbed()) << "run through HidapiUmockdev.*";
  // Enumerate: three top-level collections of one node; the Generic Desktop one matches.
  const std::vector<HidEntry> entries = enumerate_hid();
  ASSERT_FALSE(entries.empty());
  EXPECT_EQ(entries[0].path, "/dev/hidraw0");
  EXPECT_EQ(entries[0].vendor_id, 0x046d);
  EXPECT_EQ(entries[0].product_id, 0xc626);
  std::vector<std::uint8_t> descriptor;
  ASSERT_TRUE(read_sysfs_report_descriptor("/dev/hidraw0", descriptor));
  const auto summary = parse_report_descriptor(descriptor);
  ASSERT_TRUE(summary) << summary.error().message;
  EXPECT_EQ(summary->size_of(ReportKind::input, 1), 7u);

  DeviceHandler handler(test::shipped_profiles());
  const std::vector<DeviceCandidate> found = handler.enumerate();
  ASSERT_EQ(found.size(), 1u);
  ASSERT_NE(found[0].profile, nullptr);
  EXPECT_EQ(found[0].profile->name, "spacemouse");
  EXPECT_EQ(found[0].name, "SpaceNavigator");
  EXPECT_EQ(found[0].hid.usage_page, 0x0001);
  EXPECT_EQ(found[0].hid.usage, 0x0008);

  // Open (starts the I/O thread), read and decode the recorded reports.
  std::unique_ptr<Device> device = handler.open_role(Role::endoscope);
  ASSERT_EQ(device->info().backend, "hidapi");
  ASSERT_TRUE(wait_for([&] { return got_all_three_reports(*device); }, 10.0)) << "no reports decoded";
  expect_recorded_values(device->latest());
  EXPECT_EQ(device->state(), DeviceState::connected);
  EXPECT_EQ(device->counters().malformed_reports, 0u);

  // Unplug: the node disappears from the testbed's sysfs, as on a real unplug.
  const std::string root = std::getenv("UMOCKDEV_DIR");
  const fs::path cls = fs::path(root) / "sys/class/hidraw/hidraw0";
  const fs::path node = fs::canonical(cls);
  fs::remove(cls);
  fs::remove_all(node);
  ASSERT_TRUE(wait_for([&] { return device->state() == DeviceState::disconnected; }, 5.0));
  EXPECT_FALSE(device->latest().connected);
  EXPECT_EQ(device->counters().disconnects, 1u);
  EXPECT_NE(status_message(*device).find("disconnected"), std::string::npos);
  device->stop();
  // Nothing left to hand out: a null device, never a null pointer.
  std::unique_ptr<Device> none = handler.open_role(Role::endoscope);
  ASSERT_NE(none, nullptr);
  EXPECT_EQ(none->state(), DeviceState::absent);
}

TEST(UmockdevInner, DISABLED_LedThenRead) {
  ASSERT_TRUE(inside_testbed()) << "run through HidapiUmockdev.*";
  // The script plays its reports only after the program wrote the LED report 04 01, which the
  // spacemouse profile sends on open: decoded reports prove the write reached the device.
  DeviceHandler handler(test::shipped_profiles());
  std::unique_ptr<Device> device = handler.open_role(Role::endoscope);
  ASSERT_EQ(device->info().backend, "hidapi");
  ASSERT_TRUE(wait_for([&] { return got_all_three_reports(*device); }, 10.0)) << "LED report not written?";
  expect_recorded_values(device->latest());
  device->stop();
}

}  // namespace
}  // namespace hysim::haptics
