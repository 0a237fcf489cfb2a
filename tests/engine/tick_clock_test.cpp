#include "engine/tick_clock.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace hysim::engine {
namespace {

constexpr std::int64_t kMs = 1'000'000;

TEST(TickClock, OnTimeWakeupsRunOneTickEach) {
  TickClock clock(kMs, 5, 0);
  EXPECT_EQ(clock.due(-10), 0);  // early
  for (int i = 0; i < 1000; ++i) EXPECT_EQ(clock.due(i * kMs + 20'000), 1);
  EXPECT_EQ(clock.stats().ticks, 1000u);
  EXPECT_DOUBLE_EQ(clock.simulated_time_s(), 1.0);  // N ticks advance exactly N * dt
  EXPECT_EQ(clock.stats().late_wakeups, 0u);
  EXPECT_EQ(clock.stats().max_lateness_ns, 20'000);
  EXPECT_EQ(clock.next_deadline_ns(), 1000 * kMs);
}

TEST(TickClock, ShortStallIsCaughtUp) {
  TickClock clock(kMs, 5, 0);
  EXPECT_EQ(clock.due(0), 1);
  EXPECT_EQ(clock.due(3 * kMs + 1), 3);  // deadlines 1, 2, 3 ms passed
  EXPECT_EQ(clock.stats().dropped_ticks, 0u);
  EXPECT_EQ(clock.next_deadline_ns(), 4 * kMs);
}

TEST(TickClock, CatchUpCapHoldsUnderArtificialStall) {
  TickClock clock(kMs, 4, 0);
  EXPECT_EQ(clock.due(0), 1);
  // A 250 ms stall: 250 deadlines passed, only 4 run, the rest dropped, the schedule re-anchored.
  EXPECT_EQ(clock.due(250 * kMs + 500), 4);
  EXPECT_EQ(clock.stats().dropped_ticks, 246u);
  EXPECT_EQ(clock.stats().late_wakeups, 1u);
  EXPECT_EQ(clock.next_deadline_ns(), 251 * kMs);
  // Back on schedule: one tick per period again, no backlog carried.
  EXPECT_EQ(clock.due(251 * kMs), 1);
  EXPECT_EQ(clock.due(252 * kMs), 1);
  EXPECT_EQ(clock.stats().ticks, 7u);
}

TEST(LatenessHistogram, PercentilesOfOneToAHundredMicroseconds) {
  LatenessHistogram h;
  EXPECT_EQ(h.percentile_ns(0.5), 0);  // empty
  // 100 values in the middle of the 1 us bins 0.5 .. 99.5 us, added out of order.
  for (int k = 99; k >= 0; --k) h.add(k * 1'000 + 500);
  EXPECT_EQ(h.count(), 100u);
  // Nearest rank: p50 is the 50th value (49.5 us), reported as its bin's upper edge (50 us).
  EXPECT_EQ(h.percentile_ns(0.50), 50'000);
  EXPECT_EQ(h.percentile_ns(0.99), 99'000);
  EXPECT_EQ(h.percentile_ns(0.01), 1'000);
  // The top bin's upper edge (100 us) is capped at the largest value added.
  EXPECT_EQ(h.percentile_ns(1.0), 99'500);
  EXPECT_EQ(h.max_ns(), 99'500);
}

TEST(LatenessHistogram, CoarseBinsAndOverflowAndNegatives) {
  LatenessHistogram h;
  h.add(-5);           // early: counts as 0
  h.add(1'250'000);    // 1.25 ms: coarse bin [1.2, 1.3) ms
  h.add(250'000'000);  // 250 ms: beyond the bins
  EXPECT_EQ(h.percentile_ns(1.0 / 3.0), 1'000);
  EXPECT_EQ(h.percentile_ns(2.0 / 3.0), 1'300'000);
  EXPECT_EQ(h.percentile_ns(1.0), 250'000'000);  // the overflow bin reports the true maximum
}

TEST(LatenessHistogram, AgreesWithASortedListWithinOneBin) {
  // Independent check: nearest-rank percentiles of a sorted copy of the same random lateness.
  std::mt19937_64 rng(11);
  std::lognormal_distribution<double> dist(std::log(60'000.0), 1.2);  // median 60 us, tail to ms
  LatenessHistogram h;
  std::vector<std::int64_t> all;
  for (int i = 0; i < 20'000; ++i) {
    const auto v = static_cast<std::int64_t>(dist(rng));
    h.add(v);
    all.push_back(v);
  }
  std::sort(all.begin(), all.end());
  for (const double p : {0.5, 0.9, 0.99, 0.999}) {
    const auto rank = static_cast<std::size_t>(std::ceil(p * static_cast<double>(all.size()) - 1e-9));
    const std::int64_t exact = all[rank - 1];
    const std::int64_t width = exact < 1'000'000 ? LatenessHistogram::kFineNs : LatenessHistogram::kCoarseNs;
    EXPECT_GE(h.percentile_ns(p), exact) << p;
    EXPECT_LE(h.percentile_ns(p), exact + width) << p;
  }
  EXPECT_EQ(h.percentile_ns(1.0), all.back());
}

TEST(TickClock, LateFractionCountsWakeupsAPeriodBehind) {
  TickClock clock(kMs, 5, 0);
  for (int i = 0; i < 9; ++i) EXPECT_EQ(clock.due(i * kMs + 100'000), 1);  // 100 us late: on time
  EXPECT_EQ(clock.due(9 * kMs + 1'500'000), 2);                            // 1.5 ms late: a late wake-up
  EXPECT_EQ(clock.stats().lateness.count(), 10u);
  EXPECT_DOUBLE_EQ(clock.stats().late_fraction(), 0.1);
  EXPECT_EQ(clock.stats().lateness.percentile_ns(0.5), 101'000);
  EXPECT_EQ(clock.stats().lateness.max_ns(), 1'500'000);
}

TEST(TickClock, RealSleepReachesDeadline) {
  const std::int64_t t0 = monotonic_ns();
  sleep_until_ns(t0 + 2 * kMs);
  EXPECT_GE(monotonic_ns(), t0 + 2 * kMs);
}

}  // namespace
}  // namespace hysim::engine
