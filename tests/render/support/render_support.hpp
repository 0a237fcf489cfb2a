// Helpers for the render tests: image statistics and the standard test scene and pose.
#pragma once

#include <functional>
#include <memory>
#include <optional>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "render/geometry.hpp"
#include "render/image.hpp"
#include "render/renderer.hpp"

namespace hysim::render::test {

//! An offscreen renderer; the test fails (not skips) when no GL context can be had.
std::unique_ptr<Renderer> make_renderer(int width = 512, int height = 512);

//! Rec. 601 luma [0, 255].
float luma(const Image& image, int x, int y);

//! Mean RGB [0, 255] over the disk of radius r [px] around (cx, cy).
glm::vec3 mean_rgb(const Image& image, float cx, float cy, float r);

//! Centroid [px] (pixel centres at +0.5) of the pixels whose luma exceeds the threshold, if any.
std::optional<glm::vec2> bright_centroid(const Image& image, float threshold);

//! Fraction of pixels whose luma differs by more than 12 (of 255) between two same-size images.
double changed_fraction(const Image& a, const Image& b);

//! The tissue whose albedo's chromaticity (in sRGB) is nearest to the colour's chromaticity.
Tissue nearest_tissue(const glm::vec3& rgb);

//! The camera standing in the cervix-side third of the phantom, looking at the fundus.
EndoscopeCamera phantom_pose();

//! The phantom with a myoma on the left and a polyp on the right of the fundal region.
SceneMesh golden_scene();

//! A closed organ phantom [m] around the z axis like make_cavity_phantom (cervix at z = 0, fundus
//! pole at z = -50 mm): the cavity ellipsoid (endometrium, triangles wound to face the cavity)
//! inside an outer ellipsoid 12 mm larger (myometrium, facing out). Each ellipsoid closes at its
//! poles on one vertex with a fan of `segments` thin triangles, as the parametric uterus closes its
//! fundus (pathology/uterus.cpp), and has no seam: the triangles are closed and oriented.
struct OrganPhantom {
  SceneMesh mesh;
  std::uint32_t fundus_pole = 0;  //!< the cavity's vertex at the fundus
  int rings = 48, segments = 64;
  glm::vec3 cavity_centre_m{0.0f, 0.0f, -0.025f};
  glm::vec3 cavity_radii_m{0.015f, 0.010f, 0.025f};
  float wall_m = 0.012f;
  //! The cavity's vertex on ring `ring` (1 at the cervix .. rings - 1 at the fundus), column j.
  std::uint32_t cavity_vertex(int ring, int j) const;
};
OrganPhantom make_organ_phantom();

//! Crumples the fundus as the physics does the pole's slivers (issue #19): two opposite vertices of
//! the ring around the pole pushed 0.3 mm sideways, past their neighbours (the ring's edges are
//! 0.08 mm), which turns over the thin triangles between them.
void crumple_fundus(OrganPhantom& organ);

//! Pushes the cavity wall at the right side (+x) outwards by up to `depth_m` in a round patch of
//! radius 8 mm, as a scope pressed into the wall does; beyond 12 mm it passes the outer surface.
void push_right_wall(OrganPhantom& organ, float depth_m);

//! Path of a golden image: tests/render/golden/<name>.png in the source tree.
std::string golden_path(const std::string& name);

//! Compares with the golden image (PSNR >= min_psnr_db) or, with HYSIM_UPDATE_GOLDEN=1, rewrites
//! it; returns a gtest failure message, empty on success, or "updated".
std::string check_golden(const Image& image, const std::string& name, double min_psnr_db);

}  // namespace hysim::render::test
