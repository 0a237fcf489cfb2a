#include "engine/cli.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "hysim/version.hpp"

namespace hysim::engine {
namespace {

int run(std::vector<const char*> args) {
  args.insert(args.begin(), "hysim");
  return run_cli(static_cast<int>(args.size()), args.data());
}

TEST(Cli, VersionPrintsVersionAndHash) {
  testing::internal::CaptureStdout();
  EXPECT_EQ(run({"--version"}), kOk);
  const std::string out = testing::internal::GetCapturedStdout();
  EXPECT_NE(out.find(kVersion), std::string::npos);
  EXPECT_NE(out.find(kGitHash), std::string::npos);
}

TEST(Cli, HelpListsSubcommands) {
  testing::internal::CaptureStdout();
  EXPECT_EQ(run({"--help"}), kOk);
  EXPECT_NE(testing::internal::GetCapturedStdout().find("info"), std::string::npos);
}

TEST(Cli, UnknownInputIsExitTwo) {
  testing::internal::CaptureStderr();
  EXPECT_EQ(run({"--no-such-flag"}), kBadInput);
  EXPECT_EQ(run({"no-such-command"}), kBadInput);
  EXPECT_FALSE(testing::internal::GetCapturedStderr().empty());
}

}  // namespace
}  // namespace hysim::engine
