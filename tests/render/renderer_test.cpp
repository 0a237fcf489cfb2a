#include "render/renderer.hpp"

#include <gtest/gtest.h>

#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <string>
#include <thread>

#include "render/hud.hpp"
#include "render/support/render_support.hpp"

namespace hysim::render {
namespace {

using test::make_renderer;

Image render(Renderer& r, const SceneMesh& scene, const EndoscopeCamera& camera, const Instrument& tool = {},
             const Hud& overlay = {}) {
  EXPECT_TRUE(r.upload(scene.view()));
  const Status status = r.draw(camera, tool, overlay);
  EXPECT_TRUE(status) << (status ? "" : status.error().message);
  Image image = r.read_pixels();
  if (const char* dir = std::getenv("HYSIM_RENDER_DUMP")) {
    static int n = 0;
    (void)save_png(image, std::string(dir) + "/" + std::to_string(n++) + ".png");
  }
  return image;
}

TEST(Renderer, RoundImageOnABlackField) {
  auto r = make_renderer(512, 400);
  ASSERT_TRUE(r);
  const Image image = render(*r, test::golden_scene(), test::phantom_pose());
  ASSERT_EQ(image.width, 512);
  ASSERT_EQ(image.height, 400);
  // Corners black.
  for (const auto& [x0, y0] : {std::pair{0, 0}, {502, 0}, {0, 390}, {502, 390}})
    for (int y = y0; y < y0 + 10; ++y)
      for (int x = x0; x < x0 + 10; ++x) ASSERT_LE(test::luma(image, x, y), 1.0f) << x << "," << y;
  // Centre lit; just outside the circle black all round; inside the rim mostly lit.
  EXPECT_GT(test::luma(image, 256, 200), 8.0f);
  const ImageCircle circle = image_circle(512, 400);
  int lit_inside = 0;
  for (int i = 0; i < 360; ++i) {
    const float a = glm::radians(static_cast<float>(i));
    const float ox = circle.centre_px.x + (circle.radius_px + 2.0f) * std::cos(a);
    const float oy = circle.centre_px.y + (circle.radius_px + 2.0f) * std::sin(a);
    EXPECT_LE(test::luma(image, static_cast<int>(ox), static_cast<int>(oy)), 1.0f) << "angle " << i;
    const float ix = circle.centre_px.x + 0.85f * circle.radius_px * std::cos(a);
    const float iy = circle.centre_px.y + 0.85f * circle.radius_px * std::sin(a);
    lit_inside += test::luma(image, static_cast<int>(ix), static_cast<int>(iy)) > 5.0f ? 1 : 0;
  }
  EXPECT_GT(lit_inside, 340);
}

TEST(Renderer, SameInputSameImageAndTheImageChangesWhenTheScopeMoves) {
  auto r = make_renderer(256, 256);
  ASSERT_TRUE(r);
  const SceneMesh scene = test::golden_scene();
  EndoscopeCamera camera = test::phantom_pose();
  const Image a = render(*r, scene, camera);
  const Image again = render(*r, scene, camera);
  EXPECT_TRUE(std::isinf(psnr(a, again)));

  camera.tip_m.z -= 0.005f;  // 5 mm deeper
  const Image deeper = render(*r, scene, camera);
  EXPECT_GT(test::changed_fraction(a, deeper), 0.03);
  camera = test::phantom_pose();
  camera.lens_rotation_deg = 20.0f;
  EXPECT_GT(test::changed_fraction(a, render(*r, scene, camera)), 0.03);
}

TEST(Renderer, PathologyInFrontAppearsInTheCentreInItsTissueColour) {
  auto r = make_renderer(320, 320);
  ASSERT_TRUE(r);
  const EndoscopeCamera camera = test::phantom_pose();
  const ImageCircle circle = image_circle(320, 320);
  const float sample = 0.12f * circle.radius_px;
  // Without a pathology, the fundus at the centre is endometrium.
  const Image empty = render(*r, make_cavity_phantom(), camera);
  EXPECT_EQ(test::nearest_tissue(test::mean_rgb(empty, 160, 160, sample)), Tissue::endometrium);
  for (const Tissue t : {Tissue::myoma, Tissue::polyp}) {
    SceneMesh scene = make_cavity_phantom();
    scene.add_ellipsoid(camera.tip_m + glm::vec3(0, 0, -0.016f), glm::vec3(0.004f), t, 32, 48);
    const Image image = render(*r, scene, camera);
    const glm::vec3 centre = test::mean_rgb(image, 160, 160, sample);
    EXPECT_EQ(test::nearest_tissue(centre), t) << "centre rgb " << centre.r << " " << centre.g << " " << centre.b;
    // Close to the lens, brighter than the far fundus.
    EXPECT_GT(centre.r + centre.g + centre.b, 1.2f * glm::dot(test::mean_rgb(empty, 160, 160, sample), glm::vec3(1)));
  }
}

// Blood in the fluid (engine/bleeding.hpp): mixed in, it darkens and reddens the whole view; a
// plume on the optical axis darkens the sight lines through it and leaves the others as they were.
TEST(Renderer, BloodInTheFluidDarkensAndReddensTheViewWhereItIs) {
  auto r = make_renderer(320, 320);
  ASSERT_TRUE(r);
  const EndoscopeCamera camera = test::phantom_pose();
  const SceneMesh scene = make_cavity_phantom();
  const ImageCircle circle = image_circle(320, 320);
  const float sample = 0.12f * circle.radius_px;
  const auto redness = [](const glm::vec3& c) { return c.r / std::max(1e-3f, c.g + c.b); };
  const Image clear = render(*r, scene, camera);
  r->style().blood.fraction = 0.004f;
  const Image mixed = render(*r, scene, camera);
  const glm::vec3 c0 = test::mean_rgb(clear, 160, 160, sample), c1 = test::mean_rgb(mixed, 160, 160, sample);
  EXPECT_LT(glm::dot(c1, glm::vec3(1)), 0.7f * glm::dot(c0, glm::vec3(1)));
  EXPECT_GT(redness(c1), 1.2f * redness(c0));
  // A plume 8 mm ahead on the axis, 3 mm across, in clear fluid.
  r->style().blood.fraction = 0.0f;
  r->style().blood.plume_count = 1;
  const glm::vec3 ahead = camera.tip_m + glm::normalize(camera.axis) * 0.008f;
  r->style().blood.plumes[0][0] = ahead.x;
  r->style().blood.plumes[0][1] = ahead.y;
  r->style().blood.plumes[0][2] = ahead.z;
  r->style().blood.plumes[0][3] = 0.003f;
  r->style().blood.plume_fraction[0] = 0.05f;
  const Image plume = render(*r, scene, camera);
  r->style().blood = {};
  const glm::vec3 centre = test::mean_rgb(plume, 160, 160, sample);
  EXPECT_LT(glm::dot(centre, glm::vec3(1)), 0.6f * glm::dot(c0, glm::vec3(1)));
  const float rim = 0.8f * circle.radius_px;
  const glm::vec3 side_clear = test::mean_rgb(clear, 160.0f + rim, 160.0f, sample);
  const glm::vec3 side_plume = test::mean_rgb(plume, 160.0f + rim, 160.0f, sample);
  EXPECT_NEAR(glm::dot(side_plume, glm::vec3(1)), glm::dot(side_clear, glm::vec3(1)),
              0.02f * glm::dot(side_clear, glm::vec3(1)) + 0.01f);
}

TEST(Renderer, AChipInFrontHidesTheWallInItsTissueColourWhereItIs) {
  auto r = make_renderer(320, 320);
  ASSERT_TRUE(r);
  const EndoscopeCamera camera = test::phantom_pose();
  const ImageCircle circle = image_circle(320, 320);
  const SceneMesh phantom = make_cavity_phantom();
  const Image empty = render(*r, phantom, camera);
  // A chip of 2 mm radius 14 mm ahead on the axis covers atan(2/14), 8 degrees about the centre;
  // the wall far off the axis is untouched.
  for (const Tissue t : {Tissue::myoma, Tissue::polyp}) {
    const Blob chip{{camera.tip_m.x, camera.tip_m.y, camera.tip_m.z - 0.014f}, 0.002f, t};
    MeshView view = phantom.view();
    view.blobs = std::span<const Blob>(&chip, 1);
    ASSERT_TRUE(r->upload(view));
    ASSERT_TRUE(r->draw(camera, {}, {}));
    const Image with = r->read_pixels();
    const glm::vec3 centre = test::mean_rgb(with, 160, 160, 0.05f * circle.radius_px);
    EXPECT_EQ(test::nearest_tissue(centre), t) << "centre rgb " << centre.r << " " << centre.g << " " << centre.b;
    EXPECT_GT(glm::dot(centre, glm::vec3(1)), 1.2f * glm::dot(test::mean_rgb(empty, 160, 160, 8), glm::vec3(1)));
    const float off = 0.8f * circle.radius_px;
    EXPECT_LT(glm::distance(test::mean_rgb(with, 160 + off, 160, 4), test::mean_rgb(empty, 160 + off, 160, 4)), 3.0f);
  }
  // The next upload without chips draws none.
  EXPECT_TRUE(std::isinf(psnr(empty, render(*r, phantom, camera))));
  // A chip the renderer cannot draw is an error value.
  const Blob bad{{0, 0, 0}, 0.0f, Tissue::polyp};
  MeshView view = phantom.view();
  view.blobs = std::span<const Blob>(&bad, 1);
  EXPECT_FALSE(r->upload(view));
}

TEST(Renderer, TheHudsStatusAndARedPerforationBannerAreDrawnInTheirBoxes) {
  constexpr int kWidth = 640, kHeight = 480;
  auto r = make_renderer(kWidth, kHeight);
  ASSERT_TRUE(r);
  Hud hud;
  hud.visible = true;
  const Image plain = render(*r, make_cavity_phantom(), test::phantom_pose(), {}, hud);
  hud.status = {{"LOOP ELECTRODE  CUT", Tone::caution}, {"EXT 12.0 mm  REMOVED 34.5 %  CHIPS 3", Tone::normal}};
  hud.alert = "PERFORATION at 01:05: the cut reached the serosa";
  hud.perforated = true;
  const Image image = render(*r, make_cavity_phantom(), test::phantom_pose(), {}, hud);
  const HudLayout layout = hud_layout(hud, kWidth, kHeight, 1.0f);
  ASSERT_EQ(layout.status_lines.size(), 2u);
  for (const Rect* b : {&layout.status, &layout.alert}) {
    int bright = 0, red = 0, changed = 0;
    for (int y = static_cast<int>(b->y); y < static_cast<int>(b->bottom()); ++y)
      for (int x = static_cast<int>(b->x); x < static_cast<int>(b->right()); ++x) {
        const std::uint8_t* p = image.at(x, y);
        bright += test::luma(image, x, y) > 200.0f || (p[0] > 200 && p[1] > 150);
        red += p[0] > 120 && p[1] < 60 && p[2] < 60;
        changed += std::abs(test::luma(image, x, y) - test::luma(plain, x, y)) > 10.0f;
      }
    const int area = static_cast<int>(b->w * b->h);
    EXPECT_GT(bright, area / 25) << "text in the box at y " << b->y;
    EXPECT_GT(changed, area / 20);
    if (b == &layout.alert) {
      EXPECT_GT(red, area / 2) << "a red banner";
    }
  }
  // The perforation tints the view: the centre of the image is redder than without it.
  const std::uint8_t* tinted = image.at(kWidth / 2, kHeight / 2);
  const std::uint8_t* clear = plain.at(kWidth / 2, kHeight / 2);
  EXPECT_GT(tinted[0] - tinted[1], clear[0] - clear[1]);
}

// A small white landmark (a myoma bead) in an otherwise empty scene; its image centroid [px].
std::optional<glm::vec2> landmark_centroid(Renderer& r, const EndoscopeCamera& camera, const glm::vec3& at) {
  SceneMesh bead;
  bead.add_ellipsoid(at, glm::vec3(0.0006f), Tissue::myoma, 24, 32);
  return test::bright_centroid(render(r, bead, camera), 20.0f);
}

TEST(Renderer, ObliqueAngleTurnsTheViewByTheRightAmount) {
  constexpr int kSize = 512;
  auto r = make_renderer(kSize, kSize);
  ASSERT_TRUE(r);
  EndoscopeCamera camera;  // at the origin, shaft along -z, up +y, fov 100 deg, kappa 0.4
  const float radius = 0.5f * kImageCircleFraction * kSize;
  const glm::vec3 on_axis{0.0f, 0.0f, -0.020f};
  for (const float oblique : kObliqueAnglesDeg) {
    camera.oblique_deg = oblique;
    // The view tilts towards "up", so a point on the shaft axis sits `oblique` below the centre:
    // r = tan(kappa alpha) / tan(kappa theta_max) with kappa = 0.4, theta_max = 50 deg.
    const float expected_y =
        0.5f * kSize + radius * std::tan(0.4f * glm::radians(oblique)) / std::tan(0.4f * glm::radians(50.0f));
    const auto c = landmark_centroid(*r, camera, on_axis);
    ASSERT_TRUE(c.has_value()) << oblique;
    EXPECT_NEAR(c->x, 0.5f * kSize, 1.0f) << oblique;
    EXPECT_NEAR(c->y, expected_y, 1.5f) << oblique;
  }
  // A 30 deg scope sees, at the centre, the point 30 deg off the shaft towards the lens's up,
  // which turns with the lens: +y at 0 deg, +x at 90 deg (right-handed about -z), -y at 180 deg.
  camera.oblique_deg = 30.0f;
  const float s = 0.020f * std::sin(glm::radians(30.0f)), z = -0.020f * std::cos(glm::radians(30.0f));
  for (const auto& [roll, at] : {std::pair{0.0f, glm::vec3(0, s, z)},
                                 {90.0f, glm::vec3(s, 0, z)},
                                 {180.0f, glm::vec3(0, -s, z)},
                                 {270.0f, glm::vec3(-s, 0, z)}}) {
    camera.lens_rotation_deg = roll;
    const auto c = landmark_centroid(*r, camera, at);
    ASSERT_TRUE(c.has_value()) << roll;
    EXPECT_NEAR(c->x, 0.5f * kSize, 1.0f) << roll;
    EXPECT_NEAR(c->y, 0.5f * kSize, 1.0f) << roll;
  }
}

TEST(Renderer, LandmarksLandWhereTheLensModelProjectsThem) {
  constexpr int kWidth = 640, kHeight = 480;
  auto r = make_renderer(kWidth, kHeight);
  ASSERT_TRUE(r);
  EndoscopeCamera camera;
  camera.tip_m = {0.002f, -0.001f, 0.003f};
  camera.axis = {0.2f, 0.1f, -1.0f};
  camera.up = {0.0f, 1.0f, 0.0f};
  camera.oblique_deg = 12.0f;
  camera.lens_rotation_deg = 63.0f;
  camera.fov_deg = 105.0f;
  camera.distortion = 0.3f;
  for (const glm::vec3 at :
       {glm::vec3(0.008f, 0.006f, -0.018f), glm::vec3(-0.004f, -0.007f, -0.02f), glm::vec3(0.014f, -0.002f, -0.012f)}) {
    const auto expected = project(camera, kWidth, kHeight, at);
    ASSERT_TRUE(expected.has_value());
    const auto c = landmark_centroid(*r, camera, at);
    ASSERT_TRUE(c.has_value());
    EXPECT_NEAR(c->x, expected->x, 1.5f);
    EXPECT_NEAR(c->y, expected->y, 1.5f);
  }
}

TEST(Renderer, RecomputedNormalsMatchAnalyticOnesAndDeformationShows) {
  auto r = make_renderer(256, 256);
  ASSERT_TRUE(r);
  SceneMesh scene = test::golden_scene();
  const EndoscopeCamera camera = test::phantom_pose();
  const Image analytic = render(*r, scene, camera);
  SceneMesh no_normals = scene;
  no_normals.normals.clear();
  const Image recomputed = render(*r, no_normals, camera);
  EXPECT_LT(test::changed_fraction(analytic, recomputed), 0.002);
  // Push the myoma 3 mm towards the scope, as a deformation would: the image follows.
  for (std::size_t v = 0; v < no_normals.vertex_count(); ++v)
    if (no_normals.tissue[v] == Tissue::myoma) no_normals.positions_m[3 * v + 2] += 0.003f;
  EXPECT_GT(test::changed_fraction(recomputed, render(*r, no_normals, camera)), 0.01);
}

TEST(Renderer, TubalOstiaAreDarkOpenings) {
  auto r = make_renderer(320, 320);
  ASSERT_TRUE(r);
  SceneMesh scene = make_cavity_phantom();
  EndoscopeCamera camera = test::phantom_pose();
  const Ostium ostium = scene.ostia[1];
  const glm::vec3 at(ostium.centre_m[0], ostium.centre_m[1], ostium.centre_m[2]);
  camera.axis = at - camera.tip_m;  // look straight at the right ostium
  const Image with = render(*r, scene, camera);
  scene.ostia.clear();
  const Image without = render(*r, scene, camera);
  // Darkest luma near the image centre, where the ostium is seen.
  const auto darkest = [](const Image& image) {
    float m = 255.0f;
    for (int y = 154; y < 166; ++y)
      for (int x = 154; x < 166; ++x) m = std::min(m, test::luma(image, x, y));
    return m;
  };
  const float lum_with = darkest(with), lum_without = darkest(without);
  // Below a tenth of the wall in linear light: (0.1)^(1/2.2) = 0.35 in the sRGB-coded image.
  EXPECT_LT(lum_with, 0.35f * lum_without);
}

TEST(Renderer, InstrumentAppearsAtTheBottomOfTheView) {
  auto r = make_renderer(320, 320);
  ASSERT_TRUE(r);
  const SceneMesh scene = make_cavity_phantom();
  const EndoscopeCamera camera = test::phantom_pose();
  const Image without = render(*r, scene, camera);
  for (const InstrumentKind kind : {InstrumentKind::grasper, InstrumentKind::loop}) {
    const Image with = render(*r, scene, camera, Instrument{kind, 0.010f, 30.0f});
    // The channel is 2.4 mm below the optic: the tool's tip at 10 mm is atan(2.4/10) below centre.
    const auto tip = project(camera, 320, 320, camera.tip_m + glm::vec3(0, -0.0024f, -0.010f));
    ASSERT_TRUE(tip.has_value());
    int changed_below = 0, changed_above = 0;
    for (int y = 0; y < 320; ++y)
      for (int x = 0; x < 320; ++x) {
        const bool changed = std::abs(test::luma(with, x, y) - test::luma(without, x, y)) > 10.0f;
        (y > 160 ? changed_below : changed_above) += changed ? 1 : 0;
      }
    EXPECT_GT(changed_below, 300) << static_cast<int>(kind);
    EXPECT_LT(changed_above, changed_below / 4) << static_cast<int>(kind);
    EXPECT_GT(std::abs(test::luma(with, static_cast<int>(tip->x), static_cast<int>(tip->y) + 4) -
                       test::luma(without, static_cast<int>(tip->x), static_cast<int>(tip->y) + 4)),
              10.0f);
  }
}

// The force gauge fills in proportion and takes the colour of its band: green below the 2.5 N
// perforation-risk threshold, amber up to the 3.3 N device limit, red at and above it.
TEST(Renderer, HudGaugesShowForceInItsBandAndPressure) {
  constexpr int kWidth = 640, kHeight = 480;
  auto r = make_renderer(kWidth, kHeight);
  ASSERT_TRUE(r);
  Hud hud;
  hud.visible = true;
  hud.elapsed_s = 95.0f;
  hud.briefing = "Remove the polyp at the fundus\nKeep pressure below 100 mmHg";
  const HudLayout layout = hud_layout(hud, kWidth, kHeight, 1.0f);
  const Rect force = gauge_bar(layout.force, layout), pressure = gauge_bar(layout.pressure, layout);
  for (const float force_n : {1.0f, 2.8f, 3.6f}) {
    hud.force_n = force_n;
    hud.pressure_pa = 0.5f * hud.pressure_max_pa;
    const Image image = render(*r, make_cavity_phantom(), test::phantom_pose(), {}, hud);
    // Count lit pixels along the bar's middle row (not the white tick marks at the thresholds).
    const auto filled = [&](const Rect& g) {
      int n = 0;
      const int y = static_cast<int>(g.y + 0.5f * g.h);
      for (int x = static_cast<int>(g.x); x < static_cast<int>(g.right()); ++x) {
        const std::uint8_t* p = image.at(x, y);
        n += test::luma(image, x, y) > 60.0f && !(p[0] > 200 && p[1] > 200 && p[2] > 200);
      }
      return n;
    };
    EXPECT_NEAR(filled(force), force_n / hud.force_max_n * force.w, 2.0f) << force_n;
    EXPECT_NEAR(filled(pressure), 0.5f * pressure.w, 2.0f);
    const std::uint8_t* p = image.at(static_cast<int>(force.x + 2), static_cast<int>(force.y + 0.5f * force.h));
    if (force_n == 1.0f) {
      EXPECT_GT(p[1], 2 * p[0]) << "green";
    } else if (force_n == 2.8f) {
      EXPECT_TRUE(p[0] > 200 && p[1] > 120 && p[2] < 80) << "amber";
    } else {
      EXPECT_TRUE(p[0] > 200 && p[1] < 80) << "red";
    }
  }
}

TEST(Renderer, OutsideViewShowsTheOrganAndDiffersFromTheEndoscope) {
  auto r = make_renderer(320, 240);
  ASSERT_TRUE(r);
  const SceneMesh scene = test::golden_scene();
  const Image inside = render(*r, scene, test::phantom_pose());
  r->set_view_mode(ViewMode::outside);
  const Image outside = render(*r, scene, test::phantom_pose());
  EXPECT_LT(psnr(inside, outside), 15.0);
  // A background fills the corners (no round mask) and the organ covers the middle.
  EXPECT_GT(test::luma(outside, 2, 2), 3.0f);
  EXPECT_GT(test::luma(outside, 160, 120), test::luma(outside, 2, 2) + 10.0f);
}

TEST(Renderer, BadInputIsAnErrorValue) {
  auto r = make_renderer(128, 128);
  ASSERT_TRUE(r);
  const std::vector<float> p{0, 0, 0, 1, 0, 0, 0, 1, 0};
  const std::vector<std::uint32_t> bad{0, 1, 7};
  const Status upload = r->upload({.positions_m = p, .normals = {}, .indices = bad, .tissue = {}});
  ASSERT_FALSE(upload);
  EXPECT_NE(upload.error().message.find("indices[2] = 7"), std::string::npos);
  EndoscopeCamera camera;
  camera.fov_deg = 10.0f;
  const Status draw = r->draw(camera, {}, {});
  ASSERT_FALSE(draw);
  EXPECT_NE(draw.error().message.find("field of view"), std::string::npos);
  EXPECT_FALSE(r->draw({}, Instrument{InstrumentKind::grasper, 0.5f, 20.0f}, {}));
  EXPECT_FALSE(Renderer::create({.width = 10, .height = 10}));
}

TEST(Renderer, NoDisplayIsAClearErrorNotACrash) {
  const char* display = std::getenv("DISPLAY");
  const std::string saved = display ? display : "";
  unsetenv("DISPLAY");
  auto r = Renderer::create({});
  if (!saved.empty()) setenv("DISPLAY", saved.c_str(), 1);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("no OpenGL context"), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("DISPLAY"), std::string::npos) << r.error().message;
}

TEST(Renderer, GoldenImagesOfTheFixedScene) {
  auto r = make_renderer(480, 360);
  ASSERT_TRUE(r);
  r->style().polyp_petechiae = true;
  EndoscopeCamera camera = test::phantom_pose();
  camera.oblique_deg = 12.0f;
  camera.lens_rotation_deg = 15.0f;
  const SceneMesh scene = test::golden_scene();
  Hud overlay;
  overlay.visible = true;
  overlay.elapsed_s = 83.0f;
  overlay.force_n = 1.3f;
  overlay.pressure_pa = 10700.0f;
  overlay.briefing = "Resect the polyp\nat the right cornu";
  const Image endoscope = render(*r, scene, camera, Instrument{InstrumentKind::grasper, 0.009f, 30.0f}, overlay);
  r->set_view_mode(ViewMode::outside);
  const Image outside = render(*r, scene, camera, Instrument{InstrumentKind::grasper, 0.009f, 30.0f});
  bool updated = false;
  for (const auto& [image, name] : {std::pair{&endoscope, "phantom_endoscope"}, {&outside, "phantom_outside"}}) {
    const std::string result = test::check_golden(*image, name, 42.0);
    std::printf("golden %s: %s\n", name, result.empty() ? "matches" : result.c_str());
    updated |= result == "updated";
    EXPECT_TRUE(result.empty() || result == "updated") << result;
  }
  if (updated) GTEST_SKIP() << "golden images rewritten (HYSIM_UPDATE_GOLDEN=1); not compared";
}

}  // namespace
}  // namespace hysim::render

