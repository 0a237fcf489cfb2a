// What a trainee's session reports is what its replay reports (issue #19): the metrics come from
// the simulated state on the tick, so a session in a window (under the test command's virtual
// display; headless without one) and the replay of its recording write the same report.json, bar
// its date. And the seed a session prints is the session: run again with it, the same patient.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "support/run_hysim.hpp"

namespace hysim::engine {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("hysim-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// An unhurried look round through an absolute (haptic) mock device: in to 35 mm over 2 s, then
// circles of 8 mm every 4 s, no wall touched.
void write_look_round(const fs::path& file) {
  std::ofstream out(file);
  out << "hysim-device-script 1\n# t_ms pose x_mm y_mm z_mm qw qx qy qz buttons gripper\n";
  for (int k = 0; k <= 160; ++k) {
    const double t_ms = 50.0 * k, s = std::min(1.0, t_ms / 2000.0), a = 2.0 * M_PI * t_ms / 4000.0;
    char line[128];
    std::snprintf(line, sizeof line, "%.0f pose %.2f %.2f %.2f 1 0 0 0 0x0 0.0\n", t_ms, 8.0 * s * std::cos(a),
                  8.0 * s * std::sin(a), -50.0 + 20.0 * s);
    out << line;
  }
}

// The report's text without its date's value (the one field a replay writes anew).
std::string without_date(std::string json) {
  const std::size_t key = json.find("\"date_utc\"");
  if (key == std::string::npos) return json;
  const std::size_t open = json.find('"', key + 10), close = json.find('"', open + 1);
  if (open == std::string::npos || close == std::string::npos) return json;
  return json.erase(open + 1, close - open - 1);
}

TEST(LiveAndReplay, ASessionInAWindowAndTheReplayOfItsRecordingWriteTheSameReport) {
  const fs::path dir = fresh_dir("live-replay");
  write_look_round(dir / "look.script");
  const std::string case_file = std::string(HYSIM_SOURCE_DIR) + "/scenarios/cases/normal-cavity.toml";
  std::vector<std::string> live = {"run",          "--case",           case_file, "--seed", "1",
                                   "--input",      "mock:look.script", "--ticks", "8000",   "--record",
                                   "rec.hysimrec", "--report",         "live"};
  if (!std::getenv("DISPLAY")) live.push_back("--headless");  // the window needs the test command's display
  const testing::RunResult r = testing::run_hysim(live, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  if (std::getenv("DISPLAY")) {
    EXPECT_NE(r.out.find("window closed after 8000 ticks"), std::string::npos) << r.out;
  }
  const testing::RunResult replay = testing::run_hysim({"replay", "rec.hysimrec", "--report", "replayed"}, dir);
  ASSERT_EQ(replay.exit_code, 0) << replay.err;
  const std::string a = testing::read_file(dir / "live/report.json");
  const std::string b = testing::read_file(dir / "replayed/report.json");
  ASSERT_FALSE(a.empty());
  ASSERT_NE(a.find("\"surface_seen_fraction\""), std::string::npos) << a;
  EXPECT_EQ(without_date(a), without_date(b));
  fs::remove_all(dir);
}

// The first line of `text` holding `needle`, from the needle on (empty if none).
std::string line_from(const std::string& text, const std::string& needle) {
  const std::size_t at = text.find(needle);
  if (at == std::string::npos) return {};
  return text.substr(at, text.find('\n', at) - at);
}

// The digits after `needle` in `text` (empty if none).
std::string number_after(const std::string& text, const std::string& needle) {
  const std::string line = line_from(text, needle);
  std::size_t end = needle.size();
  while (end < line.size() && line[end] >= '0' && line[end] <= '9') ++end;
  return line.substr(needle.size(), end - needle.size());
}

TEST(PrintedSeed, ASessionRunAgainWithThePrintedSeedIsTheSamePatientAndNamesItsFolderAfterIt) {
  const fs::path dir = fresh_dir("printed-seed");
  // No --seed, no display, no --report: a fresh patient into a folder named after its seed.
  const std::string hysim = std::string(HYSIM_BINARY_DIR) + "/engine/hysim";
  const std::string cmd = "cd " + testing::shell_quote(dir.string()) + " && env -u DISPLAY -u WAYLAND_DISPLAY " +
                          testing::shell_quote(hysim) + " run --ticks 300 >first.out 2>first.err </dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << testing::read_file(dir / "first.err");
  const std::string first = testing::read_file(dir / "first.out");
  const std::string seed = number_after(first, "case random.toml, seed ");
  ASSERT_FALSE(seed.empty()) << first;
  EXPECT_TRUE(fs::exists(dir / ("hysim-session-" + seed) / "report.json")) << first;
  const testing::RunResult again = testing::run_hysim({"run", "--headless", "--ticks", "300", "--seed", seed}, dir);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  // The same patient: the pathology lines, the redraws, the scene's size and the session's end line.
  for (const std::string needle : {"\npolyp", "\nmyoma", "\nnormal", "case drawn again", "scene of ", "300 ticks"}) {
    const std::string line = line_from(first, needle);
    if (needle == "scene of ") {  // the build time that ends the line differs
      EXPECT_EQ(line.substr(0, line.find(" built")), line_from(again.out, needle).substr(0, line.find(" built")));
      continue;
    }
    EXPECT_EQ(line, line_from(again.out, needle)) << first << again.out;
  }
  EXPECT_FALSE(line_from(first, "300 ticks").empty()) << first;
  EXPECT_EQ(number_after(again.out, "case random.toml, seed "), seed);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace hysim::engine
