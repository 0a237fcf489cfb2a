// `hysim devices` from the outside: the built executable, its output and exit codes, with real
// recorded reports, a device script, and the recorded SpaceNavigator under umockdev.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "haptics/support/test_data.hpp"

namespace hysim::haptics {
namespace {

namespace fs = std::filesystem;

struct CliResult {
  int rc = -1;
  std::string out, err;
};

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string hysim_binary() { return std::string(HYSIM_BINARY_DIR) + "/engine/hysim"; }

// Runs `prefix hysim args...`; out/err captured separately.
CliResult run(const std::string& args, const std::string& prefix = "") {
  const fs::path dir = fs::temp_directory_path();
  const std::string tag = std::to_string(::getpid());
  const fs::path out = dir / ("hysim-cli-" + tag + ".out"), err = dir / ("hysim-cli-" + tag + ".err");
  const std::string cmd =
      prefix + quote(hysim_binary()) + " " + args + " > " + quote(out.string()) + " 2> " + quote(err.string());
  CliResult r;
  const int status = std::system(cmd.c_str());
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = test::read_text(out.string());
  r.err = test::read_text(err.string());
  fs::remove(out);
  fs::remove(err);
  return r;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> v;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) v.push_back(l);
  return v;
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (::access(hysim_binary().c_str(), X_OK) != 0)
      GTEST_SKIP() << hysim_binary() << " not built (build target hysim to run the CLI tests)";
  }
};

TEST_F(Cli, DecodesARealSpaceNavigatorReport) {
  const CliResult r = run("devices --decode spacemouse '01 64 00 ce ff 5e 01'");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("\"fields\":{\"tx\":100,\"ty\":-50,\"tz\":350}"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"translation_rate\":[0.285714286,-0.142857143,1]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"report_id\":1"), std::string::npos);
  const CliResult split = run("devices --decode spacemouse 01 64 00 ce ff 5e 01");  // one byte per argument
  ASSERT_EQ(split.rc, 0) << split.err;
  EXPECT_EQ(split.out, r.out);
  const CliResult b = run("devices --decode spacemouse 030100");
  ASSERT_EQ(b.rc, 0) << b.err;
  EXPECT_NE(b.out.find("\"buttons\":1"), std::string::npos) << b.out;
}

TEST_F(Cli, DecodeWithAProfileFile) {
  const std::string profile = test::profile_dir() + "/hysim-reference.toml";
  // x = 1000 um = 1 mm
  const CliResult r =
      run("devices --decode " + quote(profile) + " '01 e8030000 00000000 00000000 0040 0000 0000 0000 0000 00'");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("\"position\":[1,0,0]"), std::string::npos) << r.out;
}

TEST_F(Cli, MalformedInputIsExitTwoWithOneLine) {
  for (const char* args : {"devices --decode spacemouse '01 64 00'", "devices --decode spacemouse '09 00 00'",
                           "devices --decode spacemouse 'zz'", "devices --decode spacemouse '016'",
                           "devices --decode no-such-profile 01", "devices --decode /nonexistent/p.toml 01"}) {
    const CliResult r = run(args);
    EXPECT_EQ(r.rc, 2) << args;
    EXPECT_TRUE(r.out.empty()) << args << ": " << r.out;
    EXPECT_EQ(lines(r.err).size(), 1u) << args << ": " << r.err;
  }
  EXPECT_NE(run("devices --decode spacemouse '01 64 00'").err.find("needs at least 7"), std::string::npos);
}

TEST_F(Cli, BadFlagsAreExitTwo) {
  EXPECT_EQ(run("devices --monitor --duration-ms 0").rc, 2);
  EXPECT_EQ(run("devices --json").rc, 2);
  EXPECT_EQ(run("devices --decode spacemouse").rc, 2);
}

TEST_F(Cli, ListingWithoutDevicesSaysHowToFixPermissions) {
  const CliResult r = run("devices");
  ASSERT_EQ(r.rc, 0) << r.err;
  // On a machine without devices (CI) it explains udev; with devices it lists them with a profile.
  EXPECT_TRUE(r.out.find("70-hysim.rules") != std::string::npos || r.out.find("profile") != std::string::npos) << r.out;
}

TEST_F(Cli, MonitorPlaysAScriptAsJsonLines) {
  const fs::path script = fs::temp_directory_path() / ("hysim-cli-script-" + std::to_string(::getpid()) + ".txt");
  {
    std::ofstream f(script);
    f << "hysim-device-script 1\n0 pose 1 2 3 1 0 0 0 0\n20 pose 4 5 6 0 1 0 0 5\n40 disconnect\n";
  }
  const CliResult r = run("devices --monitor --json --duration-ms 400 --script " + quote(script.string()));
  fs::remove(script);
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto l = lines(r.out);
  ASSERT_GE(l.size(), 3u) << r.out;
  for (const std::string& line : l) {
    EXPECT_EQ(line.front(), '{');
    EXPECT_EQ(line.back(), '}');
    for (const char* key : {"\"device\":", "\"t_ms\":", "\"position\":", "\"orientation\":", "\"buttons\":"})
      EXPECT_NE(line.find(key), std::string::npos) << line;
  }
  EXPECT_NE(l[0].find("\"position\":[1,2,3]"), std::string::npos) << l[0];
  EXPECT_NE(l[1].find("\"position\":[4,5,6],\"orientation\":[0,1,0,0],\"buttons\":5"), std::string::npos) << l[1];
  EXPECT_NE(l.back().find("\"connected\":false"), std::string::npos) << l.back();
}

TEST_F(Cli, ListsAndMonitorsTheRecordedSpaceNavigatorUnderUmockdev) {
  const char* path = std::getenv("PATH");
  bool have = false;
  std::istringstream dirs(path ? path : "");
  for (std::string d; std::getline(dirs, d, ':');) have = have || ::access((d + "/umockdev-run").c_str(), X_OK) == 0;
  if (!have) GTEST_SKIP() << "umockdev-run not installed (Debian package umockdev)";
  const std::string dir = test::spacenavigator_dir();
  auto prefix = [&](const std::string& script) {
    return "env ASAN_OPTIONS=verify_asan_link_order=0 umockdev-run -d " + quote(dir + "/device.umockdev") +
           " -i /dev/hidraw0=" + quote(dir + "/device.ioctl") + " -s /dev/hidraw0=" + quote(dir + "/" + script) +
           " -- ";
  };
  const CliResult list = run("devices", prefix("read.script"));
  ASSERT_EQ(list.rc, 0) << list.err;
  EXPECT_NE(list.out.find("/dev/hidraw0  SpaceNavigator  [046d:c626 usage 0001:0008]  backend hidapi  profile "
                          "spacemouse (endoscope)"),
            std::string::npos)
      << list.out;
  const CliResult mon = run("devices --monitor --json --duration-ms 1500", prefix("led-then-read.script"));
  ASSERT_EQ(mon.rc, 0) << mon.err;
  const auto l = lines(mon.out);
  ASSERT_FALSE(l.empty()) << mon.err;
  EXPECT_NE(l.back().find("\"device\":\"SpaceNavigator\""), std::string::npos) << l.back();
  EXPECT_NE(l.back().find("\"buttons\":1"), std::string::npos) << l.back();
  EXPECT_NE(l.back().find("\"translation_rate\":[0.285714286,-0.142857143,1],\"rotation_rate\":[-0.0857142857,0,0.02]"),
            std::string::npos)
      << l.back();
}

}  // namespace
}  // namespace hysim::haptics
