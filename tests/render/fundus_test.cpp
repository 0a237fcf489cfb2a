// The fundus apex and the wall under the scope (issue #19, item 8). The apex closes on one vertex
// with a fan of thin triangles; where deformation turns some of them over, plain area-weighted
// normals point opposite ways across one triangle and shade black cracks: the renderer's normals
// keep one orientation, a forward view of a crumpled apex matches its golden image and has no
// near-black pixel about the apex. A scope pressing the cavity wall past the organ's outer surface
// must not show that surface (seen from inside tissue) as a flat polygon: from the cavity the
// organ looks the same with or without its outer surface.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <glm/geometric.hpp>
#include <string>
#include <utility>
#include <vector>

#include "render/camera.hpp"
#include "render/geometry.hpp"
#include "render/renderer.hpp"
#include "render/support/render_support.hpp"

namespace hysim::render {
namespace {

glm::vec3 at(const std::vector<float>& a, std::uint32_t v) { return {a[3 * v], a[3 * v + 1], a[3 * v + 2]}; }

// Plain area-weighted vertex normals (what the renderer computed before issue #19).
std::vector<float> area_weighted(const SceneMesh& m) {
  std::vector<float> n(m.positions_m.size(), 0.0f);
  for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    const std::uint32_t i[3] = {m.indices[t], m.indices[t + 1], m.indices[t + 2]};
    const glm::vec3 c = glm::cross(at(m.positions_m, i[1]) - at(m.positions_m, i[0]),
                                   at(m.positions_m, i[2]) - at(m.positions_m, i[0]));
    for (const std::uint32_t v : i)
      for (int k = 0; k < 3; ++k) n[3 * v + static_cast<std::size_t>(k)] += c[k];
  }
  for (std::size_t v = 0; 3 * v < n.size(); ++v) {
    const glm::vec3 x = at(n, static_cast<std::uint32_t>(v));
    const glm::vec3 u = x / glm::length(x);
    for (int k = 0; k < 3; ++k) n[3 * v + static_cast<std::size_t>(k)] = u[k];
  }
  return n;
}

// The smallest cosine between two vertex normals of one triangle within `radius_m` of a point.
float worst_triangle_cosine(const SceneMesh& m, const std::vector<float>& normals, const glm::vec3& near_m,
                            float radius_m) {
  float worst = 1.0f;
  for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    bool close = false;
    for (int k = 0; k < 3; ++k)
      close |= glm::length(at(m.positions_m, m.indices[t + static_cast<std::size_t>(k)]) - near_m) < radius_m;
    if (!close) continue;
    for (int k = 0; k < 3; ++k)
      worst = std::min(worst, glm::dot(at(normals, m.indices[t + static_cast<std::size_t>(k)]),
                                       at(normals, m.indices[t + static_cast<std::size_t>((k + 1) % 3)])));
  }
  return worst;
}

TEST(Normals, ACrumpledApexKeepsEachTrianglesNormalsFacingOneWay) {
  test::OrganPhantom organ = test::make_organ_phantom();
  const glm::vec3 apex = at(organ.mesh.positions_m, organ.fundus_pole);
  std::vector<float> normals;
  // Where nothing is turned over the normals are the area-weighted ones, bit for bit.
  compute_vertex_normals(organ.mesh.positions_m, organ.mesh.indices, normals);
  const std::vector<float> plain = area_weighted(organ.mesh);
  ASSERT_EQ(normals.size(), plain.size());
  std::size_t differ = 0, first = 0;
  for (std::size_t i = 0; i < plain.size(); ++i)
    if (normals[i] != plain[i] && differ++ == 0) first = i;
  EXPECT_EQ(differ, 0u) << "first at vertex " << first / 3 << ": " << normals[first] << " against " << plain[first];
  test::crumple_fundus(organ);
  // The fixture does what the physics did to the apex: area weighting points opposite ways.
  EXPECT_LT(worst_triangle_cosine(organ.mesh, area_weighted(organ.mesh), apex, 0.003f), -0.9f);
  compute_vertex_normals(organ.mesh.positions_m, organ.mesh.indices, normals);
  EXPECT_GT(worst_triangle_cosine(organ.mesh, normals, apex, 0.003f), 0.5f);
  // And they face the cavity there (the cavity's triangles are wound to face it: +z at the fundus).
  EXPECT_GT(at(normals, organ.fundus_pole).z, 0.99f);
  for (int j = 0; j < organ.segments; ++j) EXPECT_GT(at(normals, organ.cavity_vertex(organ.rings - 1, j)).z, 0.5f) << j;
}

