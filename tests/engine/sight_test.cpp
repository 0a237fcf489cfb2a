// The visibility pass off the tick: the worker observes exactly the states the tick hands it, so
// what it finds is bit for bit what the same passes on the tick thread find; its queue neither
// loses nor reorders slots and refuses a claim when full.
#include "engine/sight.hpp"

#include <gtest/gtest.h>

#include <thread>

#include "engine/bench_cases.hpp"
#include "engine/input.hpp"
#include "engine/scene_setup.hpp"
#include "engine/slot_queue.hpp"
#include "scenarios/case.hpp"

namespace hysim::engine {
namespace {

SessionScene myoma_scene() {
  auto load = scenarios::parse_case(kMyomaBenchCase, "bench.toml");
  EXPECT_TRUE(load.ok());
  auto session = scenarios::resolve(*load.spec, 2);
  EXPECT_TRUE(session) << session.error().message;
  auto setup = build_session_scene(*session, SimulationOptions{});
  EXPECT_TRUE(setup.scene) << (setup.error ? setup.error->message : "");
  return std::move(*setup.scene);
}

TEST(SlotQueue, FifoAndFullAndEmpty) {
  SlotQueue<std::vector<int>> q(std::vector<int>(3, 0), 2);
  EXPECT_EQ(q.front(), nullptr);
  for (int v : {1, 2}) {
    auto* slot = q.claim();
    ASSERT_NE(slot, nullptr);
    EXPECT_EQ(slot->size(), 3u);  // a copy of the prototype: nothing to allocate
    (*slot)[0] = v;
    q.commit();
  }
  EXPECT_EQ(q.claim(), nullptr);  // full
  ASSERT_NE(q.front(), nullptr);
  EXPECT_EQ((*q.front())[0], 1);
  q.release();
  ASSERT_NE(q.claim(), nullptr);  // a slot came back
  EXPECT_EQ((*q.front())[0], 2);
  q.release();
  EXPECT_EQ(q.front(), nullptr);
}

TEST(SlotQueue, AcrossThreadsEveryItemArrivesInOrder) {
  SlotQueue<std::vector<int>> q(std::vector<int>(64, 0), 4);
  constexpr int kItems = 20000;
  std::thread producer([&] {
    for (int i = 0; i < kItems; ++i) {
      std::vector<int>* slot = nullptr;
      while (!(slot = q.claim())) std::this_thread::yield();
      std::fill(slot->begin(), slot->end(), i);
      q.commit();
    }
  });
  int expected = 0;
  bool torn = false;
  while (expected < kItems) {
    const auto* s = q.front();
    if (!s) {
      std::this_thread::yield();
      continue;
    }
    for (int v : *s) torn |= v != expected;
    q.release();
    ++expected;
  }
  producer.join();
  EXPECT_FALSE(torn);
  EXPECT_EQ(expected, kItems);
}

TEST(SightWorker, SeesExactlyWhatTheSamePassesOnTheTickThreadSee) {
  const SessionScene scene = myoma_scene();
  const SimulationOptions options{};
  Simulation a(scene, options), b(scene, options);
  TourInput tour_a(a.scene(), options.tick_s), tour_b(b.scene(), options.tick_s);
  SightTracker inline_sight(a), worker_sight(b);
  Snapshot snap = a.make_snapshot();
  {
    SightWorker worker(worker_sight, b, SightWorker::WhenFull::wait, -1, 2);  // 2 slots: the tick waits often
    for (int i = 0; i < 3000; ++i) {
      a.tick(tour_a.next(a.ticks(), a.time_s()));
      if (a.ticks() % kSightEveryTicks == 0) {
        a.fill_snapshot(snap);
        inline_sight.observe(snap, a.scene());
      }
      b.tick(tour_b.next(b.ticks(), b.time_s()));
      worker.after_tick(b);
    }
    worker.finish();
    EXPECT_EQ(worker.observed(), 3000 / kSightEveryTicks);
    EXPECT_EQ(worker.skipped(), 0u);
  }
  EXPECT_GT(inline_sight.map().seen_fraction(), 0.05);  // the tour has looked at something
  EXPECT_EQ(worker_sight.map().seen_fraction(), inline_sight.map().seen_fraction());
  EXPECT_EQ(worker_sight.map().seen(), inline_sight.map().seen());
  SessionMetrics ma, mb;
  ma.targets.resize(scene.targets.size());
  mb.targets.resize(scene.targets.size());
  inline_sight.apply(ma);
  worker_sight.apply(mb);
  for (std::size_t t = 0; t < scene.targets.size(); ++t) {
    EXPECT_EQ(ma.targets[t].seen, mb.targets[t].seen) << t;
    EXPECT_EQ(ma.targets[t].first_seen_s, mb.targets[t].first_seen_s) << t;
  }
}

}  // namespace
}  // namespace hysim::engine
