#include "engine/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace hysim::engine {
namespace {

TEST(Metrics, PathLengthOfACircleAndDuration) {
  MetricsRecorder rec({.tick_s = 0.001}, {});
  const int n = 10000;
  for (int i = 0; i <= n; ++i) {
    const double a = 2 * M_PI * i / n;
    rec.observe({.scope_tip_m = {0.01 * std::cos(a), 0.01 * std::sin(a), 0}});
  }
  // Low-passed (50 ms: the end lags 0.3 mm behind at 6 mm/s) and counted in chords of at least the
  // dead band (0.5 mm): short of the circle by less than both.
  EXPECT_LE(rec.metrics().scope_path_length_m, 2 * M_PI * 0.01);
  EXPECT_GT(rec.metrics().scope_path_length_m, 2 * M_PI * 0.01 - 0.8e-3);
  EXPECT_NEAR(rec.metrics().duration_s, (n + 1) * 0.001, 1e-12);
}

TEST(Metrics, JitterOfTheTipAddsNoPath) {
  MetricsRecorder rec({.tick_s = 0.001}, {});
  // Ten seconds of the tip trembling 0.2 mm about one point, and flipping 2 mm at the tick rate after a moment at rest
  // (the proxy's chatter on a wall) ...
  for (int i = 0; i < 10000; ++i)
    rec.observe({.scope_tip_m = {0.2e-3 * std::sin(i * 0.7), 0.2e-3 * std::cos(i * 1.3),
                                 i < 100 ? 0.0
                                 : i % 2 ? 1e-3
                                         : -1e-3}});
  EXPECT_EQ(rec.metrics().scope_path_length_m, 0.0);
  // ... then 20 mm straight, trembling on the way: 20 mm, within the dead band and the filter's lag.
  for (int i = 0; i <= 2000; ++i)
    rec.observe({.scope_tip_m = {0.2e-3 * std::sin(i * 0.7), 0.2e-3 * std::cos(i * 1.3), i * 1e-5}});
  EXPECT_NEAR(rec.metrics().scope_path_length_m, 0.020, 0.5e-3 + 0.5e-3);
}

TEST(Metrics, SteadinessIsRmsAngularSpeed) {
  MetricsRecorder rec({.tick_s = 0.001}, {});
  // Rotate the view at 0.5 rad/s about z.
  for (int i = 0; i < 2000; ++i) {
    const double a = 0.5 * i * 0.001;
    rec.observe({.view_dir = {std::cos(a), std::sin(a), 0}});
  }
  EXPECT_NEAR(rec.metrics().camera_steadiness_rad_per_s, 0.5, 1e-3);
}

TEST(Metrics, ForcesThresholdsAndPerforationRisk) {
  MetricsRecorder rec({.tick_s = 0.001, .safety_force_n = 1.0, .perforation_force_n = 2.5}, {});
  for (int i = 0; i < 100; ++i) rec.observe({.contact_force_n = 0.0});
  for (int i = 0; i < 200; ++i) rec.observe({.contact_force_n = 1.5, .wall_contact = true});
  for (int i = 0; i < 50; ++i) rec.observe({.contact_force_n = 3.0, .wall_contact = true});   // one risk event
  for (int i = 0; i < 100; ++i) rec.observe({.contact_force_n = 0.5, .wall_contact = true});  // eased off 0.1 s
  for (int i = 0; i < 10; ++i) rec.observe({.contact_force_n = 3.0, .wall_contact = true});   // a second
  for (int i = 0; i < 10; ++i) rec.observe({.contact_force_n = 3.0, .wall_contact = false});  // on a polyp
  const auto& m = rec.metrics();
  EXPECT_DOUBLE_EQ(m.max_force_n, 3.0);
  EXPECT_NEAR(m.time_above_safety_s, 0.27, 1e-9);
  EXPECT_NEAR(m.mean_contact_force_n, (200 * 1.5 + 70 * 3.0 + 100 * 0.5) / 370.0, 1e-12);
  EXPECT_EQ(m.perforation_risk_contacts, 2);
  // A press flickering about the threshold (2.4 .. 2.6 N, never below the 2.0 N release) counts once.
  MetricsRecorder flicker({.tick_s = 0.001, .safety_force_n = 1.0, .perforation_force_n = 2.5}, {});
  for (int i = 0; i < 1000; ++i) flicker.observe({.contact_force_n = i % 2 ? 2.6 : 2.4, .wall_contact = i % 3 != 0});
  EXPECT_EQ(flicker.metrics().perforation_risk_contacts, 1);
  // The god-object's chatter on a wall pushed on (1.8 .. 3.0 N, below the release for 5 ms at a
  // time, seen in ScopeWall's key sequence) counts once; an easing off of 90 ms does not end it.
  MetricsRecorder chatter({.tick_s = 0.001, .safety_force_n = 1.0, .perforation_force_n = 2.5}, {});
  for (int i = 0; i < 2000; ++i) chatter.observe({.contact_force_n = (i / 5) % 2 ? 1.8 : 3.0, .wall_contact = true});
  for (int i = 0; i < 90; ++i) chatter.observe({.contact_force_n = 1.0, .wall_contact = true});
  for (int i = 0; i < 10; ++i) chatter.observe({.contact_force_n = 3.0, .wall_contact = true});
  EXPECT_EQ(chatter.metrics().perforation_risk_contacts, 1);
  for (int i = 0; i < 100; ++i) chatter.observe({.contact_force_n = 1.0, .wall_contact = true});
  for (int i = 0; i < 10; ++i) chatter.observe({.contact_force_n = 3.0, .wall_contact = true});
  EXPECT_EQ(chatter.metrics().perforation_risk_contacts, 2) << "a release of 0.1 s ends the press";
}

TEST(Metrics, FluidAndTargets) {
  MetricsRecorder rec({.tick_s = 0.001}, {"left-ostium", "right-ostium"});
  for (int i = 0; i < 1000; ++i) rec.observe({.inflow_m3_per_s = 1e-6});
  rec.target_in_view(1);
  rec.observe({});
  rec.target_in_view(1);
  EXPECT_NEAR(rec.metrics().fluid_used_m3, 1e-6, 1e-15);
  EXPECT_FALSE(rec.metrics().targets[0].seen);
  EXPECT_TRUE(rec.metrics().targets[1].seen);
  EXPECT_NEAR(rec.metrics().targets[1].first_seen_s, 1.0, 1e-12);
}

TEST(Metrics, TraceIsDecimatedNotTruncated) {
  MetricsRecorder rec({.tick_s = 0.001, .trace_capacity = 100}, {});
  for (int i = 0; i < 10000; ++i) rec.observe({.contact_force_n = i * 1e-4});
  ASSERT_LE(rec.trace().size(), 100u);
  ASSERT_GE(rec.trace().size(), 50u);
  EXPECT_GT(rec.trace().back().t_s, 5.0);  // covers the whole session
  for (std::size_t i = 1; i < rec.trace().size(); ++i) EXPECT_GT(rec.trace()[i].t_s, rec.trace()[i - 1].t_s);
}

}  // namespace
}  // namespace hysim::engine
