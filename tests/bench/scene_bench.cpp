// Scene building by stage: organ, one pathology designed, fused and relaxed (target < 50 ms at the
// default resolution, release build), and the final verification on its own.
#include <benchmark/benchmark.h>

#include "pathology/mesh_check.hpp"
#include "pathology/scene.hpp"

namespace {

using namespace hysim::pathology;

void BM_Organ(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(build_organ(OrganParams{}));
}
BENCHMARK(BM_Organ)->Unit(benchmark::kMillisecond);

void BM_SceneOnePolyp(benchmark::State& state) {
  SceneRequest r;
  r.organ_params = OrganParams{};
  PathologyParams p;
  p.type = PathologyType::polyp;
  r.pathologies.push_back({with_defaults(p), Region::fundus});
  r.verify = false;
  for (auto _ : state) {
    auto s = build_scene(r);
    if (!s.scene) state.SkipWithError(s.error->message.c_str());
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_SceneOnePolyp)->Unit(benchmark::kMillisecond);

void BM_SceneOneMyoma(benchmark::State& state) {
  SceneRequest r;
  r.organ_params = OrganParams{};
  PathologyParams p;
  p.type = PathologyType::myoma;
  p.myoma.diameter_m = 0.010;
  r.pathologies.push_back({with_defaults(p), Region::anterior});
  r.verify = false;
  for (auto _ : state) {
    auto s = build_scene(r);
    if (!s.scene) state.SkipWithError(s.error->message.c_str());
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_SceneOneMyoma)->Unit(benchmark::kMillisecond);

void BM_Verify(benchmark::State& state) {
  SceneRequest r;
  r.organ_params = OrganParams{};
  r.verify = false;
  auto s = build_scene(r);
  for (auto _ : state) {
    benchmark::DoNotOptimize(check_mesh(s.scene->mesh));
    benchmark::DoNotOptimize(self_intersections(s.scene->mesh, 1));
  }
}
BENCHMARK(BM_Verify)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
