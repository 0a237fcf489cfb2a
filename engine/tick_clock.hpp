// Fixed-timestep accounting for the haptic/physics loop: absolute deadlines, a cap on catch-up
// ticks per wake-up (no spiral of death), overruns and missed deadlines counted, never accumulated.
#pragma once

#include <array>
#include <cstdint>

namespace hysim::engine {

//! Wake-up lateness [ns] in fixed bins, sized at construction (adding never allocates): 1 us bins
//! below 1 ms, 100 us bins from 1 ms to 101 ms, one bin above. Percentiles are nearest-rank and
//! report the upper edge of the bin they fall in (never below the true value; at most one bin width
//! above it), capped at the largest value added.
class LatenessHistogram {
 public:
  static constexpr std::int64_t kFineNs = 1'000, kCoarseNs = 100'000;
  static constexpr int kFineBins = 1'000, kCoarseBins = 1'000;

  //! lateness [ns]; negative counts as 0.
  void add(std::int64_t lateness_ns);
  //! The p-quantile [ns], p in (0, 1]; 0 when empty.
  std::int64_t percentile_ns(double p) const;
  std::uint64_t count() const { return count_; }
  std::int64_t max_ns() const { return max_ns_; }

 private:
  std::array<std::uint64_t, kFineBins + kCoarseBins + 1> bins_{};
  std::uint64_t count_ = 0;
  std::int64_t max_ns_ = 0;
};

struct TickStats {
  std::uint64_t ticks = 0;           //!< ticks run so far
  std::uint64_t wakeups = 0;         //!< times the loop woke up
  std::uint64_t late_wakeups = 0;    //!< wake-ups after the next tick's deadline had passed
  std::uint64_t dropped_ticks = 0;   //!< ticks skipped because catch-up was capped
  std::int64_t max_lateness_ns = 0;  //!< worst wake-up lateness [ns]
  LatenessHistogram lateness;        //!< lateness of every wake-up that had a tick due

  //! late_wakeups / wakeups that had a tick due (0 when none).
  double late_fraction() const {
    return lateness.count() ? static_cast<double>(late_wakeups) / static_cast<double>(lateness.count()) : 0.0;
  }
};

//! Decides, at each wake-up, how many ticks to run. Pure accounting: the caller supplies the time,
//! so it is tested with a fake clock and the same code runs in real time.
class TickClock {
 public:
  //! period [ns] > 0; max_catch_up >= 1 ticks per wake-up; start [ns] = time of the first deadline.
  TickClock(std::int64_t period_ns, int max_catch_up, std::int64_t start_ns);

  //! At time now [ns]: the number of ticks due (0..max_catch_up). Deadlines further behind than the
  //! cap are dropped (counted) and the schedule re-anchored, so lateness never accumulates.
  int due(std::int64_t now_ns);
  //! After a pause (no ticks wanted meanwhile): the next deadline one period after now [ns], none of
  //! the paused time counted as dropped or late.
  void resume_at(std::int64_t now_ns) { next_ns_ = now_ns + period_ns_; }
  //! Absolute time [ns] of the next deadline, for clock_nanosleep(TIMER_ABSTIME).
  std::int64_t next_deadline_ns() const { return next_ns_; }
  //! Simulated time [s] after the ticks run so far: exactly ticks * period.
  double simulated_time_s() const { return static_cast<double>(stats_.ticks) * static_cast<double>(period_ns_) * 1e-9; }
  const TickStats& stats() const { return stats_; }
  std::int64_t period_ns() const { return period_ns_; }

 private:
  std::int64_t period_ns_;
  int max_catch_up_;
  std::int64_t next_ns_;
  TickStats stats_;
};

//! Monotonic time [ns].
std::int64_t monotonic_ns();
//! Sleeps until the absolute monotonic time t [ns] (clock_nanosleep, TIMER_ABSTIME; retries on EINTR).
void sleep_until_ns(std::int64_t t_ns);
//! Asks for SCHED_FIFO for the calling thread; false (and nothing changed) when not permitted, with
//! the reason (an errno value, EPERM when the privilege is missing) in *error_code if given.
bool try_realtime_priority(int priority, int* error_code = nullptr);

}  // namespace hysim::engine
