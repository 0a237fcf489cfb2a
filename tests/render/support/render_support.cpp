#include "render/support/render_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include <glm/geometric.hpp>

#include "render/tissue_look.hpp"

namespace hysim::render::test {

std::unique_ptr<Renderer> make_renderer(int width, int height) {
  RendererOptions options;
  options.width = width;
  options.height = height;
  auto renderer = Renderer::create(options);
  if (!renderer) {
    ADD_FAILURE() << "no renderer (run GL tests under xvfb-run): " << renderer.error().message;
    return nullptr;
  }
  return std::move(renderer.value());
}

float luma(const Image& image, int x, int y) {
  const std::uint8_t* p = image.at(x, y);
  return 0.299f * p[0] + 0.587f * p[1] + 0.114f * p[2];
}

glm::vec3 mean_rgb(const Image& image, float cx, float cy, float r) {
  glm::vec3 sum(0.0f);
  int count = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const float dx = static_cast<float>(x) + 0.5f - cx, dy = static_cast<float>(y) + 0.5f - cy;
      if (dx * dx + dy * dy > r * r) continue;
      const std::uint8_t* p = image.at(x, y);
      sum += glm::vec3(p[0], p[1], p[2]);
      ++count;
    }
  return count > 0 ? sum / static_cast<float>(count) : sum;
}

std::optional<glm::vec2> bright_centroid(const Image& image, float threshold) {
  double sx = 0, sy = 0;
  double count = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      if (luma(image, x, y) > threshold) {
        sx += x + 0.5;
        sy += y + 0.5;
        ++count;
      }
  if (count == 0) return std::nullopt;
  return glm::vec2(static_cast<float>(sx / count), static_cast<float>(sy / count));
}

double changed_fraction(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height) return 1.0;
  double changed = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) changed += std::abs(luma(a, x, y) - luma(b, x, y)) > 12.0f ? 1 : 0;
  return changed / (static_cast<double>(a.width) * a.height);
}

Tissue nearest_tissue(const glm::vec3& rgb) {
  const auto chroma = [](glm::vec3 c) { return c / std::max(c.r + c.g + c.b, 1e-6f); };
  const glm::vec3 target = chroma(rgb);
  Tissue best = Tissue::endometrium;
  float best_distance = std::numeric_limits<float>::max();
  for (const Tissue t : {Tissue::endometrium, Tissue::myoma, Tissue::polyp}) {
    const TissueLook& l = look(t);
    const glm::vec3 srgb(std::pow(l.albedo[0], 1.0f / 2.2f), std::pow(l.albedo[1], 1.0f / 2.2f),
                         std::pow(l.albedo[2], 1.0f / 2.2f));
    const glm::vec3 d = chroma(srgb) - target;
    const float distance = glm::dot(d, d);
    if (distance < best_distance) {
      best_distance = distance;
      best = t;
    }
  }
  return best;
}

EndoscopeCamera phantom_pose() {
  EndoscopeCamera camera;
  camera.tip_m = {0.0f, 0.0f, -0.008f};
  camera.axis = {0.0f, 0.0f, -1.0f};
  camera.up = {0.0f, 1.0f, 0.0f};
  return camera;
}

SceneMesh golden_scene() {
  SceneMesh scene = make_cavity_phantom();
  scene.add_ellipsoid({-0.006f, 0.002f, -0.034f}, glm::vec3(0.0045f), Tissue::myoma, 32, 48);
  scene.add_ellipsoid({0.0065f, -0.003f, -0.036f}, {0.0028f, 0.0028f, 0.0055f}, Tissue::polyp, 32, 48);
  return scene;
}

std::string golden_path(const std::string& name) {
  return std::string(HYSIM_SOURCE_DIR) + "/tests/render/golden/" + name + ".png";
}

std::string check_golden(const Image& image, const std::string& name, double min_psnr_db) {
  const std::string path = golden_path(name);
  const char* update = std::getenv("HYSIM_UPDATE_GOLDEN");
  if (update != nullptr && std::string(update) == "1") {
    if (auto status = save_png(image, path); !status) return status.error().message;
    return "updated";
  }
  auto golden = load_png(path);
  if (!golden) return golden.error().message + " (create it with HYSIM_UPDATE_GOLDEN=1)";
  const double db = psnr(image, golden.value());
  std::printf("%s: PSNR %.2f dB against the golden image\n", name.c_str(), db);
  if (db < min_psnr_db) {
    const std::string actual = std::string(HYSIM_BINARY_DIR) + "/" + name + ".actual.png";
    (void)save_png(image, actual);
    return name + ": PSNR " + std::to_string(db) + " dB below " + std::to_string(min_psnr_db) + " dB against " + path +
           "; this run's image: " + actual;
  }
  return {};
}

}  // namespace hysim::render::test
