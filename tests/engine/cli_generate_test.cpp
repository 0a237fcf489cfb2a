// `hysim generate` as a user calls it: files, JSON, PNG, determinism, and invalid input (exit 2,
// one line on stderr naming the flag, no file left behind).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "engine/cli.hpp"
#include "pathology/designer.hpp"
#include "pathology/mesh_check.hpp"
#include "pathology/mesh_io.hpp"

namespace hysim::engine {
namespace {

namespace fs = std::filesystem;

struct CliRun {
  int code;
  std::string out, err;
};

CliRun run(std::vector<std::string> args) {
  args.insert(args.begin(), "hysim");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  const int code = run_cli(static_cast<int>(argv.size()), argv.data());
  CliRun r{code, testing::internal::GetCapturedStdout(), testing::internal::GetCapturedStderr()};
  return r;
}

std::string bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The number after "key": in a flat JSON text (enough for these checks).
double json_value(const std::string& json, const std::string& key) {
  const auto at = json.find("\"" + key + "\":");
  if (at == std::string::npos) return std::numeric_limits<double>::quiet_NaN();
  return std::stod(json.substr(at + key.size() + 3));
}

class CliGenerate : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("hysim_cli_generate_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::size_t files() const {
    return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()));
  }
  fs::path dir_;
};

TEST_F(CliGenerate, MyomaToPlyWithJson) {
  const CliRun r = run({"generate", "--type", "myoma", "--diameter-mm", "30", "--figo", "2", "--seed", "5", "--out",
                        path("m.ply"), "--json", "--cap"});
  ASSERT_EQ(r.code, kOk) << r.err;
  EXPECT_TRUE(r.err.empty());
  for (const char* key :
       {"type", "seed", "parameters", "vertices", "triangles", "springs", "surface", "surface_skeleton", "skeleton",
        "surface_shear", "height_mm", "max_width_mm", "volume_ml", "generation_ms"})
    EXPECT_NE(r.out.find(std::string("\"") + key + "\""), std::string::npos) << key;
  EXPECT_NE(r.out.find("\"type\":\"myoma\""), std::string::npos);
  EXPECT_EQ(json_value(r.out, "seed"), 5);
  EXPECT_EQ(json_value(r.out, "diameter_mm"), 30);
  EXPECT_EQ(json_value(r.out, "figo"), 2);
  EXPECT_EQ(json_value(r.out, "vertices"), 48 * 32 + 2);
  EXPECT_EQ(json_value(r.out, "triangles"), 2 * 47 * 32 + 32 + 32);
  EXPECT_NEAR(json_value(r.out, "height_mm"), 30 * 0.4, 0.05 * 12);
  auto mesh = pathology::read_mesh(path("m.ply"));
  ASSERT_TRUE(mesh.has_value());
  EXPECT_TRUE(pathology::check_mesh(*mesh).closed_oriented_manifold());
  EXPECT_NEAR(json_value(r.out, "volume_ml"), pathology::enclosed_volume_m3(*mesh) * 1e6, 1e-3);
  // Height in the file is in millimetres.
  double top = 0;
  for (const auto& v : mesh->vertices_m) top = std::max(top, v.z());
  EXPECT_NEAR(top * 1e3, json_value(r.out, "height_mm"), 1e-3);
}

TEST_F(CliGenerate, PolypEveryFormatSameSeedSameBytes) {
  for (const char* ext : {"ply", "obj", "off", "stl"}) {
    const std::vector<std::string> base = {"generate",   "--type", "polyp",  "--length-mm",  "15",
                                           "--width-mm", "5,7",    "--base", "pedunculated", "--stalk-width-mm",
                                           "1.5",        "--seed", "77"};
    auto a = base, b = base, c = base;
    a.insert(a.end(), {"--out", path(std::string("a.") + ext)});
    b.insert(b.end(), {"--out", path(std::string("b.") + ext)});
    c[c.size() - 1] = "78";
    c.insert(c.end(), {"--out", path(std::string("c.") + ext)});
    ASSERT_EQ(run(a).code, kOk);
    ASSERT_EQ(run(b).code, kOk);
    ASSERT_EQ(run(c).code, kOk);
    EXPECT_EQ(bytes(path(std::string("a.") + ext)), bytes(path(std::string("b.") + ext))) << ext;
    EXPECT_NE(bytes(path(std::string("a.") + ext)), bytes(path(std::string("c.") + ext))) << ext;
  }
  const auto open = pathology::read_mesh(path("a.ply"));
  ASSERT_TRUE(open.has_value());
  EXPECT_EQ(pathology::check_mesh(*open).boundary_loops.size(), 1u);  // no --cap: open at the socket
}

