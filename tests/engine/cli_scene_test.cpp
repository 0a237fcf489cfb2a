// `hysim scene` with a seed whose first draw fusion cannot build: it is redrawn from the seed, said
// on stderr, counted in the JSON, and the same seed gives the same bytes.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "base/json.hpp"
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
  // Seed 37 at the right cornu first draws a pathology that fusion cannot fit there (found by a sweep
  // of seeds 1-40 at both cornua and the isthmus: since myomas make their room, it is the only one).
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  ASSERT_EQ(run({"scene", "--seed", "37", "--location", "right-cornu", "--out", a.c_str(), "--json"}), kOk);
  const std::string json = testing::internal::GetCapturedStdout();
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(base::Json::parse(json).at("redraws"), 1) << json.substr(0, 200);
  EXPECT_NE(err.find("the first draw of seed 37 cannot be built"), std::string::npos) << err;
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  ASSERT_EQ(run({"scene", "--seed", "37", "--location", "right-cornu", "--out", b.c_str()}), kOk);
  testing::internal::GetCapturedStdout();
  testing::internal::GetCapturedStderr();
  EXPECT_EQ(slurp(a), slurp(b));
}

TEST(CliScene, ZeroPathologiesGiveTheHealthyOrgan) {
  const auto dir = fs::temp_directory_path() / "hysim_cli_scene_test";
  fs::create_directories(dir);
  const std::string out = (dir / "healthy.ply").string();
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  ASSERT_EQ(run({"scene", "--seed", "5", "--pathologies", "0", "--out", out.c_str(), "--json"}), kOk);
  const std::string json = testing::internal::GetCapturedStdout();
  testing::internal::GetCapturedStderr();
  const base::Json summary = base::Json::parse(json);
  EXPECT_EQ(summary.at("pathologies"), base::Json::array()) << json.substr(0, 400);
  EXPECT_EQ(summary.at("springs_by_kind").at("fusion"), 0) << json.substr(0, 400);
}

TEST(CliScene, JsonStatesTheRequestedAndTheBuiltSizeUnderTheFlagsKeys) {
  const auto dir = fs::temp_directory_path() / "hysim_cli_scene_test";
  fs::create_directories(dir);
  const std::string out = (dir / "given.ply").string();
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  ASSERT_EQ(run({"scene", "--seed", "2", "--type", "myoma", "--diameter-mm", "8", "--intramural-fraction", "0.3",
                 "--location", "posterior", "--out", out.c_str(), "--json"}),
            kOk);
  const std::string json = testing::internal::GetCapturedStdout();
  testing::internal::GetCapturedStderr();
  // A given size is built as given: requested and built agree, and the FIGO type is the clinical one.
  const base::Json same = {{"type", "myoma"}, {"diameter_mm", 8}, {"figo", 1}, {"intramural_fraction", 0.3}};
  const base::Json summary = base::Json::parse(json);
  ASSERT_EQ(summary.at("pathologies").size(), 1u) << json.substr(0, 1200);
  const base::Json& pathology = summary.at("pathologies").at(0);
  EXPECT_EQ(pathology.at("requested"), same) << json.substr(0, 1200);
  EXPECT_EQ(pathology.at("built"), same) << json.substr(0, 1200);
  EXPECT_EQ(pathology.at("shrinks"), 0);
  EXPECT_EQ(pathology.at("figo"), 1);
}

TEST(CliScene, AnImpossibleGivenSizeIsRefusedWithExitTwoAndTheReason) {
  const auto dir = fs::temp_directory_path() / "hysim_cli_scene_test";
  fs::create_directories(dir);
  const std::string out = (dir / "refused.ply").string();
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  EXPECT_EQ(run({"scene", "--seed", "2", "--type", "polyp", "--length-mm", "60", "--width-mm", "40", "--location",
                 "left-cornu", "--out", out.c_str()}),
            kBadInput);
  testing::internal::GetCapturedStdout();
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("pathology 1: polyp"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace hysim::engine
