#include "base/output_files.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fstream>

namespace hysim::base {
namespace {

namespace fs = std::filesystem;

class OutputFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("hysim-output-files-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::size_t entries() const { return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir_), {})); }
  static void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }
  static std::string read(const fs::path& p) {
    std::ifstream in(p);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
  fs::path dir_;
};

TEST_F(OutputFiles, AcceptsANewFileInAnExistingFolder) { EXPECT_FALSE(output_problem(dir_ / "a.ply")); }

TEST_F(OutputFiles, RefusesAFolderAMissingFolderAndTheInput) {
  fs::create_directories(dir_ / "d");
  EXPECT_EQ(*output_problem(dir_ / "d"), "is a folder, not a file");
  EXPECT_NE(output_problem(dir_ / "nodir" / "a.ply")->find("does not exist"), std::string::npos);
  write(dir_ / "f", "x");
  EXPECT_NE(output_problem(dir_ / "f" / "a.ply")->find("not a folder"), std::string::npos);
  write(dir_ / "case.toml", "x");
  const fs::path inputs[] = {dir_ / "case.toml"};
  EXPECT_NE(output_problem(dir_ / "." / "case.toml", inputs)->find("input file"), std::string::npos);
  EXPECT_TRUE(output_problem(""));
}

TEST_F(OutputFiles, RefusesAFolderThatCannotBeWritten) {
  if (::geteuid() == 0) GTEST_SKIP() << "root writes any folder";
  fs::create_directories(dir_ / "ro");
  ::chmod((dir_ / "ro").c_str(), 0555);
  EXPECT_NE(output_problem(dir_ / "ro" / "a")->find("cannot be written"), std::string::npos);
  ::chmod((dir_ / "ro").c_str(), 0755);
}

TEST_F(OutputFiles, CommitPublishesEveryFileTogether) {
  OutputSet set;
  write(set.stage(dir_ / "a.ply"), "A");
  write(set.stage(dir_ / "a.labels.json"), "B");
  EXPECT_EQ(entries(), 2u);  // only temporaries so far
  EXPECT_FALSE(fs::exists(dir_ / "a.ply"));
  ASSERT_FALSE(set.commit());
  EXPECT_EQ(read(dir_ / "a.ply"), "A");
  EXPECT_EQ(read(dir_ / "a.labels.json"), "B");
  EXPECT_EQ(entries(), 2u);
}

TEST_F(OutputFiles, AFolderInTheWayFailsBeforeAnyFileIsReplacedAndLeavesNothing) {
  write(dir_ / "a.ply", "old");
  fs::create_directories(dir_ / "a.labels.json");
  OutputSet set;
  write(set.stage(dir_ / "a.ply"), "new");
  write(set.stage(dir_ / "a.labels.json"), "B");
  const auto error = set.commit();
  ASSERT_TRUE(error);
  EXPECT_NE(error->find("is a folder"), std::string::npos);
  EXPECT_EQ(read(dir_ / "a.ply"), "old");
  EXPECT_EQ(entries(), 2u);  // a.ply and the folder: no temporary left
}

TEST_F(OutputFiles, AnAbandonedSetRemovesItsTemporaries) {
  {
    OutputSet set;
    write(set.stage(dir_ / "a.ply"), "A");
  }
  EXPECT_EQ(entries(), 0u);
}

TEST_F(OutputFiles, TemporariesKeepTheExtension) {
  OutputSet set;
  EXPECT_EQ(set.stage(dir_ / "scene.stl").extension(), ".stl");
  EXPECT_EQ(set.stage(dir_ / "scene.stl").parent_path(), dir_);
}

TEST_F(OutputFiles, WriteFileAtomically) {
  ASSERT_FALSE(write_file_atomically(dir_ / "r.json", "{}"));
  EXPECT_EQ(read(dir_ / "r.json"), "{}");
  fs::create_directories(dir_ / "x.json");
  EXPECT_TRUE(write_file_atomically(dir_ / "x.json", "{}"));
  EXPECT_EQ(entries(), 2u);
}

}  // namespace
}  // namespace hysim::base
