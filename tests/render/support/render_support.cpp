#include "render/support/render_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <utility>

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

std::uint32_t OrganPhantom::cavity_vertex(int ring, int j) const {
  const int column = ((j % segments) + segments) % segments;
  return static_cast<std::uint32_t>(1 + (ring - 1) * segments + column);
}

namespace {

// A closed ellipsoid: a pole vertex, rings - 1 rings of `segments` vertices, the other pole; the
// triangles face out (inward = false) or into the ellipsoid. Returns the index of its first vertex.
std::uint32_t add_closed_ellipsoid(SceneMesh& m, const glm::vec3& c, const glm::vec3& r, Tissue label, int rings,
                                   int segments, bool inward) {
  const auto base = static_cast<std::uint32_t>(m.vertex_count());
  const float pi = 3.14159265358979323846f;
  const auto push = [&](const glm::vec3& u) {
    const glm::vec3 p = c + r * u, n = glm::normalize(u / r) * (inward ? -1.0f : 1.0f);
    m.positions_m.insert(m.positions_m.end(), {p.x, p.y, p.z});
    m.normals.insert(m.normals.end(), {n.x, n.y, n.z});
    m.tissue.push_back(label);
  };
  push({0.0f, 0.0f, 1.0f});
  for (int i = 1; i < rings; ++i) {
    const float theta = pi * static_cast<float>(i) / static_cast<float>(rings);
    for (int j = 0; j < segments; ++j) {
      const float phi = 2.0f * pi * static_cast<float>(j) / static_cast<float>(segments);
      push({std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)});
    }
  }
  push({0.0f, 0.0f, -1.0f});
  const std::uint32_t south = static_cast<std::uint32_t>(m.vertex_count()) - 1;
  const auto id = [&](int i, int j) {
    return base + 1 + static_cast<std::uint32_t>((i - 1) * segments + (j % segments));
  };
  const auto tri = [&](std::uint32_t a, std::uint32_t b, std::uint32_t d) {
    if (inward) std::swap(b, d);
    m.indices.insert(m.indices.end(), {a, b, d});
  };
  for (int j = 0; j < segments; ++j) tri(base, id(1, j), id(1, j + 1));
  for (int i = 1; i + 1 < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      tri(id(i, j), id(i + 1, j), id(i, j + 1));
      tri(id(i, j + 1), id(i + 1, j), id(i + 1, j + 1));
    }
  for (int j = 0; j < segments; ++j) tri(south, id(rings - 1, j + 1), id(rings - 1, j));
  return base;
}

}  // namespace

OrganPhantom make_organ_phantom() {
  OrganPhantom o;
  add_closed_ellipsoid(o.mesh, o.cavity_centre_m, o.cavity_radii_m, Tissue::endometrium, o.rings, o.segments, true);
  o.fundus_pole = static_cast<std::uint32_t>(o.mesh.vertex_count()) - 1;
  add_closed_ellipsoid(o.mesh, o.cavity_centre_m, o.cavity_radii_m + glm::vec3(o.wall_m), Tissue::myometrium, o.rings,
                       o.segments, false);
  return o;
}

void crumple_fundus(OrganPhantom& o) {
  constexpr float kShiftM = 0.0003f;
  for (const int j : {o.segments / 8, o.segments / 8 + o.segments / 2}) {
    const std::uint32_t v = o.cavity_vertex(o.rings - 1, j);
    const float phi = 2.0f * 3.14159265358979323846f * static_cast<float>(j) / static_cast<float>(o.segments);
    const glm::vec3 along =
        glm::normalize(glm::vec3(-o.cavity_radii_m.x * std::sin(phi), o.cavity_radii_m.y * std::cos(phi), 0.0f));
    for (int k = 0; k < 3; ++k) o.mesh.positions_m[3 * v + static_cast<std::size_t>(k)] += kShiftM * along[k];
  }
  o.mesh.normals.clear();  // deformed: the renderer recomputes them, as for a session's snapshot
}

void push_right_wall(OrganPhantom& o, float depth_m) {
  constexpr float kPatchRadiusM = 0.008f;
  const std::uint32_t cavity_end = o.fundus_pole + 1;
  for (std::uint32_t v = 0; v < cavity_end; ++v) {
    float* p = &o.mesh.positions_m[3 * v];
    if (p[0] <= 0.0f) continue;
    const float r = std::hypot(p[1] - o.cavity_centre_m.y, p[2] - o.cavity_centre_m.z);
    if (r >= kPatchRadiusM) continue;
    const float s = 1.0f - (r / kPatchRadiusM) * (r / kPatchRadiusM);
    p[0] += depth_m * s * s;
  }
  o.mesh.normals.clear();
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