TEST(Normals, ClosedOrientedAndTheWindingNumberTellTissueFromFluid) {
  const test::OrganPhantom organ = test::make_organ_phantom();
  EXPECT_TRUE(closed_oriented(organ.mesh.indices));
  EXPECT_FALSE(closed_oriented(make_cavity_phantom().indices));  // a seam of duplicated vertices
  std::vector<std::uint32_t> open(organ.mesh.indices.begin() + 3, organ.mesh.indices.end());
  EXPECT_FALSE(closed_oriented(open));
  std::vector<std::uint32_t> flipped = organ.mesh.indices;
  std::swap(flipped[1], flipped[2]);
  EXPECT_FALSE(closed_oriented(flipped));
  const auto w = [&](const glm::vec3& p) { return winding_number(organ.mesh.positions_m, organ.mesh.indices, p); };
  EXPECT_NEAR(w(organ.cavity_centre_m), 0.0, 1e-6);                            // the fluid
  EXPECT_NEAR(w(organ.cavity_centre_m + glm::vec3(0.021f, 0, 0)), 1.0, 1e-6);  // in the wall
  EXPECT_NEAR(w(glm::vec3(0.1f, 0.0f, 0.0f)), 0.0, 1e-6);                      // outside the organ
}

// The scope 8 mm from the fundus, looking at it.
EndoscopeCamera fundus_camera(const test::OrganPhantom& organ) {
  EndoscopeCamera camera;
  camera.tip_m = at(organ.mesh.positions_m, organ.fundus_pole) + glm::vec3(0.0f, 0.0f, 0.008f);
  camera.axis = {0.0f, 0.0f, -1.0f};
  camera.up = {0.0f, 1.0f, 0.0f};
  return camera;
}

Image draw(Renderer& r, const SceneMesh& scene, const EndoscopeCamera& camera) {
  EXPECT_TRUE(r.upload(scene.view()));
  const Status status = r.draw(camera, {}, {});
  EXPECT_TRUE(status) << (status ? "" : status.error().message);
  Image image = r.read_pixels();
  if (const char* dir = std::getenv("HYSIM_RENDER_DUMP")) {  // as renderer_test.cpp: to look at them
    static int n = 0;
    (void)save_png(image, std::string(dir) + "/fundus_" + std::to_string(n++) + ".png");
  }
  return image;
}

TEST(Fundus, ForwardViewOfACrumpledApexMatchesItsGoldenAndHasNoBlackCracks) {
  constexpr int kSize = 512;
  auto r = test::make_renderer(kSize, kSize);
  ASSERT_TRUE(r);
  test::OrganPhantom organ = test::make_organ_phantom();
  test::crumple_fundus(organ);
  const EndoscopeCamera camera = fundus_camera(organ);
  const Image image = draw(*r, organ.mesh, camera);
  // Independent of the golden: about the apex (the ring around it lies 1 mm off, 7 deg, ~35 px)
  // the lit wall has no near-black pixel; the darkest is over half the region's median.
  const auto apex = project(camera, kSize, kSize, at(organ.mesh.positions_m, organ.fundus_pole));
  ASSERT_TRUE(apex.has_value());
  std::vector<float> lumas;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x)
      if (std::hypot(static_cast<float>(x) + 0.5f - apex->x, static_cast<float>(y) + 0.5f - apex->y) < 60.0f)
        lumas.push_back(test::luma(image, x, y));
  ASSERT_GT(lumas.size(), 10000u);
  std::sort(lumas.begin(), lumas.end());
  const float median = lumas[lumas.size() / 2];
  std::printf("apex region: darkest luma %.1f, median %.1f\n", static_cast<double>(lumas.front()),
              static_cast<double>(median));
  EXPECT_GT(median, 60.0f) << "the apex is lit";
  EXPECT_GT(lumas.front(), 0.5f * median) << "a near-black crack at the apex";
  const std::string result = test::check_golden(image, "fundus_forward", 42.0);
  if (result == "updated") GTEST_SKIP() << "golden image rewritten (HYSIM_UPDATE_GOLDEN=1); not compared";
  EXPECT_TRUE(result.empty()) << result;
}

