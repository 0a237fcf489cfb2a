// Speed of the physics solver: spring evaluations on lattices of 10^3-10^6 springs (hysim's loop and
// the plain SoA double loop), one tick of the stand-in scene with a myoma, and one tick of the fused
// session scenes `hysim bench physics` times (the tool pressing the pathology's tip).
#include <benchmark/benchmark.h>

#include <numbers>

#include "engine/bench_cases.hpp"
#include "engine/scene_setup.hpp"
#include "physics/bench.hpp"
#include "physics/springs.hpp"
#include "physics/step.hpp"
#include "physics/support/cavity.hpp"
#include "scenarios/case.hpp"
#include "scenarios/resolve.hpp"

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

// The fused session scene of a bench case, stepped as `hysim bench physics` steps it.
void fused_tick(benchmark::State& st, const char* text) {
  auto load = hysim::scenarios::parse_case(text, "bench case");
  auto session = hysim::scenarios::resolve(*load.spec, hysim::scenarios::choose_seed(*load.spec, std::nullopt));
  auto setup = hysim::engine::build_session_scene(*session, hysim::engine::SimulationOptions{});
  if (!setup.scene) {
    st.SkipWithError(setup.error->message.c_str());
    return;
  }
  const Model& m = setup.scene->model;
  const auto& target = setup.scene->targets.back();
  State s = make_state(m);
  s.cavity_pressure_pa = mmhg_to_pa(60.0);
  s.tool.active = true;
  s.tool.shape_count = 2;
  const Vec3 n = target.outward.normalized();
  s.tool.shapes[0] = {.a_m = Vec3::Zero(), .b_m = Vec3::Zero(), .radius_m = 1.5e-3};
  s.tool.shapes[1] = {.a_m = Vec3(0, 0, 4e-3), .b_m = Vec3(0, 0, 30e-3), .radius_m = 1.0e-3};
  s.tool.device_rotation = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), n).toRotationMatrix();
  std::size_t tick = 0;
  double candidates = 0, sweeps = 0, contacts = 0, in_pathology = 0;
  for (auto _ : st) {
    const double press = 1.25e-3 * (1.0 - std::cos(2.0 * std::numbers::pi * static_cast<double>(tick++) * 1e-3));
    s.tool.device_position_m = target.position_m + (2.0e-3 - press) * n;
    step(m, s, m.options.tick_s);
    candidates += static_cast<double>(s.tool_candidate_count);
    sweeps += s.proxy_sweeps;
    contacts += static_cast<double>(s.tool_contact_count);
    for (std::size_t i = 0; i < s.tool_candidate_count; ++i)
      in_pathology += m.triangle_group[s.scratch.candidates[i]] != 0;
  }
  st.counters["cand_pathology"] = in_pathology / std::max<double>(1.0, static_cast<double>(tick));
  const double ticks = std::max<double>(1.0, static_cast<double>(tick));
  st.counters["candidates"] = candidates / ticks;
  st.counters["sweeps"] = sweeps / ticks;
  st.counters["contacts"] = contacts / ticks;
  st.counters["nodes"] = static_cast<double>(m.node_count());
  st.counters["blowups"] = static_cast<double>(s.blowups);
}
BENCHMARK_CAPTURE(fused_tick, myoma, hysim::engine::kMyomaBenchCase)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(fused_tick, polyp, hysim::engine::kPolypBenchCase)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
