// The per-tick work shared by every drive of a session (run and replay, headless and window):
// inputs -> tick -> force out -> record -> hash check; and the end lines a drive prints.
#pragma once

#include <algorithm>
#include <cstdint>
#include <optional>
#include <ostream>
#include <utility>
#include <vector>

#include "engine/input.hpp"
#include "engine/sight.hpp"
#include "engine/simulation.hpp"
#include "engine/tick_clock.hpp"
#include "scenarios/recording_writer.hpp"

namespace hysim::engine {

//! Ticks between state hashes in a recording.
inline constexpr std::uint64_t kHashInterval = 100;

//! What a tick does besides stepping: record its inputs (writer), check the state against a
//! recording's hashes (expected_hashes, ascending ticks); the first mismatch stops the drive.
struct TickHooks {
  scenarios::RecordingWriter* writer = nullptr;
  const std::vector<std::pair<std::uint64_t, std::uint64_t>>* expected_hashes = nullptr;  //!< (tick, hash)
  std::size_t next_expected = 0;
  std::uint64_t verified = 0;
  std::optional<std::uint64_t> mismatch_tick;
  std::uint64_t mismatch_recorded = 0, mismatch_replayed = 0;
};

//! One tick: the input's next sample, the step, the device force out, then the hooks.
void run_tick(Simulation& sim, InputSource& input, TickHooks& hooks);

//! What the ticks cost on the tick thread, their hand-offs included [ns].
struct TickCost {
  std::int64_t total_ns = 0, max_ns = 0;
  std::uint64_t ticks = 0;
  void add(std::int64_t ns) { total_ns += ns, max_ns = std::max(max_ns, ns), ++ticks; }
};

//! The end line of a paced loop: late fraction, dropped ticks, p99 and worst wake-up lateness, and
//! what the ticks themselves cost.
void print_timing(const TickStats& st, const TickCost& cost, std::ostream& out);

//! A line when the sight worker fell behind and skipped passes (the cavity seen is then not a replay's).
void print_sight(const SightWorker& worker, std::ostream& out);

}  // namespace hysim::engine
