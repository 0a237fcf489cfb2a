// `hysim generate`: design one myoma or polyp (paper section 3) and export it as a mesh file in
// millimetres, with an optional JSON summary and a profile plot (undistorted | distorted).
#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "base/json.hpp"
#include "base/output_files.hpp"
#include "engine/commands.hpp"
#include "engine/pathology_flags.hpp"
#include "pathology/designer.hpp"
#include "pathology/mesh_io.hpp"
#include "pathology/profile.hpp"

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wsign-conversion"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wimplicit-fallthrough"
#pragma GCC diagnostic ignored "-Wdouble-promotion"
#define STB_IMAGE_WRITE_STATIC  // private copy: no clash with another translation unit's stb
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb/stb_image_write.h>
#pragma GCC diagnostic pop

namespace hysim::engine {

namespace {

using pathology::Pathology;
using pathology::Vec2;
using pathology::Vec3;

struct GenerateOptions {
  PathologyFlags pathology;
  std::string out;
  std::string profile_png;
  bool cap = false;
  bool json = false;
};

int bad_input(const std::string& message) {
  std::cerr << "hysim generate: " << message << "\n";
  return kBadInput;
}

int failure(const std::string& message) {
  std::cerr << "hysim generate: " << message << "\n";
  return kFailure;
}

// The folder of an output file must exist: a missing one is a mistake in the command line.
std::string check_output_path(const char* flag, const std::string& path) {
  if (const auto problem = base::output_problem(path)) return std::string(flag) + " '" + path + "' " + *problem;
  return {};
}

// --- Profile plot: two panels, the x-z section of the undistorted design and of the result. ---
struct Image {
  int width, height;
  std::vector<unsigned char> rgb;
  void plot(int x, int y, const unsigned char* c) {
    if (x < 0 || y < 0 || x >= width || y >= height) return;
    std::copy(c, c + 3, &rgb[3 * (static_cast<std::size_t>(y) * width + x)]);
  }
  void line(double x0, double y0, double x1, double y1, const unsigned char* c) {
    const int steps = static_cast<int>(std::ceil(std::max(std::abs(x1 - x0), std::abs(y1 - y0)))) + 1;
    for (int s = 0; s <= steps; ++s) {
      const double a = static_cast<double>(s) / steps;
      const int x = static_cast<int>(std::lround(x0 + a * (x1 - x0)));
      const int y = static_cast<int>(std::lround(y0 + a * (y1 - y0)));
      for (int dx = 0; dx < 2; ++dx)
        for (int dy = 0; dy < 2; ++dy) plot(x + dx, y + dy, c);
    }
  }
};

std::string write_profile_png(const std::string& path, const Pathology& result) {
  auto profile = pathology::design_profile(result.params);
  if (!profile) return profile.error().message;
  // Undistorted section: the profile curve and its mirror; distorted: meridians phi = 0 and pi.
  std::vector<Vec2> undistorted, distorted;
  for (int k = 0; k <= 400; ++k) {
    const Vec2 c = profile->curve.evaluate(k / 400.0);
    undistorted.emplace_back(c.x(), c.y());
  }
  const std::uint32_t points = result.params.points, rings = result.params.rings;
  const auto& v = result.surface.vertices_m;
  const std::uint32_t opposite = points / 2;
  std::vector<Vec2> right, left;
  for (std::uint32_t j = 0; j < rings; ++j) {
    right.emplace_back(v[j * points].x(), v[j * points].z());
    left.emplace_back(v[j * points + opposite].x(), v[j * points + opposite].z());
  }
  const Vec3& pole = v.back();
  right.emplace_back(pole.x(), pole.z());
  left.emplace_back(pole.x(), pole.z());
  double extent_x = 1e-9, extent_z = 1e-9;
  for (const auto* pts : {&undistorted, &right, &left})
    for (const auto& q : *pts) {
      extent_x = std::max(extent_x, std::abs(q.x()));
      extent_z = std::max(extent_z, q.y());
    }
  Image image{1000, 500, std::vector<unsigned char>(1000 * 500 * 3, 255)};
  const unsigned char grey[3] = {170, 170, 170}, blue[3] = {30, 70, 200}, red[3] = {200, 40, 40};
  const double scale = std::min(430.0 / extent_z, 220.0 / extent_x);  // pixels per metre, both panels
  auto to_px = [&](int panel, const Vec2& q) {
    return Vec2(250.0 + 500.0 * panel + q.x() * scale, 470.0 - q.y() * scale);
  };
  for (int panel = 0; panel < 2; ++panel) {
    image.line(500.0 * panel + 20, 470, 500.0 * panel + 480, 470, grey);  // the socket plane Σ
    image.line(500.0 * panel + 250, 470, 500.0 * panel + 250, 20, grey);  // the skeleton axis
  }
  auto polyline = [&](int panel, const std::vector<Vec2>& pts, bool mirror, const unsigned char* c) {
    for (std::size_t k = 1; k < pts.size(); ++k) {
      const Vec2 a = mirror ? Vec2(-pts[k - 1].x(), pts[k - 1].y()) : pts[k - 1];
      const Vec2 b = mirror ? Vec2(-pts[k].x(), pts[k].y()) : pts[k];
      const Vec2 pa = to_px(panel, a), pb = to_px(panel, b);
      image.line(pa.x(), pa.y(), pb.x(), pb.y(), c);
    }
  };
  polyline(0, undistorted, false, blue);
  polyline(0, undistorted, true, blue);
  polyline(1, undistorted, false, grey);
  polyline(1, undistorted, true, grey);
  polyline(1, right, false, red);
  polyline(1, left, false, red);
  if (!stbi_write_png(path.c_str(), image.width, image.height, 3, image.rgb.data(), image.width * 3))
    return "--profile-png: cannot write the file";
  return {};
}

std::string json_summary(const Pathology& r, const pathology::TriangleMesh& exported, bool capped, double ms,
                         const std::string& out_path) {
  const auto& p = r.params;
  auto mm = [](double m) { return m * 1e3; };
  base::Json parameters = base::Json::object();
  if (r.type == pathology::PathologyType::myoma) {
    parameters["diameter_mm"] = mm(p.myoma.diameter_m);
    if (p.myoma.figo >= 0) parameters["figo"] = p.myoma.figo;
    parameters["intramural_fraction"] = p.myoma.intramural_fraction;
    if (p.myoma.stalk_width_m) parameters["stalk_width_mm"] = mm(*p.myoma.stalk_width_m);
    if (p.myoma.stalk_length_m) parameters["stalk_length_mm"] = mm(*p.myoma.stalk_length_m);
  } else {
    parameters["length_mm"] = mm(p.polyp.length_m);
    parameters["width_mm"] = {mm(p.polyp.width1_m), mm(p.polyp.width2_m)};
    parameters["base"] = pathology::to_string(p.polyp.base);
    if (p.polyp.stalk_width_m) parameters["stalk_width_mm"] = mm(*p.polyp.stalk_width_m);
    if (p.polyp.stalk_length_m) parameters["stalk_length_mm"] = mm(*p.polyp.stalk_length_m);
    parameters["split_tip"] = p.polyp.split_tip;
  }
  parameters["resolution"] = {{"rings", p.rings}, {"points", p.points}};
  base::Json octaves = base::Json::array();
  for (const auto& octave : *p.octaves)
    octaves.push_back({{"amplitude", octave.amplitude}, {"filter_length", octave.filter_length}});
  parameters["octaves"] = std::move(octaves);
  parameters["cap"] = capped;

  base::Json springs = base::Json::object();
  for (const physics::SpringKind kind : {physics::SpringKind::surface, physics::SpringKind::surface_skeleton,
                                         physics::SpringKind::skeleton, physics::SpringKind::surface_shear})
    springs[physics::to_string(kind)] = r.model.count_springs(kind);

  base::Json summary = {{"type", pathology::to_string(r.type)},
                        {"seed", p.seed},
                        {"parameters", std::move(parameters)},
                        {"vertices", exported.vertex_count()},
                        {"triangles", exported.triangle_count()},
                        {"springs", std::move(springs)},
                        {"nodes", r.model.node_count()},
                        {"height_mm", mm(r.height_m)},
                        {"max_width_mm", mm(r.max_width_m)},
                        {"nominal_height_mm", mm(r.nominal_height_m)},
                        {"nominal_max_width_mm", mm(r.nominal_max_width_m)},
                        {"socket_semi_axes_mm", {mm(r.socket_semi_axis_x_m), mm(r.socket_semi_axis_y_m)}}};
  if (capped) summary["volume_ml"] = pathology::enclosed_volume_m3(exported) * 1e6;
  summary["generation_ms"] = ms;
  if (!out_path.empty()) summary["out"] = out_path;
  return base::json_text(summary);
}

int run_generate(const GenerateOptions& o) {
  auto params = pathology_params_from_flags(o.pathology);
  if (!params) return bad_input(params.error().message);
  if (o.out.empty() && !o.json && o.profile_png.empty())
    return bad_input("--out is required: a .ply, .obj, .off or .stl file (or give --json)");
  if (!o.out.empty()) {
    if (auto format = pathology::mesh_format_from_path(o.out); !format)
      return bad_input("--out '" + o.out + "': unsupported extension: must be .ply, .obj, .off or .stl");
    if (auto e = check_output_path("--out", o.out); !e.empty()) return bad_input(e);
  }
  if (!o.profile_png.empty()) {
    std::string ext = std::filesystem::path(o.profile_png).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (ext != ".png") return bad_input("--profile-png '" + o.profile_png + "': the file must end in .png");
    if (auto e = check_output_path("--profile-png", o.profile_png); !e.empty()) return bad_input(e);
  }
  const auto start = std::chrono::steady_clock::now();
  auto result = pathology::generate(*params);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  if (!result) return failure(result.error().message);
  const pathology::TriangleMesh exported = o.cap ? pathology::capped_surface(*result) : result->surface;
  base::OutputSet outputs;  // the mesh and the plot are published together
  if (!o.out.empty())
    if (auto s = pathology::write_mesh(outputs.stage(o.out), exported); !s) return failure(s.error().message);
  if (!o.profile_png.empty())
    if (auto e = write_profile_png(outputs.stage(o.profile_png).string(), *result); !e.empty())
      return failure("--profile-png '" + o.profile_png + "': cannot write the file");
  if (const auto error = outputs.commit()) return failure(*error);
  if (o.json) std::cout << json_summary(*result, exported, o.cap, ms, o.out) << std::endl;
  return kOk;
}

}  // namespace

void add_generate_command(CLI::App& root, Commands& commands) {
  auto* app = root.add_subcommand("generate", "Design a myoma or polyp (skeleton, NURBS profile, perturbation)");
  auto options = std::make_shared<GenerateOptions>();
  add_pathology_flags(*app, options->pathology);
  app->add_option("--out", options->out, "Mesh file .ply | .obj | .off | .stl, in mm, socket on z = 0, axis +z");
  app->add_flag("--cap", options->cap, "Close the socket with a flat disc (watertight; volume in --json)");
  app->add_flag("--json", options->json, "Print a JSON summary on stdout");
  app->add_option("--profile-png", options->profile_png, "Plot the undistorted and distorted profile (PNG)");
  commands.push_back({app, [options] { return run_generate(*options); }});
}

}  // namespace hysim::engine
