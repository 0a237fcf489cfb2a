// Speed of the pathology module's building blocks.
#include <benchmark/benchmark.h>

#include "base/random.hpp"
#include "pathology/designer.hpp"

static void BM_RngNext(benchmark::State& state) {
  hysim::base::Rng rng(1);
  for (auto _ : state) benchmark::DoNotOptimize(rng.next());
}
BENCHMARK(BM_RngNext);

static void BM_RngNormal(benchmark::State& state) {
  hysim::base::Rng rng(1);
  for (auto _ : state) benchmark::DoNotOptimize(rng.normal());
}
BENCHMARK(BM_RngNormal);

// Whole designer (profile, grid, perturbation, springs, model) at rings x points; a new seed per run.
static void BM_Generate(benchmark::State& state, hysim::pathology::PathologyType type) {
  hysim::pathology::PathologyParams params;
  params.type = type;
  params.rings = static_cast<std::uint32_t>(state.range(0));
  params.points = static_cast<std::uint32_t>(state.range(1));
  std::uint64_t seed = 1;
  for (auto _ : state) {
    params.seed = seed++;
    auto result = hysim::pathology::generate(params);
    if (!result) state.SkipWithError(result.error().message.c_str());
    benchmark::DoNotOptimize(result);
  }
  state.counters["vertices"] = static_cast<double>(params.rings * params.points + 1);
}
BENCHMARK_CAPTURE(BM_Generate, myoma, hysim::pathology::PathologyType::myoma)
    ->Args({48, 32})
    ->Args({192, 128})
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Generate, polyp, hysim::pathology::PathologyType::polyp)
    ->Args({48, 32})
    ->Args({192, 128})
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
