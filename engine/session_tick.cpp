#include "engine/session_tick.hpp"

namespace hysim::engine {

void run_tick(Simulation& sim, InputSource& input, TickHooks& hooks) {
  const std::uint64_t tick = sim.ticks();
  const TickInputs in = input.next(tick, sim.time_s());
  sim.tick(in);
  input.send_force(sim.device_force_n(), tick, sim.time_s());
  if (hooks.writer) {
    scenarios::TickRecord r;
    r.tick = tick;
    r.sample_count = 2;
    r.roles = {0, 1, 0, 0};
    r.samples[0] = in.endoscope;
    r.samples[1] = in.instrument;
    hooks.writer->push(r);
    if ((tick + 1) % kHashInterval == 0) hooks.writer->push(scenarios::StateHashRecord{tick, sim.state_hash()});
  }
  if (hooks.expected_hashes && !hooks.mismatch_tick) {
    const auto& e = *hooks.expected_hashes;
    while (hooks.next_expected < e.size() && e[hooks.next_expected].first < tick) ++hooks.next_expected;
    if (hooks.next_expected < e.size() && e[hooks.next_expected].first == tick) {
      const std::uint64_t h = sim.state_hash();
      if (h != e[hooks.next_expected].second) {
        hooks.mismatch_tick = tick;
        hooks.mismatch_recorded = e[hooks.next_expected].second;
        hooks.mismatch_replayed = h;
      } else {
        ++hooks.verified;
      }
      ++hooks.next_expected;
    }
  }
}

void print_timing(const TickStats& st, const TickCost& cost, std::ostream& out) {
  out << "hysim: real time: " << cost.ticks << " ticks, late fraction " << 100.0 * st.late_fraction() << " % ("
      << st.late_wakeups << " wake-ups a period or more late), " << st.dropped_ticks << " ticks dropped, lateness p99 "
      << st.lateness.percentile_ns(0.99) / 1000 << " us, max " << st.lateness.max_ns() / 1000 << " us; tick mean "
      << (cost.ticks ? cost.total_ns / static_cast<std::int64_t>(cost.ticks) / 1000 : 0) << " us, max "
      << cost.max_ns / 1000 << " us\n";
}

void print_sight(const SightWorker& worker, std::ostream& out) {
  if (worker.skipped() > 0)
    out << "hysim: visibility: " << worker.skipped() << " of " << worker.skipped() + worker.observed()
        << " passes skipped (the worker fell behind): cavity seen is not the replay's\n";
}

}  // namespace hysim::engine
