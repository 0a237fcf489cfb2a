// `hysim validate` as a user calls it: exit codes and the error lines on stderr.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "engine/cli.hpp"

namespace hysim::engine {
namespace {

const std::string kSource = HYSIM_SOURCE_DIR;

int run(std::vector<std::string> args) {
  args.insert(args.begin(), "hysim");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  return run_cli(static_cast<int>(argv.size()), argv.data());
}

TEST(CliValidate, LibraryCasesAreValid) {
  testing::internal::CaptureStdout();
  EXPECT_EQ(run({"validate", kSource + "/scenarios/cases/random.toml", kSource + "/scenarios/cases/TEMPLATE.toml"}),
            kOk);
  const std::string out = testing::internal::GetCapturedStdout();
  EXPECT_NE(out.find("random.toml: valid"), std::string::npos);
  EXPECT_NE(out.find("TEMPLATE.toml: valid"), std::string::npos);
}

TEST(CliValidate, InvalidFileIsExitTwoWithPositionedErrors) {
  const std::string bad = kSource + "/tests/scenarios/data/invalid/unknown-keys.toml";
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  EXPECT_EQ(run({"validate", kSource + "/scenarios/cases/random.toml", bad}), kBadInput);
  const std::string err = testing::internal::GetCapturedStderr();
  testing::internal::GetCapturedStdout();
  EXPECT_NE(err.find(bad + ":2:1: titel: unknown key; did you mean 'title'?"), std::string::npos) << err;
  EXPECT_NE(err.find(bad + ":1:1: title: missing required key"), std::string::npos) << err;
}

TEST(CliValidate, ResolvePrintsTheDrawnSession) {
  testing::internal::CaptureStdout();
  EXPECT_EQ(run({"validate", kSource + "/scenarios/cases/myoma-figo1.toml", "--resolve", "42"}), kOk);
  const std::string out = testing::internal::GetCapturedStdout();
  EXPECT_NE(out.find("[[pathology]]"), std::string::npos);
  EXPECT_NE(out.find("figo = 1"), std::string::npos);
  testing::internal::CaptureStderr();
  EXPECT_EQ(run({"validate", kSource + "/scenarios/cases/random.toml", "--resolve", "xyz"}), kBadInput);
  EXPECT_NE(testing::internal::GetCapturedStderr().find("--resolve"), std::string::npos);
}

TEST(CliValidate, NoFileIsBadInput) {
  testing::internal::CaptureStderr();
  EXPECT_EQ(run({"validate"}), kBadInput);
  testing::internal::GetCapturedStderr();
}

}  // namespace
}  // namespace hysim::engine
