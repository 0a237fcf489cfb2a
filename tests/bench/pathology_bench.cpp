// Speed of the pathology module's building blocks.
#include <benchmark/benchmark.h>

#include "pathology/random.hpp"

static void BM_RngNext(benchmark::State& state) {
  hysim::pathology::Rng rng(1);
  for (auto _ : state) benchmark::DoNotOptimize(rng.next());
}
BENCHMARK(BM_RngNext);

static void BM_RngNormal(benchmark::State& state) {
  hysim::pathology::Rng rng(1);
  for (auto _ : state) benchmark::DoNotOptimize(rng.normal());
}
BENCHMARK(BM_RngNormal);

BENCHMARK_MAIN();
