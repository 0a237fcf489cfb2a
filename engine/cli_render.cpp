// `hysim render`: one endoscope (or outside) view of a scene file or the default organ, as a PNG.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>

#include "base/output_files.hpp"
#include "engine/cli_number.hpp"
#include "engine/commands.hpp"
#include "engine/render_scene.hpp"
#include "pathology/mesh_io.hpp"
#include "pathology/uterus.hpp"
#include "render/renderer.hpp"

namespace hysim::engine {
namespace {

struct RenderFlags {
  std::string scene, tip_mm, dir, look_at_mm, up = "0,1,0", out, instrument = "none", view = "endoscope", briefing;
  bool default_organ = false, petechiae = false, overlay = false;
  float lens_rotation_deg = 0.0f, oblique_deg = 0.0f, fov_deg = 100.0f, distortion = 0.4f;
  float extension_mm = 10.0f, jaw_opening_deg = 25.0f, elapsed_s = 0.0f, force_n = 0.0f, pressure_mmhg = 0.0f;
  int width = 640, height = 480;
};

// "x,y,z" -> vector; the error names the flag.
std::optional<glm::vec3> parse_vec3(const std::string& text, const char* flag, std::string& error) {
  std::istringstream in(text);
  glm::vec3 v;
  char c1 = 0, c2 = 0;
  if (in >> v.x >> c1 >> v.y >> c2 >> v.z && c1 == ',' && c2 == ',' && (in >> std::ws).eof() && std::isfinite(v.x) &&
      std::isfinite(v.y) && std::isfinite(v.z))
    return v;
  error = std::string(flag) + " '" + text + "': expected three finite numbers X,Y,Z";
  return std::nullopt;
}

int fail_input(const std::string& message) {
  std::cerr << "hysim render: " << message << "\n";
  return kBadInput;
}

int run_render(const RenderFlags& f) {
  const std::filesystem::path inputs[] = {f.scene};
  if (const auto problem = base::output_problem(f.out, inputs)) return fail_input("--out '" + f.out + "' " + *problem);
  // The scene: an organ (with ostia and a known axis) when the file is one, else a plain mesh.
  RenderScene scene;
  std::optional<pathology::Organ> organ;
  if (f.default_organ) {
    auto built = pathology::build_organ(pathology::OrganParams{});
    if (!built) return fail_input(built.error().message);
    organ = std::move(built.value());
  } else {
    auto loaded = pathology::load_organ(f.scene);
    if (loaded) {
      organ = std::move(loaded.value());
    } else {
      auto mesh = pathology::read_mesh(f.scene);
      if (!mesh) return fail_input(mesh.error().message);
      scene = to_render_scene(mesh.value());
    }
  }
  if (organ) scene = to_render_scene(*organ);
  if (scene.indices.empty()) return fail_input(f.scene + ": mesh has no triangles");

  // The pose, mm on the command line; defaults: a quarter into the cavity looking at the fundus.
  render::EndoscopeCamera camera;
  std::string error;
  glm::vec3 lo(scene.positions_m[0], scene.positions_m[1], scene.positions_m[2]), hi = lo;
  for (std::size_t i = 0; i < scene.positions_m.size(); i += 3) {
    const glm::vec3 p(scene.positions_m[i], scene.positions_m[i + 1], scene.positions_m[i + 2]);
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  if (organ) {
    const glm::vec3 axis(static_cast<float>(organ->axis.x()), static_cast<float>(organ->axis.y()),
                         static_cast<float>(organ->axis.z()));
    const auto& p = organ->params;
    camera.tip_m = axis * static_cast<float>(p.cervical_canal_length_m + 0.25 * p.cavity_length_m);
    camera.axis = axis;
  } else {
    camera.tip_m = 0.5f * (lo + hi);
    camera.axis = {0.0f, 0.0f, 1.0f};
  }
  if (!f.tip_mm.empty()) {
    const auto tip = parse_vec3(f.tip_mm, "--tip", error);
    if (!tip) return fail_input(error);
    camera.tip_m = 0.001f * *tip;
  }
  if (!f.dir.empty()) {
    const auto dir = parse_vec3(f.dir, "--dir", error);
    if (!dir) return fail_input(error);
    camera.axis = *dir;
  }
  if (!f.look_at_mm.empty()) {
    const auto at = parse_vec3(f.look_at_mm, "--look-at", error);
    if (!at) return fail_input(error);
    camera.axis = 0.001f * *at - camera.tip_m;
  }
  const auto up = parse_vec3(f.up, "--up", error);
  if (!up) return fail_input(error);
  camera.up = *up;
  camera.lens_rotation_deg = f.lens_rotation_deg;
  camera.oblique_deg = f.oblique_deg;
  camera.fov_deg = f.fov_deg;
  camera.distortion = f.distortion;
  camera.far_m = std::max(0.25f, 2.0f * glm::length(hi - lo));
  if (const std::string problem = render::check_camera(camera); !problem.empty())
    return fail_input(problem + " (check --tip/--dir/--look-at/--up)");

  render::Instrument instrument;
  instrument.kind = f.instrument == "grasper" ? render::InstrumentKind::grasper
                    : f.instrument == "loop"  ? render::InstrumentKind::loop
                                              : render::InstrumentKind::none;
  instrument.extension_m = 0.001f * f.extension_mm;
  instrument.jaw_opening_deg = f.jaw_opening_deg;
  render::Hud overlay;  // the HUD (--overlay)
  overlay.visible = f.overlay;
  overlay.elapsed_s = f.elapsed_s;
  overlay.force_n = f.force_n;
  overlay.pressure_pa = f.pressure_mmhg * 133.322f;
  overlay.briefing = f.briefing;
  for (std::size_t at = overlay.briefing.find("\\n"); at != std::string::npos; at = overlay.briefing.find("\\n", at))
    overlay.briefing.replace(at, 2, "\n");

  // GL from here: no context is a runtime failure (exit 1), not bad input.
  render::RendererOptions options;
  options.width = f.width;
  options.height = f.height;
  auto renderer = render::Renderer::create(options);
  if (!renderer) {
    std::cerr << "hysim render: " << renderer.error().message << "\n";
    return kFailure;
  }
  render::Renderer& r = *renderer.value();
  r.style().polyp_petechiae = f.petechiae;
  r.set_view_mode(f.view == "outside" ? render::ViewMode::outside : render::ViewMode::endoscope);
  if (auto status = r.upload(scene.view()); !status) return fail_input(f.scene + ": " + status.error().message);
  if (auto status = r.draw(camera, instrument, overlay); !status) {
    std::cerr << "hysim render: " << status.error().message << "\n";
    return kFailure;
  }
  base::OutputSet png;
  if (auto status = render::save_png(r.read_pixels(), png.stage(f.out).string()); !status) {
    std::cerr << "hysim render: " << status.error().message << "\n";
    return kFailure;
  }
  if (const auto moved = png.commit()) {
    std::cerr << "hysim render: " << *moved << "\n";
    return kFailure;
  }
  std::cout << "wrote " << f.out << " (" << f.width << "x" << f.height << ", " << r.gl_description() << ")\n";
  return kOk;
}

}  // namespace

void add_render_command(CLI::App& root, Commands& commands) {
  auto* app = root.add_subcommand("render", "Render the endoscope view of a scene to a PNG (offscreen GL)");
  auto flags = std::make_shared<RenderFlags>();
  auto* scene = app->add_option("--scene", flags->scene, "Scene mesh (.ply/.obj/.off/.stl, mm, PLY tissue labels)");
  auto* organ =
      app->add_flag("--default-organ", flags->default_organ, "Render the parametric organ at default parameters");
  scene->excludes(organ);
  app->add_option("--out", flags->out, "Output PNG file")->required();
  app->add_option("--tip", flags->tip_mm, "Scope tip X,Y,Z [mm] (default: a quarter into the cavity on its axis)");
  auto* dir = app->add_option("--dir", flags->dir, "Scope shaft direction X,Y,Z (default: the organ axis, or +z)");
  auto* look = app->add_option("--look-at", flags->look_at_mm, "Point the shaft at X,Y,Z [mm]");
  dir->excludes(look);
  app->add_option("--up", flags->up, "Scope up at zero lens rotation, X,Y,Z (light post opposite)")
      ->capture_default_str();
  app->add_option("--lens-rotation", flags->lens_rotation_deg, "Lens rotation about the shaft [deg]")
      ->transform(real_in(-360.0, 360.0, "deg"))
      ->capture_default_str();
  app->add_option("--oblique", flags->oblique_deg, "Oblique angle of the lens [deg]: 0, 12 or 30")
      ->transform(real_of({0.0, 12.0, 30.0}, "deg"))
      ->capture_default_str();
  app->add_option("--fov", flags->fov_deg, "Field of view across the round image [deg]")
      ->transform(real_in(40.0, 120.0, "deg"))
      ->capture_default_str();
  app->add_option("--distortion", flags->distortion, "Lens kappa: 1 rectilinear, 0.5 stereographic, ->0 equidistant")
      ->transform(real_in(0.001, 1.0))
      ->capture_default_str();
  app->add_option("--width", flags->width, "Image width [px]")->transform(integer_in(64, 4096))->capture_default_str();
  app->add_option("--height", flags->height, "Image height [px]")
      ->transform(integer_in(64, 4096))
      ->capture_default_str();
  app->add_option("--instrument", flags->instrument, "Instrument in the working channel")
      ->check(CLI::IsMember({"none", "grasper", "loop"}))
      ->capture_default_str();
  app->add_option("--instrument-extension", flags->extension_mm, "Instrument tip ahead of the lens [mm]")
      ->transform(real_in(0.0, 40.0, "mm"))
      ->capture_default_str();
  app->add_option("--jaw-opening", flags->jaw_opening_deg, "Grasper jaw opening [deg]")
      ->transform(real_in(0.0, 60.0, "deg"))
      ->capture_default_str();
  app->add_flag("--petechiae", flags->petechiae, "Hemorrhagic spots on polyps");
  app->add_option("--view", flags->view, "endoscope, or the instructor's outside view")
      ->check(CLI::IsMember({"endoscope", "outside"}))
      ->capture_default_str();
  app->add_flag("--overlay", flags->overlay, "Draw the overlay (time, force, pressure, briefing)");
  app->add_option("--elapsed", flags->elapsed_s, "Overlay: elapsed time [s]")->transform(real_in(0.0, 1e6, "s"));
  app->add_option("--force", flags->force_n, "Overlay: instrument force [N]")->transform(real_in(0.0, 100.0, "N"));
  app->add_option("--pressure", flags->pressure_mmhg, "Overlay: distension pressure [mmHg]")
      ->transform(real_in(0.0, 300.0, "mmHg"));
  app->add_option("--briefing", flags->briefing, "Overlay: task briefing ('\\n' separates lines)");
  commands.push_back({app, [flags] {
                        if (flags->scene.empty() && !flags->default_organ)
                          return fail_input("give --scene FILE or --default-organ");
                        return run_render(*flags);
                      }});
}

}  // namespace hysim::engine
