#include "engine/bench_realtime.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>
#include <thread>
#include <vector>

#include "base/json.hpp"
#include "engine/bench_cases.hpp"
#include "engine/cli_number.hpp"
#include "engine/input.hpp"
#include "engine/scene_setup.hpp"
#include "engine/simulation.hpp"
#include "engine/tick_protection.hpp"
#include "haptics/mock_device.hpp"
#include "scenarios/case.hpp"

namespace hysim::engine {

namespace {

constexpr std::int64_t kHandPeriodNs = 7'000'000;  // a new device sample every 7 ms (not a tick multiple)

// The mock driver, with the monotonic time of every force write (the I/O thread only).
class TimedMockDriver final : public haptics::Driver {
 public:
  explicit TimedMockDriver(std::shared_ptr<haptics::MockHardware> hw, std::vector<std::int64_t>& writes_ns)
      : inner_(std::move(hw)), writes_ns_(writes_ns) {}
  bool open(double now_s) override { return inner_.open(now_s); }
  haptics::PollStatus poll(haptics::DeviceSample& s, double now_s, int timeout_ms) override {
    return inner_.poll(s, now_s, timeout_ms);
  }
  bool actuated() const override { return inner_.actuated(); }
  bool write_force(const haptics::SafeOutput& output, double now_s) override {
    const bool ok = inner_.write_force(output, now_s);
    writes_ns_.push_back(monotonic_ns());
    return ok;
  }
  void close() override { inner_.close(); }

