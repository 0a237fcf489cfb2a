// Session speed: headless simulation as a multiple of real time (target: >= 10x), and the
// lateness of the real-time tick against its absolute deadlines (target: p99 < 100 us).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "engine/input.hpp"
#include "engine/scene_setup.hpp"
#include "engine/tick_clock.hpp"
#include "scenarios/case.hpp"
#include "scenarios/resolve.hpp"

namespace {

using namespace hysim;

std::unique_ptr<engine::Simulation> load(const char* case_file, std::uint64_t seed, bool sleep) {
  const auto load = scenarios::load_case_file(std::string(HYSIM_SOURCE_DIR) + "/scenarios/cases/" + case_file);
  if (!load.ok()) return nullptr;
  engine::SimulationOptions options;
  options.physics_sleep = sleep;
  auto drawn = engine::draw_session_scene(*load.spec, seed, options);
  if (!drawn.setup.scene) return nullptr;
  return std::make_unique<engine::Simulation>(std::move(*drawn.setup.scene), options);
}

// Headless ticks of a fused scene driven by the 20 s tour: real-time factor = ticks * dt / wall. The
// tour does not touch the tissue, so once the distension settles the scene mostly sleeps; the
// "awake" runs keep it awake, as a session in constant contact would be.
void BM_HeadlessSession(benchmark::State& state, const char* case_file, bool sleep) {
  auto sim = load(case_file, 7, sleep);
  if (!sim) {
    state.SkipWithError("scene failed to load");
    return;
  }
  engine::TourInput tour(sim->scene(), sim->options().tick_s);
  double candidates = 0, sweeps = 0, pairs = 0;
  for (auto _ : state) {
    const auto in = tour.next(sim->ticks(), sim->time_s());
    sim->tick(in);
    candidates += static_cast<double>(sim->state().tool_candidate_count);
    sweeps += sim->state().proxy_sweeps;
    pairs += static_cast<double>(sim->state().pathology_pair_count);
  }
  state.counters["pathology_pairs"] = pairs / std::max<double>(1.0, static_cast<double>(state.iterations()));
  const double n = std::max<double>(1.0, static_cast<double>(state.iterations()));
  state.counters["tool_candidates"] = candidates / n;
  state.counters["proxy_sweeps"] = sweeps / n;
  state.counters["realtime_factor"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * sim->options().tick_s, benchmark::Counter::kIsRate);
  state.counters["nodes"] = static_cast<double>(sim->scene().model.node_count());
  state.counters["springs"] = static_cast<double>(sim->scene().model.spring_count());
  state.counters["repaired_slices"] = static_cast<double>(sim->state().pair_slice_updates) / n;
  state.counters["bvh_refits"] = static_cast<double>(sim->state().bvh_refits) / n;
  state.counters["asleep"] = static_cast<double>(sim->state().asleep_ticks) / n;
  state.counters["sleeps"] = static_cast<double>(sim->state().sleeps);
}
// Each case with sleep allowed (as sessions run) and kept awake, 20 s of the tour each.
const bool kHeadlessRegistered = [] {
  const struct {
    const char* name;
    const char* case_file;
    bool sleep;
  } runs[] = {{"BM_HeadlessSession/myoma", "myoma-figo1.toml", true},
              {"BM_HeadlessSession/polyp", "polyp-pedunculated-fundal.toml", true},
              {"BM_HeadlessSession/myoma_awake", "myoma-figo1.toml", false},
              {"BM_HeadlessSession/polyp_awake", "polyp-pedunculated-fundal.toml", false}};
  for (const auto& r : runs)
    benchmark::RegisterBenchmark(r.name, BM_HeadlessSession, r.case_file, r.sleep)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(20000);
  return true;
}();

// Wake-up lateness of a 1 kHz loop sleeping on absolute deadlines (no work): p50 and p99 [us].
void BM_TickJitter(benchmark::State& state) {
  engine::try_realtime_priority(80);
  std::vector<double> late_us;
  late_us.reserve(4000);
  for (auto _ : state) {
    engine::TickClock clock(1'000'000, 5, engine::monotonic_ns() + 1'000'000);
    late_us.clear();
    for (int i = 0; i < 2000; ++i) {
      const auto deadline = clock.next_deadline_ns();
      engine::sleep_until_ns(deadline);
      const auto now = engine::monotonic_ns();
      late_us.push_back(static_cast<double>(now - deadline) * 1e-3);
      clock.due(now);
    }
  }
  std::sort(late_us.begin(), late_us.end());
  state.counters["lateness_p50_us"] = late_us[late_us.size() / 2];
  state.counters["lateness_p99_us"] = late_us[late_us.size() * 99 / 100];
  state.counters["lateness_max_us"] = late_us.back();
}
BENCHMARK(BM_TickJitter)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
