#include "engine/tick_clock.hpp"

#include <gtest/gtest.h>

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

TEST(TickClock, RealSleepReachesDeadline) {
  const std::int64_t t0 = monotonic_ns();
  sleep_until_ns(t0 + 2 * kMs);
  EXPECT_GE(monotonic_ns(), t0 + 2 * kMs);
}

}  // namespace
}  // namespace hysim::engine