TEST_F(CliGenerate, ProfilePng) {
  const CliRun r = run(
      {"generate", "--type", "polyp", "--split-tip", "0.15", "--profile-png", path("p.png"), "--out", path("p.obj")});
  ASSERT_EQ(r.code, kOk) << r.err;
  const std::string png = bytes(path("p.png"));
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  EXPECT_EQ(files(), 2u);
}

TEST_F(CliGenerate, InvalidInputIsExitTwoWithOneLineNamingTheFlag) {
  const std::string out = path("never.ply");
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--type", "tumour"}, "--type"},
      {{}, "--type"},
      {{"--type", "myoma", "--diameter-mm", "150"}, "--diameter-mm"},
      {{"--type", "myoma", "--diameter-mm", "-3"}, "--diameter-mm"},
      {{"--type", "myoma", "--diameter-mm", "0"}, "--diameter-mm"},
      {{"--type", "myoma", "--diameter-mm", "nan"}, "--diameter-mm"},
      {{"--type", "myoma", "--diameter-mm", "abc"}, "--diameter-mm"},
      {{"--type", "myoma", "--figo", "3"}, "--figo"},
      {{"--type", "myoma", "--intramural-fraction", "0.95"}, "--intramural-fraction"},
      {{"--type", "myoma", "--figo", "1", "--intramural-fraction", "0.3"}, "--figo"},
      {{"--type", "myoma", "--figo", "0", "--diameter-mm", "10", "--stalk-width-mm", "12"}, "--stalk-width-mm"},
      {{"--type", "myoma", "--figo", "1", "--stalk-width-mm", "2"}, "--stalk-width-mm"},
      {{"--type", "myoma", "--length-mm", "10"}, "--length-mm"},
      {{"--type", "polyp", "--length-mm", "61"}, "--length-mm"},
      {{"--type", "polyp", "--width-mm", "4,x"}, "--width-mm"},
      {{"--type", "polyp", "--length-mm", "10", "--width-mm", "11"}, "--width-mm"},
      {{"--type", "polyp", "--base", "flat"}, "--base"},
      {{"--type", "polyp", "--base", "pedunculated", "--stalk-length-mm", "20"}, "--stalk-length-mm"},
      {{"--type", "polyp", "--base", "pedunculated", "--stalk-width-mm", "9"}, "--stalk-width-mm"},
      {{"--type", "polyp", "--diameter-mm", "10"}, "--diameter-mm"},
      {{"--type", "polyp", "--split-tip", "0.5"}, "--split-tip"},
      {{"--type", "polyp", "--seed", "-1"}, "--seed"},
      {{"--type", "polyp", "--resolution", "2x32"}, "--resolution"},
      {{"--type", "polyp", "--resolution", "48"}, "--resolution"},
      {{"--type", "polyp", "--octaves", "0.5:0.1"}, "--octaves"},
      {{"--type", "polyp", "--octaves", "0.1"}, "--octaves"},
  };
  for (const auto& [flags, flag] : cases) {
    std::vector<std::string> args = {"generate"};
    args.insert(args.end(), flags.begin(), flags.end());
    args.insert(args.end(), {"--out", out});
    const CliRun r = run(args);
    EXPECT_EQ(r.code, kBadInput) << flag;
    EXPECT_NE(r.err.find(flag), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_TRUE(r.out.empty());
  }
  // Output paths.
  EXPECT_EQ(run({"generate", "--type", "myoma", "--out", path("x.vtk")}).code, kBadInput);
  EXPECT_EQ(run({"generate", "--type", "myoma", "--out", path("missing/x.ply")}).code, kBadInput);
  EXPECT_EQ(run({"generate", "--type", "myoma", "--out", out, "--profile-png", path("p.jpg")}).code, kBadInput);
  EXPECT_EQ(run({"generate", "--type", "myoma"}).code, kBadInput);
  EXPECT_EQ(files(), 0u);  // never a partial file
}

}  // namespace
}  // namespace hysim::engine