TEST(Fundus, AWallPressedPastTheOuterSurfaceShowsTheWallNotTheOuterSurface) {
  constexpr int kSize = 320;
  auto r = test::make_renderer(kSize, kSize);
  ASSERT_TRUE(r);
  test::OrganPhantom organ = test::make_organ_phantom();
  // The scope pressed 12.5 mm into the right wall (the outer surface is 12 mm beyond it), its lens
  // 1.75 mm (the sheath radius) from the displaced wall, looking at it.
  constexpr float kPushM = 0.0125f, kSheathRadiusM = 0.00175f;
  test::push_right_wall(organ, kPushM);
  EndoscopeCamera camera;
  camera.tip_m = organ.cavity_centre_m + glm::vec3(organ.cavity_radii_m.x + kPushM - kSheathRadiusM, 0.0f, 0.0f);
  camera.axis = {1.0f, 0.0f, 0.0f};
  camera.up = {0.0f, 0.0f, -1.0f};
  ASSERT_GT(camera.tip_m.x, 0.0f);
  // The outer surface now lies between the lens and the wall about the view's centre.
  EXPECT_LT(organ.cavity_radii_m.x + organ.wall_m, organ.cavity_radii_m.x + kPushM);
  const Image whole = draw(*r, organ.mesh, camera);
  SceneMesh cavity = organ.mesh;  // the cavity alone: the outer ellipsoid's triangles dropped
  const std::uint32_t cavity_vertices = organ.fundus_pole + 1;
  std::vector<std::uint32_t> kept;
  for (std::size_t t = 0; t + 2 < organ.mesh.indices.size(); t += 3)
    if (organ.mesh.indices[t] < cavity_vertices)
      kept.insert(kept.end(), organ.mesh.indices.begin() + static_cast<std::ptrdiff_t>(t),
                  organ.mesh.indices.begin() + static_cast<std::ptrdiff_t>(t + 3));
  cavity.indices = kept;
  const Image wall_only = draw(*r, cavity, camera);
  const double db = psnr(whole, wall_only);
  std::printf("pressed wall: PSNR %.2f dB between the organ and its cavity alone; changed %.4f\n", db,
              test::changed_fraction(whole, wall_only));
  EXPECT_LT(test::changed_fraction(whole, wall_only), 0.001) << "the outer surface shows in front of the wall";
  EXPECT_GT(db, 45.0);
  // The wall is lit across the view (close up), not a dark polygon.
  EXPECT_GT(test::luma(whole, kSize / 2, kSize / 2), 60.0f);
  // An organ wound the other way round (faces into the tissue) is drawn whole, not culled to its
  // outer surface: seen from the cavity it looks as the organ does.
  const test::OrganPhantom plain = test::make_organ_phantom();
  SceneMesh inverted = plain.mesh;
  for (std::size_t t = 0; t + 2 < inverted.indices.size(); t += 3)
    std::swap(inverted.indices[t + 1], inverted.indices[t + 2]);
  inverted.normals.clear();
  SceneMesh upright = plain.mesh;
  upright.normals.clear();
  EXPECT_LT(signed_volume_m3(inverted.positions_m, inverted.indices), 0.0);
  EXPECT_GT(signed_volume_m3(upright.positions_m, upright.indices), 0.0);
  const EndoscopeCamera at_fundus = fundus_camera(plain);
  EXPECT_LT(test::changed_fraction(draw(*r, upright, at_fundus), draw(*r, inverted, at_fundus)), 0.001);
}

}  // namespace
}  // namespace hysim::render
