// `hysim bench realtime --json`, run briefly: every key there, the figures consistent with each
// other (never with a speed: the machine's pace is not the test's business), bad flags exit 2.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "engine/cli.hpp"

namespace hysim::engine {
namespace {

int run(std::vector<const char*> args) {
  args.insert(args.begin(), "hysim");
  return run_cli(static_cast<int>(args.size()), args.data());
}

// The number after "key": in a flat JSON object; NaN when the key is missing.
double number(const std::string& json, const std::string& key) {
  const auto at = json.find("\"" + key + "\"");
  if (at == std::string::npos) return std::nan("");
  const auto colon = json.find(':', at);
  return std::strtod(json.c_str() + colon + 1, nullptr);
}

TEST(BenchRealtime, JsonHasEveryFigureAndTheyAgree) {
  testing::internal::CaptureStdout();
  const int rc = run({"bench", "realtime", "--json", "--seconds", "0.5"});
  const std::string out = testing::internal::GetCapturedStdout();
  ASSERT_EQ(rc, kOk) << out;
  for (const char* key : {"ticks", "late_fraction", "dropped_ticks", "lateness_p50_us", "lateness_p99_us",
                          "lateness_max_us", "baseline_late_fraction", "baseline_lateness_p99_us",
                          "device_to_force_ticks", "device_to_force_max_ticks", "device_samples", "tick_cpu"})
    EXPECT_FALSE(std::isnan(number(out, key))) << key << " missing in " << out;
  EXPECT_NE(out.find("\"protection\":\"hysim: tick thread: "), std::string::npos) << out;

  // Every deadline of the 0.5 s at 1 ms is either run or dropped (the last wake-up may run past).
  EXPECT_GE(number(out, "ticks") + number(out, "dropped_ticks"), 500.0);
  EXPECT_GE(number(out, "ticks"), 1.0);
  for (const char* p : {"", "baseline_"}) {
    const std::string pre = p;
    const double fraction = number(out, pre + "late_fraction");
    EXPECT_GE(fraction, 0.0);
    EXPECT_LE(fraction, 1.0);
    EXPECT_LE(number(out, pre + "lateness_p50_us"), number(out, pre + "lateness_p99_us"));
    EXPECT_LE(number(out, pre + "lateness_p99_us"), number(out, pre + "lateness_max_us"));
  }
  // A sample reaches the force through two device I/O iterations and a tick: never instantly.
  if (number(out, "device_samples") > 0) {
    EXPECT_GT(number(out, "device_to_force_ticks"), 0.0);
    EXPECT_LE(number(out, "device_to_force_ticks"), number(out, "device_to_force_max_ticks"));
  }
}

TEST(BenchRealtime, BadFlagsAreExitTwo) {
  testing::internal::CaptureStderr();
  EXPECT_EQ(run({"bench", "realtime", "--seconds", "0"}), kBadInput);
  EXPECT_EQ(run({"bench", "realtime", "--seconds", "soon"}), kBadInput);
  EXPECT_EQ(run({"bench", "realtime", "--tick-ms", "5"}), kBadInput);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("--seconds"), std::string::npos) << err;
  EXPECT_NE(err.find("--tick-ms"), std::string::npos) << err;
}

}  // namespace
}  // namespace hysim::engine
