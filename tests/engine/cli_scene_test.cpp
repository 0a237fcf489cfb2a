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
  // Seed 7 at the left cornu first draws a polyp taller than the free depth in front of the wall
  // (found by a sweep; default seeds 1-300 now all build on the first draw).
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  ASSERT_EQ(run({"scene", "--seed", "7", "--location", "left-cornu", "--out", a.c_str(), "--json"}), kOk);
  const std::string json = testing::internal::GetCapturedStdout();
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(json.find("\"redraws\": 1"), std::string::npos) << json.substr(0, 200);
  EXPECT_NE(err.find("is larger than the cavity here"), std::string::npos) << err;
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  ASSERT_EQ(run({"scene", "--seed", "7", "--location", "left-cornu", "--out", b.c_str()}), kOk);
  testing::internal::GetCapturedStdout();
  testing::internal::GetCapturedStderr();
  EXPECT_EQ(slurp(a), slurp(b));
}

}  // namespace
}  // namespace hysim::engine
