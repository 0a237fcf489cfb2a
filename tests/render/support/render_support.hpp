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

//! Path of a golden image: tests/render/golden/<name>.png in the source tree.
std::string golden_path(const std::string& name);

//! Compares with the golden image (PSNR >= min_psnr_db) or, with HYSIM_UPDATE_GOLDEN=1, rewrites
//! it; returns a gtest failure message, empty on success, or "updated".
std::string check_golden(const Image& image, const std::string& name, double min_psnr_db);

}  // namespace hysim::render::test
