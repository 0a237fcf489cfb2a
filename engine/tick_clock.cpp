#include "engine/tick_clock.hpp"

#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <algorithm>
#include <cassert>
#include <cerrno>
#include <cmath>

namespace hysim::engine {

void LatenessHistogram::add(std::int64_t lateness_ns) {
  const std::int64_t v = std::max<std::int64_t>(lateness_ns, 0);
  std::size_t bin = 0;
  if (v < kFineBins * kFineNs)
    bin = static_cast<std::size_t>(v / kFineNs);
  else if (v < kFineBins * kFineNs + kCoarseBins * kCoarseNs)
    bin = static_cast<std::size_t>(kFineBins + (v - kFineBins * kFineNs) / kCoarseNs);
  else
    bin = kFineBins + kCoarseBins;
  ++bins_[bin];
  ++count_;
  max_ns_ = std::max(max_ns_, v);
}

std::int64_t LatenessHistogram::percentile_ns(double p) const {
  if (count_ == 0) return 0;
  // Nearest rank: the smallest value with at least ceil(p * n) values at or below it (the 1e-9
  // keeps 0.99 * 100 from rounding up to rank 100).
  const double wanted = std::ceil(std::clamp(p, 0.0, 1.0) * static_cast<double>(count_) - 1e-9);
  const std::uint64_t rank = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(wanted));
  std::uint64_t seen = 0;
  for (std::size_t b = 0; b < bins_.size(); ++b) {
    seen += bins_[b];
    if (seen < rank) continue;
    const auto i = static_cast<std::int64_t>(b);
    const std::int64_t upper =
        i < kFineBins ? (i + 1) * kFineNs : kFineBins * kFineNs + (i - kFineBins + 1) * kCoarseNs;
    return b + 1 == bins_.size() ? max_ns_ : std::min(upper, max_ns_);
  }
  return max_ns_;
}

TickClock::TickClock(std::int64_t period_ns, int max_catch_up, std::int64_t start_ns)
    : period_ns_(period_ns), max_catch_up_(max_catch_up), next_ns_(start_ns) {
  assert(period_ns > 0 && max_catch_up >= 1);
}

int TickClock::due(std::int64_t now_ns) {
  ++stats_.wakeups;
  if (now_ns < next_ns_) return 0;
  const std::int64_t lateness = now_ns - next_ns_;
  stats_.max_lateness_ns = std::max(stats_.max_lateness_ns, lateness);
  stats_.lateness.add(lateness);
  // Deadlines passed: the current one plus every full period since.
  const std::int64_t behind = lateness / period_ns_ + 1;
  if (behind > 1) ++stats_.late_wakeups;
  const int run = static_cast<int>(std::min<std::int64_t>(behind, max_catch_up_));
  if (behind > run) {
    // Drop what the cap refuses and re-anchor on the period grid after now.
    stats_.dropped_ticks += static_cast<std::uint64_t>(behind - run);
    next_ns_ += behind * period_ns_;
  } else {
    next_ns_ += run * period_ns_;
  }
  stats_.ticks += static_cast<std::uint64_t>(run);
  return run;
}

std::int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

void sleep_until_ns(std::int64_t t_ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t_ns / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(t_ns % 1'000'000'000);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

bool try_realtime_priority(int priority, int* error_code) {
  sched_param param{};
  param.sched_priority = priority;
  const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
  if (error_code) *error_code = rc;
  return rc == 0;
}

}  // namespace hysim::engine
