#include "render/camera.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

namespace hysim::render {
namespace {

TEST(Camera, FrameIsOrthonormalAndTiltedByTheObliqueAngle) {
  for (const float oblique : kObliqueAnglesDeg)
    for (const float roll : {0.0f, 37.0f, 90.0f, 200.0f}) {
      EndoscopeCamera c;
      c.axis = {0.3f, -0.2f, -1.0f};
      c.up = {0.0f, 1.0f, 0.1f};
      c.oblique_deg = oblique;
      c.lens_rotation_deg = roll;
      const CameraFrame f = camera_frame(c);
      EXPECT_NEAR(glm::length(f.forward), 1.0f, 1e-5f);
      EXPECT_NEAR(glm::dot(f.forward, f.up), 0.0f, 1e-5f);
      EXPECT_NEAR(glm::dot(f.forward, f.right), 0.0f, 1e-5f);
      const float angle = glm::degrees(std::acos(std::clamp(glm::dot(f.forward, glm::normalize(c.axis)), -1.0f, 1.0f)));
      EXPECT_NEAR(angle, oblique, 1e-2f) << "roll " << roll;
    }
}

TEST(Camera, LensRotationTurnsTheViewAroundTheShaft) {
  // A 30 deg scope rolled by 90 deg about -z looks towards the axis x (up0 = +y): a x up0 = -z x y = +x.
  EndoscopeCamera c;
  c.oblique_deg = 30.0f;
  c.lens_rotation_deg = 90.0f;
  const CameraFrame f = camera_frame(c);
  EXPECT_NEAR(f.forward.x, std::sin(glm::radians(30.0f)), 1e-5f);
  EXPECT_NEAR(f.forward.y, 0.0f, 1e-5f);
  EXPECT_NEAR(f.forward.z, -std::cos(glm::radians(30.0f)), 1e-5f);
}

TEST(Camera, DistortionFamilyMatchesKnownProjections) {
  EndoscopeCamera c;
  c.fov_deg = 100.0f;
  const float tmax = glm::radians(50.0f);
  for (const float theta : {0.1f, 0.4f, 0.8f}) {
    c.distortion = 1.0f;  // rectilinear pinhole
    EXPECT_NEAR(distorted_radius(theta, c), std::tan(theta) / std::tan(tmax), 1e-5f);
    c.distortion = 0.5f;  // stereographic
    EXPECT_NEAR(distorted_radius(theta, c), std::tan(theta / 2) / std::tan(tmax / 2), 1e-5f);
    c.distortion = 1e-4f;  // equidistant
    EXPECT_NEAR(distorted_radius(theta, c), theta / tmax, 1e-5f);
  }
  // Barrel: with kappa < 1 the edge is compressed relative to the centre.
  c.distortion = 0.4f;
  EXPECT_NEAR(distorted_radius(tmax, c), 1.0f, 1e-6f);
  for (const float theta : {0.1f, 0.4f, 0.8f}) EXPECT_GT(distorted_radius(theta, c), std::tan(theta) / std::tan(tmax));
  for (const float r : {0.0f, 0.3f, 0.77f, 1.0f}) EXPECT_NEAR(distorted_radius(ray_angle(r, c), c), r, 1e-5f);
}

TEST(Camera, ProjectsPointsOnTheViewAxisToTheCentre) {
  EndoscopeCamera c;
  c.tip_m = {0.01f, 0.0f, 0.0f};
  c.oblique_deg = 12.0f;
  const CameraFrame f = camera_frame(c);
  const auto p = project(c, 640, 480, c.tip_m + 0.02f * f.forward);
  ASSERT_TRUE(p.has_value());
  EXPECT_NEAR(p->x, 320.0f, 1e-3f);
  EXPECT_NEAR(p->y, 240.0f, 1e-3f);
  EXPECT_FALSE(project(c, 640, 480, c.tip_m - 0.02f * f.forward).has_value());
  // Image up is up: a point above the view axis lands above the centre (smaller y).
  EXPECT_LT(project(c, 640, 480, c.tip_m + 0.02f * f.forward + 0.002f * f.up)->y, 240.0f);
  EXPECT_GT(project(c, 640, 480, c.tip_m + 0.02f * f.forward + 0.002f * f.right)->x, 320.0f);
}

TEST(Camera, NamesTheBadField) {
  EndoscopeCamera c;
  c.fov_deg = 170.0f;
  EXPECT_NE(check_camera(c).find("field of view"), std::string::npos);
  c = {};
  c.up = c.axis;
  EXPECT_NE(check_camera(c).find("up"), std::string::npos);
  c = {};
  c.oblique_deg = -5.0f;
  EXPECT_NE(check_camera(c).find("oblique"), std::string::npos);
  c = {};
  c.tip_m.x = NAN;
  EXPECT_NE(check_camera(c).find("tip"), std::string::npos);
  EXPECT_EQ(check_camera(EndoscopeCamera{}), "");
}

TEST(Camera, ImageCircleIsCentredAndInsideTheFrame) {
  const ImageCircle c = image_circle(640, 480);
  EXPECT_FLOAT_EQ(c.centre_px.x, 320.0f);
  EXPECT_FLOAT_EQ(c.centre_px.y, 240.0f);
  EXPECT_FLOAT_EQ(c.radius_px, 0.5f * kImageCircleFraction * 480.0f);
}

}  // namespace
}  // namespace hysim::render
