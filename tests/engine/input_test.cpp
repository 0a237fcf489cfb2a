// The built-in tour: it starts in the cervical canal's lumen whatever the version angle, steers
// exactly the scope state the simulation integrates, keeps the tip in the cavity, and sees most of
// a normal cavity without pressing its walls. The keyboard: its keys act per tick of simulated
// time whatever the frame rate, the pedal and grasp bits are down exactly while their keys are,
// and every switch press gives one switch, however many presses fall between two frames.
#include "engine/input.hpp"

#include <gtest/gtest.h>

#include "engine/render_scene.hpp"
#include "engine/scene_setup.hpp"
#include "engine/visibility.hpp"
#include "pathology/mesh_query.hpp"
#include "scenarios/case.hpp"

namespace hysim::engine {
namespace {

std::unique_ptr<Simulation> normal_cavity(double version_deg, std::uint64_t seed) {
  const std::string text =
      "format = 1\ntitle = \"t\"\nbriefing = \"b\"\n[task]\nkind = \"inspect\"\n[organ]\n"
      "version_angle_deg = " +
      std::to_string(version_deg) + "\n";
  auto load = scenarios::parse_case(text, "tour.toml");
  EXPECT_TRUE(load.ok()) << scenarios::format_all(load.diagnostics);
  const DrawnScene d = draw_session_scene(*load.spec, seed, SimulationOptions{});
  EXPECT_TRUE(d.setup.scene) << d.first_error;
  return std::make_unique<Simulation>(SessionScene(*d.setup.scene), SimulationOptions{});
}

TEST(Tour, KeepsTheTipInTheCavityAndSeesMostOfItForEveryVersionAngle) {
  // Anteverted, straight and retroverted: the scope enters along the tilted canal (it entered along
  // +z, which put the tip 11 mm into the wall at 20 degrees of anteversion).
  for (const double version : {40.0, 0.0, -30.0}) {
    SCOPED_TRACE(version);
    auto sim = normal_cavity(version, 3);
    ASSERT_TRUE(sim);
    const pathology::MeshQuery query(sim->scene().mesh);
    TourInput tour(sim->scene(), sim->options().tick_s);
    const auto& mesh = sim->scene().mesh;
    std::vector<double> rest(3 * mesh.vertex_count());
    for (std::size_t i = 0; i < mesh.vertex_count(); ++i)
      for (int k = 0; k < 3; ++k) rest[3 * i + k] = mesh.vertices_m[i][k];
    VisibilityMap map(rest, triangle_indices(mesh), sim->scene().cavity_triangle);
    double max_force = 0.0, closest_m = 1.0;
    const int ticks = 8000;
    for (int k = 0; k < ticks; ++k) {
      sim->tick(tour.next(sim->ticks(), sim->time_s()));
      max_force = std::max(max_force, sim->device_force_n().norm());
      if (k % 100 != 0) continue;
      const Snapshot s = sim->make_snapshot();
      // The tour's own integration is the simulation's scope state: the tip it aims is the tip.
      const Vec3 tip = s.pose.tip_m;
      const auto c = query.closest(tip);
      ASSERT_GT(c.signed_distance_m, 0.0) << "tip in tissue at tick " << k;  // outside the wall solid
      if (k > 2000) closest_m = std::min(closest_m, c.distance_m);
      map.observe({.tip_m = tip, .dir = s.pose.view_dir, .half_fov_rad = 50.0 * M_PI / 180.0, .max_range_m = 0.045},
                  rest);
    }
    EXPECT_GT(closest_m, sim->options().scope_radius_m);  // the sheath's tip ball clear of the lining
    EXPECT_LT(max_force, 0.1);                            // an inspection, not a push
    EXPECT_GT(map.seen_fraction(), 0.6);
  }
}

KeyboardConfig resect_keys(double tick_s) {
  return {.tick_s = tick_s, .resect = true, .max_extension_m = 0.030, .extension_speed_m_per_s = 0.015};
}

TEST(Keyboard, KeysActPerTickOfSimulatedTimeNotPerFrame) {
  // One frame's keys (E and the pedal held) over 1000 ticks: 15 mm of the 30 mm travel at 1 ms
  // ticks, 7.5 mm at 0.5 ms ticks, the pedal down on every tick.
  for (const double tick_s : {1e-3, 0.5e-3}) {
    KeyboardInput k(resect_keys(tick_s));
    KeyState keys;
    keys.extension_rate = 1.0;
    keys.pedal = true;
    k.publish(keys);
    TickInputs in;
    for (int n = 0; n < 1000; ++n) {
      in = k.next(static_cast<std::uint64_t>(n), n * tick_s);
      ASSERT_EQ(in.endoscope.buttons, kCutPedalBit) << n;
    }
    EXPECT_NEAR(in.endoscope.gripper * 0.030, 1000 * tick_s * 0.015, 1e-12) << tick_s;
    EXPECT_EQ(in.endoscope.rotation_rate[0], 0.0) << "a resection's extension is the gripper axis, not a rate";
    EXPECT_FALSE(in.instrument.connected);
  }
  // Held for 3 s the instrument stops at full travel; D brings it back at the same speed.
  KeyboardInput k(resect_keys(1e-3));
  KeyState keys;
  keys.extension_rate = 1.0;
  k.publish(keys);
  TickInputs in;
  for (int n = 0; n < 3000; ++n) in = k.next(static_cast<std::uint64_t>(n), n * 1e-3);
  EXPECT_EQ(in.endoscope.gripper, 1.0);
  keys.extension_rate = -1.0;
  k.publish(keys);
  for (int n = 0; n < 500; ++n) in = k.next(static_cast<std::uint64_t>(n), n * 1e-3);
  EXPECT_NEAR(in.endoscope.gripper, 0.75, 1e-12);
  // Valves: I/K and L/J move them at kKeyValveSpeedPerS from the start (inflow open, outflow 0.3).
  KeyboardInput v;
  KeyState valves;
  valves.inflow_rate = -1.0;
  valves.outflow_rate = 1.0;
  v.publish(valves);
  for (int n = 0; n < 250; ++n) in = v.next(static_cast<std::uint64_t>(n), n * 1e-3);
  EXPECT_NEAR(in.endoscope.inflow, 1.0 - 0.25 * kKeyValveSpeedPerS, 1e-12);
  EXPECT_NEAR(in.endoscope.outflow, 0.3 + 0.25 * kKeyValveSpeedPerS, 1e-12);
}

TEST(Keyboard, PedalAndGraspBitsWhileHeldAndOneSwitchPerPress) {
  KeyboardInput k(resect_keys(1e-3));
  KeyState keys;
  std::uint64_t n = 0;
  const auto run = [&](int ticks, std::uint32_t& ored, int& switch_edges) {
    ored = 0;
    switch_edges = 0;
    bool was_down = false;
    for (int i = 0; i < ticks; ++i, ++n) {
      const std::uint32_t b = k.next(n, static_cast<double>(n) * 1e-3).endoscope.buttons;
      ored |= b;
      const bool down = (b & kSwitchBit) != 0;
      switch_edges += down && !was_down;
      was_down = down;
    }
  };
  std::uint32_t bits = 0;
  int edges = 0;
  keys.grip = true;
  k.publish(keys);
  run(20, bits, edges);
  EXPECT_EQ(bits, kGraspBit);
  keys.grip = false;
  keys.pedal = true;
  k.publish(keys);
  run(20, bits, edges);
  EXPECT_EQ(bits, kCutPedalBit);
  keys.pedal = false;
  k.publish(keys);
  run(20, bits, edges);
  EXPECT_EQ(bits, 0u);
  // One press, seen by many frames (the count stays at 1): one switch.
  keys.switch_presses = 1;
  for (int frame = 0; frame < 5; ++frame) {
    k.publish(keys);
    run(16, bits, edges);
    EXPECT_EQ(edges, frame == 0 ? 1 : 0) << frame;
  }
  // Three quick presses between two frames: three switches, each its own down and up tick.
  keys.switch_presses = 4;
  k.publish(keys);
  run(6, bits, edges);
  EXPECT_EQ(edges, 3);
  run(10, bits, edges);
  EXPECT_EQ(edges, 0);
}

TEST(Keyboard, OutsideAResectionTheKeysDriveRatesAndTheGripper) {
  KeyboardInput k;  // an inspection: extension is a rate the simulation integrates
  KeyState keys;
  keys.translation_rate = {1.0, -1.0, 1.0};
  keys.roll_rate = -1.0;
  keys.extension_rate = 1.0;
  keys.grip = true;
  keys.pedal = true;
  keys.switch_presses = 2;
  k.publish(keys);
  const TickInputs in = k.next(0, 0.0);
  EXPECT_EQ(in.endoscope.translation_rate, (std::array<double, 3>{1.0, -1.0, 1.0}));
  EXPECT_EQ(in.endoscope.rotation_rate, (std::array<double, 3>{1.0, 0.0, -1.0}));
  EXPECT_EQ(in.endoscope.gripper, 1.0);
  EXPECT_EQ(in.endoscope.buttons, 0u);
  EXPECT_TRUE(in.endoscope.connected);
}

}  // namespace
}  // namespace hysim::engine
