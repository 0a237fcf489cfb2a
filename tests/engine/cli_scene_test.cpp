// `hysim scene` with a seed whose first draw fusion cannot build: it is redrawn from the seed, said
// on stderr, counted in the JSON, and the same seed gives the same bytes.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "engine/cli.hpp"

namespace hysim::engine {
namespace {

namespace fs = std::filesystem;

int run(std::vector<const char*> args) {
  args.insert(args.begin(), "hysim");
  return run_cli(static_cast<int>(args.size()), args.data());
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}

TEST(CliScene, AnUnbuildableFirstDrawIsRedrawnDeterministically) {
  const auto dir = fs::temp_directory_path() / "hysim_cli_scene_test";
  fs::create_directories(dir);
  const std::string a = (dir / "a.ply").string(), b = (dir / "b.ply").string();
  // Seed 31 at the left cornu first draws a myoma that fusion cannot fit into the narrow cornu (found
  // by a sweep of seeds 1-40 at three locations; placement tries only points with room after a miss).
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  ASSERT_EQ(run({"scene", "--seed", "31", "--location", "left-cornu", "--out", a.c_str(), "--json"}), kOk);
  const std::string json = testing::internal::GetCapturedStdout();
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(json.find("\"redraws\": 2"), std::string::npos) << json.substr(0, 200);
  EXPECT_NE(err.find("the first draw of seed 31 cannot be built"), std::string::npos) << err;
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  ASSERT_EQ(run({"scene", "--seed", "31", "--location", "left-cornu", "--out", b.c_str()}), kOk);
  testing::internal::GetCapturedStdout();
  testing::internal::GetCapturedStderr();
  EXPECT_EQ(slurp(a), slurp(b));
}

}  // namespace
}  // namespace hysim::engine
