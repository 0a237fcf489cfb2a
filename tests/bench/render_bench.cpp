// Frame time of the endoscope view on this machine's GL (llvmpipe under Xvfb in CI): the default
// organ re-uploaded each frame (positions, recomputed normals), drawn and read back. Recorded, not judged.
#include <benchmark/benchmark.h>

#include <memory>

#include "engine/render_scene.hpp"
#include "pathology/uterus.hpp"
#include "render/renderer.hpp"

namespace {

using namespace hysim;

struct Fixture {
  engine::RenderScene scene;
  std::unique_ptr<render::Renderer> renderer;
  render::EndoscopeCamera camera;
  std::string error;
};

Fixture make_fixture(int width, int height) {
  Fixture f;
  auto organ = pathology::build_organ(pathology::OrganParams{});
  if (!organ) {
    f.error = organ.error().message;
    return f;
  }
  f.scene = engine::to_render_scene(organ.value());
  auto renderer = render::Renderer::create({.width = width, .height = height});
  if (!renderer) {
    f.error = renderer.error().message;
    return f;
  }
  f.renderer = std::move(renderer.value());
  const auto& axis = organ.value().axis;
  f.camera.axis = {static_cast<float>(axis.x()), static_cast<float>(axis.y()), static_cast<float>(axis.z())};
  f.camera.tip_m = 0.040f * f.camera.axis;
  f.camera.oblique_deg = 30.0f;
  return f;
}

// The HUD of a resection in progress: briefing, four status lines and a perforation banner with the
// view's red tint (the most the HUD draws).
render::Hud busy_hud() {
  render::Hud hud;
  hud.visible = true;
  hud.elapsed_s = 125.0f;
  hud.force_n = 2.8f;
  hud.pressure_pa = 11000.0f;
  hud.briefing = "Resect the polyp at the right cornu.\nKeep the fluid deficit below the warning level.";
  hud.status = {{"LOOP ELECTRODE  CUT", render::Tone::caution},
                {"EXT 12.3 mm  REMOVED 34.5 %  CHIPS 3", render::Tone::normal},
                {"glycine-1.5  DEFICIT 420 mL  (warn 750, stop 1000)", render::Tone::normal},
                {"BLEEDERS 2 open, 1 bleeding  VIEW 80 %", render::Tone::caution}};
  hud.alert = "PERFORATION at 01:05: the cut reached the serosa";
  hud.perforated = true;
  return hud;
}

// One full frame: upload (normals recomputed), draw with the instrument, with the Dear ImGui HUD
// (range 2 = 1) or without (0), read back. The HUD's share is the difference of the two.
void BM_FrameDefaultOrgan(benchmark::State& state) {
  Fixture f = make_fixture(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  if (!f.renderer) {
    state.SkipWithError(f.error.c_str());
    return;
  }
  const render::Hud hud = state.range(2) != 0 ? busy_hud() : render::Hud{};
  const render::Instrument tool{render::InstrumentKind::grasper, 0.010f, 25.0f};
  // One frame before timing: the HUD's ImGui context, fonts and shaders are made on first use.
  if (!f.renderer->upload(f.scene.view()) || !f.renderer->draw(f.camera, tool, hud)) {
    state.SkipWithError("render failed");
    return;
  }
  float roll = 0.0f;
  for (auto _ : state) {
    f.camera.lens_rotation_deg = roll += 1.0f;  // a moving scope, so nothing is cached between frames
    if (!f.renderer->upload(f.scene.view()) || !f.renderer->draw(f.camera, tool, hud)) {
      state.SkipWithError("render failed");
      return;
    }
    benchmark::DoNotOptimize(f.renderer->read_pixels());
  }
  state.counters["vertices"] = static_cast<double>(f.scene.tissue.size());
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_FrameDefaultOrgan)
    ->ArgNames({"w", "h", "hud"})
    ->Args({640, 480, 1})
    ->Args({1024, 768, 1})
    ->Args({1280, 1024, 0})
    ->Args({1280, 1024, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The HUD's layout alone at 1280x1024 (CPU: wrapping and boxes), without drawing.
void BM_HudLayout(benchmark::State& state) {
  Fixture f = make_fixture(1280, 1024);
  if (!f.renderer) {
    state.SkipWithError(f.error.c_str());
    return;
  }
  const render::Hud hud = busy_hud();
  for (auto _ : state) {
    const render::HudLayout layout = render::hud_layout(hud, 1280, 1024, 1.0f);
    benchmark::DoNotOptimize(layout.status_lines.data());
  }
}
BENCHMARK(BM_HudLayout)->Unit(benchmark::kMicrosecond);

// The CPU side of a frame alone: copying the snapshot and recomputing normals.
void BM_UploadDefaultOrgan(benchmark::State& state) {
  Fixture f = make_fixture(256, 256);
  if (!f.renderer) {
    state.SkipWithError(f.error.c_str());
    return;
  }
  for (auto _ : state)
    if (!f.renderer->upload(f.scene.view())) state.SkipWithError("upload failed");
  state.counters["vertices"] = static_cast<double>(f.scene.tissue.size());
}
BENCHMARK(BM_UploadDefaultOrgan)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
