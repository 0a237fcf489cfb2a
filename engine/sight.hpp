// What the scope has seen over a session, computed off the tick thread: the tick hands the
// simulated state at fixed ticks (every kSightEveryTicks) to a worker through a preallocated
// lock-free queue, and the worker runs the sight-line visibility pass on exactly those states, in
// order. So "cavity seen" and the targets' first-seen times are a function of the simulated state
// alone: the same headless, in real time, in a window and in a replay.
#pragma once

#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

#include "engine/simulation.hpp"
#include "engine/slot_queue.hpp"
#include "engine/visibility.hpp"

namespace hysim::engine {

inline constexpr std::uint64_t kSightEveryTicks = 50;  //!< ticks between visibility passes (20 Hz at 1 kHz)
//! The sight queue's memory: its slots are as many snapshots as fit (at least 32, at most 2048), so
//! a worker slowed down for a while (a loaded machine, a sanitizer build) catches up instead of a
//! paced tick skipping passes; 64 MiB holds about 20 s of a 14 000-vertex scene.
inline constexpr std::size_t kSightQueueBytes = std::size_t{64} << 20;

//! How many snapshots of `sim` kSightQueueBytes holds, in [32, 2048].
std::size_t sight_slots(const Simulation& sim);

//! The visibility map of the cavity and when each target was first seen.
class SightTracker {
 public:
  explicit SightTracker(const Simulation& sim);

  //! One visibility pass from the snapshot's scope pose over its deformed positions.
  void observe(const Snapshot& s, const SessionScene& scene);
  //! Folds what was seen into the metrics (at the end of the session).
  void apply(SessionMetrics& m) const;
  const VisibilityMap& map() const { return map_; }

 private:
  std::vector<double> positions_;
  std::vector<double> targets_seen_at_;
  VisibilityMap map_;
};

//! Runs a SightTracker on its own thread over the snapshots the tick offers.
class SightWorker {
 public:
  //! What offer() does when every slot is taken: wait for the worker (only where the tick is not
  //! real time), or skip the pass (counted; never blocks).
  enum class WhenFull { wait, skip };

  //! slots: snapshots the queue holds (32: 1.6 s of simulated time at 20 Hz). The worker keeps off
  //! avoid_cpu (the tick's core) when >= 0.
  SightWorker(SightTracker& tracker, const Simulation& sim, WhenFull when_full, int avoid_cpu = -1,
              std::size_t slots = 32);
  ~SightWorker();
  SightWorker(const SightWorker&) = delete;
  SightWorker& operator=(const SightWorker&) = delete;

  //! Tick thread, after each tick: queues the state when sim.ticks() is a multiple of
  //! kSightEveryTicks. No allocation, no lock.
  void after_tick(const Simulation& sim);
  //! Waits until every queued snapshot has been observed, then stops the worker (idempotent).
  void finish();
  //! Passes skipped because the queue was full (WhenFull::skip only); 0 means the figures are
  //! exactly those of a replay.
  std::uint64_t skipped() const { return skipped_.load(std::memory_order_relaxed); }
  std::uint64_t observed() const { return observed_.load(std::memory_order_relaxed); }

 private:
  void run(int avoid_cpu);

  SightTracker& tracker_;
  const SessionScene& scene_;
  WhenFull when_full_;
  SlotQueue<Snapshot> queue_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> skipped_{0}, observed_{0};
  std::thread thread_;
};

}  // namespace hysim::engine
