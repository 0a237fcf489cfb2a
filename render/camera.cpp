#include "render/camera.hpp"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

namespace hysim::render {
namespace {

constexpr float kDegToRad = 3.14159265358979323846f / 180.0f;
constexpr float kMinKappa = 1e-3f;  // below this the family is the equidistant (f-theta) lens

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

std::string vec_text(const glm::vec3& v) {
  return "(" + std::to_string(v.x) + ", " + std::to_string(v.y) + ", " + std::to_string(v.z) + ")";
}

}  // namespace

std::string check_camera(const EndoscopeCamera& c) {
  if (!finite(c.tip_m)) return "camera tip: not finite " + vec_text(c.tip_m);
  if (!finite(c.axis) || glm::length(c.axis) < 1e-6f) return "camera axis: must be a finite non-zero vector";
  if (!finite(c.up) || glm::length(glm::cross(glm::normalize(c.axis), c.up)) < 1e-6f)
    return "camera up: must be finite and not parallel to the axis, got " + vec_text(c.up);
  if (!std::isfinite(c.lens_rotation_deg)) return "camera lens rotation: not finite";
  if (!(c.oblique_deg >= 0.0f && c.oblique_deg <= 45.0f))
    return "camera oblique angle: " + std::to_string(c.oblique_deg) + " deg outside [0, 45]";
  if (!(c.fov_deg >= 40.0f && c.fov_deg <= 120.0f))
    return "camera field of view: " + std::to_string(c.fov_deg) + " deg outside [40, 120]";
  if (!(c.distortion > 0.0f && c.distortion <= 1.0f))
    return "camera distortion kappa: " + std::to_string(c.distortion) + " outside (0, 1]";
  if (!(c.near_m > 0.0f && c.far_m > c.near_m && std::isfinite(c.far_m))) return "camera near/far: need 0 < near < far";
  return {};
}

CameraFrame camera_frame(const EndoscopeCamera& c) {
  const glm::vec3 a = glm::normalize(c.axis);
  const glm::vec3 up0 = glm::normalize(c.up - glm::dot(c.up, a) * a);
  // Lens roll: rotate "up" about the shaft (right-handed), then tilt the view towards it.
  const float roll = c.lens_rotation_deg * kDegToRad;
  const glm::vec3 u = up0 * std::cos(roll) + glm::cross(a, up0) * std::sin(roll);
  const float tilt = c.oblique_deg * kDegToRad;
  CameraFrame f;
  f.position = c.tip_m;
  f.forward = glm::normalize(a * std::cos(tilt) + u * std::sin(tilt));
  f.up = glm::normalize(u * std::cos(tilt) - a * std::sin(tilt));
  f.right = glm::cross(f.forward, f.up);
  return f;
}

ImageCircle image_circle(int width, int height) {
  ImageCircle circle;
  circle.centre_px = {0.5f * static_cast<float>(width), 0.5f * static_cast<float>(height)};
  circle.radius_px = 0.5f * kImageCircleFraction * static_cast<float>(std::min(width, height));
  return circle;
}

float distorted_radius(float theta_rad, const EndoscopeCamera& c) {
  const float theta_max = 0.5f * c.fov_deg * kDegToRad;
  if (c.distortion < kMinKappa) return theta_rad / theta_max;
  return std::tan(c.distortion * theta_rad) / std::tan(c.distortion * theta_max);
}

float ray_angle(float radius, const EndoscopeCamera& c) {
  const float theta_max = 0.5f * c.fov_deg * kDegToRad;
  if (c.distortion < kMinKappa) return radius * theta_max;
  return std::atan(radius * std::tan(c.distortion * theta_max)) / c.distortion;
}

std::optional<glm::vec2> project(const EndoscopeCamera& c, int width, int height, const glm::vec3& point_m) {
  const CameraFrame f = camera_frame(c);
  const glm::vec3 d = point_m - f.position;
  const float x = glm::dot(d, f.right);
  const float y = glm::dot(d, f.up);
  const float z = glm::dot(d, f.forward);
  const float theta = std::atan2(std::sqrt(x * x + y * y), z);
  if (theta > 0.5f * c.fov_deg * kDegToRad) return std::nullopt;
  const float r = distorted_radius(theta, c);
  const float phi = std::atan2(y, x);
  const ImageCircle circle = image_circle(width, height);
  return glm::vec2{circle.centre_px.x + circle.radius_px * r * std::cos(phi),
                   circle.centre_px.y - circle.radius_px * r * std::sin(phi)};
}

}  // namespace hysim::render