 private:
  haptics::MockDriver inner_;
  std::vector<std::int64_t>& writes_ns_;
};

Expected<SessionScene> myoma_scene(const SimulationOptions& sim) {
  auto load = scenarios::parse_case(kMyomaBenchCase, "bench case");
  if (!load.ok()) return fail(scenarios::format_all(load.diagnostics));
  auto session = scenarios::resolve(*load.spec, scenarios::choose_seed(*load.spec, std::nullopt));
  if (!session) return session.error();
  auto setup = build_session_scene(*session, sim);
  if (!setup.scene) return fail(setup.error->message);
  return std::move(*setup.scene);
}

std::string load_average() {
  std::ifstream f("/proc/loadavg");
  std::string one;
  f >> one;
  return one;
}

}  // namespace

Expected<RealtimeBenchResult> run_realtime_bench(const RealtimeBenchOptions& o) {
  const auto period_ns = static_cast<std::int64_t>(std::llround(o.tick_ms * 1e6));
  const auto run_ns = static_cast<std::int64_t>(std::llround(o.seconds * 1e9));

  // The device: mock hardware behind a polled device with its own I/O thread, as a session has it.
  haptics::DeviceSpec spec;
  spec.model_name = "mock haptic device";
  spec.max_force_n = 3.3;
  spec.sensed_dof = 6;
  spec.actuated_dof = 3;
  auto hw = std::make_shared<haptics::MockHardware>(true);
  std::vector<std::int64_t> writes_ns;
  writes_ns.reserve(static_cast<std::size_t>(4 * run_ns / 1'000'000 + 1000));
  haptics::DeviceInfo info;
  info.name = spec.model_name;
  info.backend = "mock";
  info.spec = spec;
  haptics::PolledDeviceConfig config;
  config.safety.max_force_n = spec.max_force_n;

  SimulationOptions sim_options;
  sim_options.tick_s = o.tick_ms * 1e-3;
  sim_options.scope_absolute = true;
  sim_options.haptic.max_force_n = spec.max_force_n;
  sim_options.physics_sleep = false;  // the awake tick: the costlier one
  auto scene = myoma_scene(sim_options);
  if (!scene) return scene.error();
  Simulation sim(std::move(*scene), sim_options);

  RealtimeBenchResult result;
  // Every thread from here on but the tick keeps off the tick's core.
  const KeepOffCpu off_tick_core(choose_tick_cpu());
  result.tick_cpu = off_tick_core.cpu();
  DeviceInput input(
      std::make_unique<haptics::PolledDevice>(info, std::make_unique<TimedMockDriver>(hw, writes_ns), config),
      std::make_unique<haptics::NullDevice>());
  input.endoscope().start();

  // Sample tags: sample j carries j in buttons bits 8 and up (bits 0-1 are the valves, left 0).
  const std::size_t max_tags = static_cast<std::size_t>(run_ns / kHandPeriodNs + 4);
  std::vector<std::int64_t> set_ns(max_tags, -1), consumed_ns(max_tags, -1);
  std::atomic<bool> started{false};
  const std::int64_t start_ns = monotonic_ns() + 200'000'000;  // both loops start together
  const std::int64_t end_ns = start_ns + run_ns;
  std::atomic<bool> tick_realtime{false};

  std::thread tick_thread([&] {
    TickThreadProtection guard(TickProtectionOptions{.cpu = result.tick_cpu});
    result.protection = guard.summary();
    result.realtime_scheduling = guard.realtime();
    result.memory_locked = guard.memory_locked();
    tick_realtime.store(guard.realtime());
    started.store(true, std::memory_order_release);
    TickClock clock(period_ns, 5, start_ns);
    std::uint64_t last_tag = 0;
    double compute_ns = 0.0, compute_max_ns = 0.0;
    while (clock.next_deadline_ns() < end_ns) {
      sleep_until_ns(clock.next_deadline_ns());
      const int due = clock.due(monotonic_ns());
      for (int k = 0; k < due; ++k) {
        const std::int64_t t0 = monotonic_ns();
        const TickInputs in = input.next(sim.ticks(), sim.time_s());
        sim.tick(in);
        input.send_force(sim.device_force_n(), sim.ticks(), sim.time_s());
        const std::int64_t t1 = monotonic_ns();
        const std::uint64_t tag = in.endoscope.buttons >> 8;
        if (tag > last_tag && tag < max_tags) consumed_ns[tag] = t1, last_tag = tag;
        compute_ns += static_cast<double>(t1 - t0);
        compute_max_ns = std::max(compute_max_ns, static_cast<double>(t1 - t0));
      }
    }
    result.tick = clock.stats();
    result.tick_mean_us = result.tick.ticks ? compute_ns / static_cast<double>(result.tick.ticks) / 1e3 : 0.0;
    result.tick_max_us = compute_max_ns / 1e3;
  });
  while (!started.load(std::memory_order_acquire)) std::this_thread::yield();

  // The bare timer beside it: the same accounting, nothing done per wake-up, the tick's scheduling.
  std::thread baseline_thread([&] {
    TickThreadProtection guard(
        TickProtectionOptions{.priority = tick_realtime.load() ? kTickPriority : 0, .cpu = -1, .lock_memory = false});
    TickClock clock(period_ns, 5, start_ns);
    while (clock.next_deadline_ns() < end_ns) {
      sleep_until_ns(clock.next_deadline_ns());
      clock.due(monotonic_ns());
    }
    result.baseline = clock.stats();
  });

  // The hand: a new sample on the hardware every 7 ms, each tagged, its time taken as it is set.
  std::thread hand_thread([&] {
    haptics::DeviceSample s;
    for (std::uint64_t tag = 1; tag < max_tags; ++tag) {
      const std::int64_t at = start_ns + static_cast<std::int64_t>(tag) * kHandPeriodNs;
      if (at >= end_ns - 50'000'000) break;  // leave the last samples time to come back as force
      sleep_until_ns(at);
      s.buttons = static_cast<std::uint32_t>(tag << 8);
      set_ns[tag] = monotonic_ns();
      hw->set_sample(s);
    }
  });
  tick_thread.join();
  baseline_thread.join();
  hand_thread.join();
  input.endoscope().stop();  // joins the I/O thread: writes_ns is complete

  std::vector<double> latency_ticks;
  for (std::size_t j = 1; j < max_tags; ++j) {
    if (set_ns[j] < 0 || consumed_ns[j] < 0) continue;
    // The first write after the tick that consumed sample j had commanded its force.
    const auto w = std::lower_bound(writes_ns.begin(), writes_ns.end(), consumed_ns[j]);
    if (w == writes_ns.end()) continue;
    latency_ticks.push_back(static_cast<double>(*w - set_ns[j]) / static_cast<double>(period_ns));
  }
  std::sort(latency_ticks.begin(), latency_ticks.end());
  result.device_samples = latency_ticks.size();
  if (!latency_ticks.empty()) {
    result.device_to_force_median_ticks = latency_ticks[(latency_ticks.size() - 1) / 2];
    result.device_to_force_max_ticks = latency_ticks.back();
  }
  result.blowups = sim.state().blowups;
  return result;
}

namespace {

int run_command(const RealtimeBenchOptions& o, bool json) {
  auto r = run_realtime_bench(o);
  if (!r) {
    std::cerr << "hysim bench realtime: " << r.error().message << "\n";
    return kFailure;
  }
  const auto us = [](std::int64_t ns) { return static_cast<double>(ns) / 1e3; };
  const TickStats& t = r->tick;
  const TickStats& b = r->baseline;
  if (json) {
    base::Json j;
    j["seconds"] = o.seconds;
    j["tick_ms"] = o.tick_ms;
    j["ticks"] = t.ticks;
    j["wakeups"] = t.lateness.count();
    j["late_fraction"] = t.late_fraction();
    j["late_wakeups"] = t.late_wakeups;
    j["dropped_ticks"] = t.dropped_ticks;
    j["lateness_p50_us"] = us(t.lateness.percentile_ns(0.5));
    j["lateness_p99_us"] = us(t.lateness.percentile_ns(0.99));
    j["lateness_max_us"] = us(t.lateness.max_ns());
    j["tick_compute_mean_us"] = r->tick_mean_us;
    j["tick_compute_max_us"] = r->tick_max_us;
    j["baseline_wakeups"] = b.lateness.count();
    j["baseline_late_fraction"] = b.late_fraction();
    j["baseline_dropped_ticks"] = b.dropped_ticks;
    j["baseline_lateness_p50_us"] = us(b.lateness.percentile_ns(0.5));
    j["baseline_lateness_p99_us"] = us(b.lateness.percentile_ns(0.99));
    j["baseline_lateness_max_us"] = us(b.lateness.max_ns());
    j["baseline"] =
        "bare clock_nanosleep(TIMER_ABSTIME) loop, concurrent with the tick, off its core, "
        "same scheduling policy";
    j["device_samples"] = r->device_samples;
    j["device_to_force_ticks"] = r->device_to_force_median_ticks;
    j["device_to_force_max_ticks"] = r->device_to_force_max_ticks;
    j["device_path"] =
        "mock hardware sample -> device I/O thread -> tick -> force command -> device I/O "
        "thread -> hardware write; median over samples set every 7 ms";
    j["tick_cpu"] = r->tick_cpu;
    j["realtime_scheduling"] = r->realtime_scheduling;
    j["memory_locked"] = r->memory_locked;
    j["protection"] = r->protection;
    j["physics_restores"] = r->blowups;
    j["scene"] = "fused session scene: default organ, seed 2, FIGO 1 myoma 8 mm posterior, kept awake";
    const std::string load = load_average();
    char* end = nullptr;
    const double load_1min = std::strtod(load.c_str(), &end);
    j["load_average_1min"] = load.empty() || *end != '\0' ? base::Json(nullptr) : base::Json(load_1min);
    std::cout << base::json_text(j) << "\n";
  } else {
    std::cout << r->protection << "\n"
              << "tick: " << t.ticks << " ticks, late fraction " << 100.0 * t.late_fraction() << " %, "
              << t.dropped_ticks << " dropped, lateness p99 " << us(t.lateness.percentile_ns(0.99)) << " us, max "
              << us(t.lateness.max_ns()) << " us\n"
              << "bare timer beside it: late fraction " << 100.0 * b.late_fraction() << " %, lateness p99 "
              << us(b.lateness.percentile_ns(0.99)) << " us, max " << us(b.lateness.max_ns()) << " us\n"
              << "device to force: " << r->device_to_force_median_ticks << " ticks (median of " << r->device_samples
              << "), max " << r->device_to_force_max_ticks << "\n(--json for every figure)\n";
  }
  return r->blowups == 0 ? kOk : kFailure;
}

}  // namespace

void add_bench_realtime_command(CLI::App& bench, Commands& commands) {
  auto* app = bench.add_subcommand(
      "realtime", "The session tick at 1 kHz beside a bare timer loop: lateness, drops, device-to-force latency");
  auto opt = std::make_shared<RealtimeBenchOptions>();
  auto json = std::make_shared<bool>(false);
  app->add_flag("--json", *json, "Print one JSON object");
  app->add_option("--seconds", opt->seconds, "Wall time to run [s]")->transform(real_in(0.2, 600.0, "s"));
  app->add_option("--tick-ms", opt->tick_ms, "Tick [ms]")->transform(real_in(0.25, 2.0, "ms"));
  commands.push_back({app, [opt, json] { return run_command(*opt, *json); }});
}

}  // namespace hysim::engine