namespace hysim::render {
namespace {

// Real key events into a window under X (xdotool through XTEST, as a trainee's keyboard gives
// them): held keys read as held until released, and every press of a key is counted.
TEST(Renderer, WindowKeysHeldAndPressesCountedFromRealKeyEvents) {
  if (std::system("command -v xdotool > /dev/null 2>&1") != 0) GTEST_SKIP() << "xdotool not installed";
  RendererOptions options;
  options.width = 200;
  options.height = 160;
  options.window = true;
  options.title = "hysim key test " + std::to_string(::getpid());
  auto window = Renderer::create(options);
  ASSERT_TRUE(window) << window.error().message;
  Renderer& w = *window.value();
  ASSERT_TRUE(w.draw(test::phantom_pose(), {}, {}));
  w.present();
  const std::string focus = "xdotool search --sync --name '" + options.title + "' windowfocus --sync";
  ASSERT_EQ(std::system(focus.c_str()), 0);
  // Events arrive when present() polls; wait for them (bounded) rather than for a time.
  const auto until = [&](const std::function<bool()>& done) {
    for (int i = 0; i < 500 && !done(); ++i) {
      w.present();
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return done();
  };
  EXPECT_FALSE(w.key_down(Key::c));
  ASSERT_EQ(std::system("xdotool keydown c"), 0);
  EXPECT_TRUE(until([&] { return w.key_down(Key::c); })) << "C held";
  EXPECT_EQ(w.key_presses(Key::c), 1u);
  ASSERT_EQ(std::system("xdotool keyup c"), 0);
  EXPECT_TRUE(until([&] { return !w.key_down(Key::c); })) << "C released";
  ASSERT_EQ(std::system("xdotool key x x x"), 0);
  EXPECT_TRUE(until([&] { return w.key_presses(Key::x) >= 3u; }));
  EXPECT_EQ(w.key_presses(Key::x), 3u) << "one count per press";
  EXPECT_FALSE(w.key_down(Key::x));
  EXPECT_EQ(w.key_presses(Key::space), 0u);
}

TEST(Renderer, WindowModeShowsTheSameFrameAsOffscreen) {
  RendererOptions options;
  options.width = 200;
  options.height = 160;
  options.window = true;
  auto window = Renderer::create(options);
  ASSERT_TRUE(window) << window.error().message;
  auto offscreen = test::make_renderer(200, 160);
  ASSERT_TRUE(offscreen);
  const SceneMesh scene = test::golden_scene();
  const EndoscopeCamera camera = test::phantom_pose();
  const Image shown = render(*window.value(), scene, camera);
  window.value()->present();
  EXPECT_TRUE(window.value()->window_open());
  EXPECT_EQ(window.value()->view_mode(), ViewMode::endoscope);
  EXPECT_TRUE(std::isinf(psnr(shown, render(*offscreen, scene, camera))));
}

}  // namespace
}  // namespace hysim::render
