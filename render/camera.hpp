// The hysteroscope's camera: a pose at the scope tip, an oblique lens that rotates about the shaft,
// and the wide-angle barrel-distorted projection onto a round image (docs/render.md, "Camera").
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <optional>
#include <string>

namespace hysim::render {

//! Oblique angles of rigid hysteroscopes in clinical use [deg].
inline constexpr float kObliqueAnglesDeg[] = {0.0f, 12.0f, 30.0f};

struct EndoscopeCamera {
  glm::vec3 tip_m{0.0f};              //!< [m] lens position at the scope tip (world)
  glm::vec3 axis{0.0f, 0.0f, -1.0f};  //!< scope shaft direction, handle -> tip (world, any length)
  glm::vec3 up{0.0f, 1.0f, 0.0f};     //!< scope "up" at zero lens rotation: away from the light post
  float lens_rotation_deg = 0.0f;     //!< [deg] lens (and image) roll about the shaft, right-handed
  float oblique_deg = 0.0f;           //!< [deg] angle of the view direction off the shaft, towards "up"
  float fov_deg = 100.0f;             //!< [deg] full field of view across the round image, [40, 120]
  float distortion = 0.4f;            //!< lens family kappa in (0, 1]: 1 rectilinear, 0.5 stereographic,
                                      //!< -> 0 equidistant; smaller = stronger barrel distortion
  float near_m = 0.0005f;             //!< [m] nearest visible distance
  float far_m = 0.25f;                //!< [m] farthest visible distance
};

//! Orthonormal camera frame after lens rotation and oblique tilt (world vectors).
struct CameraFrame {
  glm::vec3 position{0.0f};  //!< [m]
  glm::vec3 forward{0.0f};   //!< view direction
  glm::vec3 up{0.0f};        //!< image up
  glm::vec3 right{0.0f};     //!< image right
};

//! Empty when the camera is usable; otherwise the field, its value and the allowed range.
std::string check_camera(const EndoscopeCamera& camera);

CameraFrame camera_frame(const EndoscopeCamera& camera);

//! Where the round image sits in a width x height frame [px]: centre and radius.
struct ImageCircle {
  glm::vec2 centre_px{0.0f};  //!< [px] x right, y down, from the top-left corner of the frame
  float radius_px = 0.0f;     //!< [px]
};

//! Fraction of min(width, height) that the round image's diameter covers.
inline constexpr float kImageCircleFraction = 0.94f;

ImageCircle image_circle(int width, int height);

//! Normalised image radius in [0, 1] of a ray at angle theta [rad] off the view direction:
//! r = tan(kappa theta) / tan(kappa theta_max) (kappa -> 0: theta / theta_max).
float distorted_radius(float theta_rad, const EndoscopeCamera& camera);

//! Inverse of distorted_radius: the ray angle [rad] seen at normalised image radius r.
float ray_angle(float radius, const EndoscopeCamera& camera);

//! Pixel [px] (x right, y down) where a world point [m] is seen, or nothing when it is behind the
//! lens or outside the field of view. Uses the same model as the shaders, for tests and tools.
std::optional<glm::vec2> project(const EndoscopeCamera& camera, int width, int height, const glm::vec3& point_m);

}  // namespace hysim::render
