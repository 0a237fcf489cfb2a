// Speed of the physics solver: spring evaluations on lattices of 10^3-10^6 springs (hysim's loop and
// the plain SoA double loop), and one tick of the stand-in scene with a myoma.
#include <benchmark/benchmark.h>

#include "physics/bench.hpp"
#include "physics/scene.hpp"
#include "physics/springs.hpp"
#include "physics/step.hpp"

namespace {

using namespace hysim::physics;

void BM_SpringsHysim(benchmark::State& st) {
  const Model m = make_speed_lattice(static_cast<std::size_t>(st.range(0)));
  State s = make_state(m);
  for (auto _ : st) {
    accumulate_spring_forces(m, s.x.data(), s.v.data(), s.f.data());
    benchmark::ClobberMemory();
  }
  st.counters["springs"] = static_cast<double>(m.spring_count());
  st.counters["evals_per_s"] =
      benchmark::Counter(static_cast<double>(m.spring_count()), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_SpringsHysim)->Arg(1000)->Arg(10000)->Arg(100000)->Arg(1000000);

void BM_SpringsBaselineSoa(benchmark::State& st) {
  const Model m = make_speed_lattice(static_cast<std::size_t>(st.range(0)));
  BaselineSoa base(m);
  for (auto _ : st) {
    base.accumulate();
    benchmark::ClobberMemory();
  }
  st.counters["evals_per_s"] =
      benchmark::Counter(static_cast<double>(m.spring_count()), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_SpringsBaselineSoa)->Arg(1000)->Arg(10000)->Arg(100000)->Arg(1000000);

void BM_SceneTickMyoma(benchmark::State& st) {
  CavityScene scene = make_cavity(CavitySpec{});
  const Model m = *scene.builder.build(default_scene_options());
  State s = make_state(m);
  s.cavity_pressure_pa = mmhg_to_pa(60.0);
  s.tool.active = true;
  s.tool.shape_count = 1;
  s.tool.shapes[0].radius_m = 1.5e-3;
  s.tool.device_position_m = scene.pathology_apex_m + 0.5e-3 * scene.pathology_normal;
  for (auto _ : st) step(m, s);
  st.counters["nodes"] = static_cast<double>(m.node_count());
  st.counters["springs"] = static_cast<double>(m.spring_count());
}
BENCHMARK(BM_SceneTickMyoma)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
