// `hysim render` as a user calls it: exit codes, the no-display error, a mesh file and the default
// organ against its golden image.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/cli.hpp"
#include "pathology/mesh_io.hpp"
#include "pathology/uterus.hpp"
#include "render/image.hpp"

namespace hysim::engine {
namespace {

int run(std::vector<const char*> args) {
  args.insert(args.begin(), "hysim");
  return run_cli(static_cast<int>(args.size()), args.data());
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("hysim_cli_render_" + name)).string();
}

TEST(CliRender, BadInputIsExitTwoNamingTheFlag) {
  const std::string out = temp_path("bad.png");
  testing::internal::CaptureStderr();
  EXPECT_EQ(run({"render", "--default-organ", "--out", out.c_str(), "--oblique", "45"}), kBadInput);
  EXPECT_EQ(run({"render", "--default-organ", "--out", out.c_str(), "--width", "10"}), kBadInput);
  EXPECT_EQ(run({"render", "--default-organ", "--out", out.c_str(), "--tip", "1,2"}), kBadInput);
  EXPECT_EQ(run({"render", "--default-organ", "--out", out.c_str(), "--up", "0,0,1", "--dir", "0,0,2"}), kBadInput);
  EXPECT_EQ(run({"render", "--out", out.c_str()}), kBadInput);
  EXPECT_EQ(run({"render", "--scene", "/no/such/scene.ply", "--out", out.c_str()}), kBadInput);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("--oblique"), std::string::npos) << err;
  EXPECT_NE(err.find("--tip '1,2'"), std::string::npos) << err;
  EXPECT_NE(err.find("camera up"), std::string::npos) << err;
  EXPECT_NE(err.find("/no/such/scene.ply"), std::string::npos) << err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(CliRender, NoDisplayIsExitOneWithAClearMessage) {
  const char* display = std::getenv("DISPLAY");
  const std::string saved = display ? display : "";
  unsetenv("DISPLAY");
  const std::string out = temp_path("nodisplay.png");
  testing::internal::CaptureStderr();
  const int rc = run({"render", "--default-organ", "--out", out.c_str()});
  const std::string err = testing::internal::GetCapturedStderr();
  if (!saved.empty()) setenv("DISPLAY", saved.c_str(), 1);
  EXPECT_EQ(rc, kFailure);
  EXPECT_NE(err.find("no OpenGL context"), std::string::npos) << err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(CliRender, DefaultOrganMatchesItsGoldenImage) {
  const std::string out = temp_path("organ.png");
  testing::internal::CaptureStdout();
  ASSERT_EQ(run({"render", "--default-organ", "--out", out.c_str(), "--width", "400", "--height", "300", "--oblique",
                 "12", "--lens-rotation", "-20", "--instrument", "grasper", "--petechiae"}),
            kOk);
  EXPECT_NE(testing::internal::GetCapturedStdout().find("wrote"), std::string::npos);
  auto image = render::load_png(out);
  ASSERT_TRUE(image) << image.error().message;
  EXPECT_EQ(image.value().width, 400);
  const std::string golden = std::string(HYSIM_SOURCE_DIR) + "/tests/render/golden/default_organ.png";
  const char* update = std::getenv("HYSIM_UPDATE_GOLDEN");
  if (update != nullptr && std::string(update) == "1") {
    ASSERT_TRUE(render::save_png(image.value(), golden));
    GTEST_SKIP() << "golden image rewritten: " << golden;
  }
  auto expected = render::load_png(golden);
  ASSERT_TRUE(expected) << expected.error().message << " (create it with HYSIM_UPDATE_GOLDEN=1)";
  const double db = render::psnr(image.value(), expected.value());
  std::printf("default_organ: PSNR %.2f dB against the golden image\n", db);
  EXPECT_GE(db, 42.0) << "this run's image: " << out;
}

TEST(CliRender, SceneFileRendersLikeTheOrganItHolds) {
  // The default organ written to a PLY (mm, tissue labels) renders as the organ itself.
  auto organ = pathology::build_organ(pathology::OrganParams{});
  ASSERT_TRUE(organ);
  const std::string ply = temp_path("organ.ply");
  ASSERT_TRUE(pathology::write_mesh(ply, organ.value().mesh));
  const std::string from_file = temp_path("from_file.png"), from_params = temp_path("from_params.png");
  const std::vector<const char*> pose = {"--tip", "0,2,40", "--look-at", "0,8,70", "--width", "256", "--height", "256"};
  std::vector<const char*> a = {"render", "--scene", ply.c_str(), "--out", from_file.c_str()};
  std::vector<const char*> b = {"render", "--default-organ", "--out", from_params.c_str()};
  a.insert(a.end(), pose.begin(), pose.end());
  b.insert(b.end(), pose.begin(), pose.end());
  testing::internal::CaptureStdout();
  ASSERT_EQ(run(a), kOk);
  ASSERT_EQ(run(b), kOk);
  // Another pose must give another image.
  const std::string turned = temp_path("turned.png");
  std::vector<const char*> c = b;
  c[3] = turned.c_str();
  c.insert(c.end(), {"--oblique", "30", "--lens-rotation", "90"});
  ASSERT_EQ(run(c), kOk);
  testing::internal::GetCapturedStdout();
  auto file_image = render::load_png(from_file), params_image = render::load_png(from_params),
       turned_image = render::load_png(turned);
  ASSERT_TRUE(file_image && params_image && turned_image);
  EXPECT_GT(render::psnr(file_image.value(), params_image.value()), 35.0);
  EXPECT_LT(render::psnr(params_image.value(), turned_image.value()), 25.0);
}

}  // namespace
}  // namespace hysim::engine
