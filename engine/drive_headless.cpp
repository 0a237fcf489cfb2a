#include "engine/drive_headless.hpp"

#include <chrono>
#include <cmath>
#include <optional>
#include <string>
#include <thread>

#include "engine/interrupt.hpp"
#include "engine/tick_clock.hpp"
#include "engine/tick_protection.hpp"

namespace hysim::engine {

int drive_headless(Simulation& sim, InputSource& input, bool realtime, int tick_cpu, std::uint64_t ticks,
                   TickHooks& hooks, SightWorker& worker, std::ostream& out, std::ostream& err) {
  const auto period_ns = static_cast<std::int64_t>(std::llround(sim.options().tick_s * 1e9));
  std::optional<TickThreadProtection> guard;
  if (realtime) {
    guard.emplace(TickProtectionOptions{.cpu = tick_cpu});
    out << guard->summary() << "\n";
  }
  const auto t0 = std::chrono::steady_clock::now();
  TickClock clock(period_ns, 5, monotonic_ns());
  TickCost cost;
  std::string paused;
  for (std::uint64_t i = 0;
       i < ticks && !hooks.mismatch_tick && !interrupted() && !input.finished() && !sim.stopped();) {
    int due = 1;
    if (realtime) {
      sleep_until_ns(clock.next_deadline_ns());
      due = clock.due(monotonic_ns());
      if (due == 0) continue;
    }
    const std::string reason = input.pause_reason();
    if (!reason.empty()) {
      // A lost device pauses the session (forces are zeroed by the device layer).
      if (reason != paused) err << "hysim: paused: " << reason << "\n";
      paused = reason;
      if (!realtime) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      continue;
    }
    if (!paused.empty()) out << "hysim: resumed\n", paused.clear();
    for (int k = 0; k < due && i < ticks && !hooks.mismatch_tick && !sim.stopped();
         ++k, ++i) {  // catch-up after a late wake-up
      const std::int64_t t_start = realtime ? monotonic_ns() : 0;
      run_tick(sim, input, hooks);
      worker.after_tick(sim);
      if (realtime) cost.add(monotonic_ns() - t_start);
    }
  }
  guard.reset();
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  worker.finish();
  if (realtime) {
    print_timing(clock.stats(), cost, out);
  } else {
    out << "hysim: not paced (--realtime paces the ticks): " << (wall_s > 0 ? sim.time_s() / wall_s : 0.0)
        << "x real time, no lateness figures\n";
  }
  print_sight(worker, out);
  return 0;
}

}  // namespace hysim::engine
