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

// One full frame: upload (normals recomputed), draw with instrument and overlay, read back.
void BM_FrameDefaultOrgan(benchmark::State& state) {
  Fixture f = make_fixture(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  if (!f.renderer) {
    state.SkipWithError(f.error.c_str());
    return;
  }
  render::Overlay overlay;
  overlay.visible = true;
  overlay.briefing = "Inspect both ostia";
  const render::Instrument tool{render::InstrumentKind::grasper, 0.010f, 25.0f};
  float roll = 0.0f;
  for (auto _ : state) {
    f.camera.lens_rotation_deg = roll += 1.0f;  // a moving scope, so nothing is cached between frames
    if (!f.renderer->upload(f.scene.view()) || !f.renderer->draw(f.camera, tool, overlay)) {
      state.SkipWithError("render failed");
      return;
    }
    benchmark::DoNotOptimize(f.renderer->read_pixels());
  }
  state.counters["vertices"] = static_cast<double>(f.scene.tissue.size());
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_FrameDefaultOrgan)->Args({640, 480})->Args({1024, 768})->Unit(benchmark::kMillisecond)->UseRealTime();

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
