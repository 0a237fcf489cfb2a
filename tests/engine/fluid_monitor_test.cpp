// The fluid monitor in a session: the deficit passes the case's warning and stop levels on the
// exact ticks an independent run of the distension model gives, the session stops there, and a case
// without current has no loop electrode.
#include "engine/fluid_monitor.hpp"

#include <gtest/gtest.h>

#include "engine/scene_setup.hpp"
#include "engine/simulation.hpp"
#include "engine/support/resect_scene.hpp"
#include "physics/step.hpp"
#include "scenarios/case.hpp"

namespace hysim::engine {
namespace {

constexpr const char* kCase = R"(format = 1
title = "t"
briefing = "b"
[task]
kind = "resect"
[[pathology]]
type = "polyp"
location = "fundus"
base = "sessile"
length_mm = 8
width_mm = 6
)";

SessionScene scene_of(const SimulationOptions& options) { return testing::resect_scene(kCase, options); }

TEST(FluidMonitor, TheDeficitStopsTheSessionOnTheTickTheModelGives) {
  SimulationOptions options;
  options.resect = true;
  options.energy = scenarios::Energy::monopolar;
  options.fluid.medium = scenarios::Medium::glycine_1_5;
  options.fluid.mean_arterial_pressure_mmhg = 70.0;
  options.fluid.warning_ml = 0.4;  // small levels, so that filling the cavity passes them
  options.fluid.stop_ml = 0.8;
  Simulation sim(scene_of(options), options);
  // Inflow open, outflow shut: the cavity fills towards the pump's pressure.
  TickInputs in;
  in.endoscope.connected = true;
  in.endoscope.inflow = 1.0;
  in.endoscope.outflow = 0.0;
  std::uint64_t ticks = 0;
  while (!sim.stopped() && ticks < 20000) sim.tick(in), ++ticks;
  ASSERT_TRUE(sim.stopped());

  // The same circuit on its own: the first ticks at which in - out reaches each level.
  DistensionConfig c;
  c.mean_arterial_pressure_pa = physics::mmhg_to_pa(70.0);
  Distension d(c, physics::mmhg_to_pa(options.initial_pressure_mmhg));
  std::uint64_t warn = 0, stop = 0;
  for (std::uint64_t t = 1; stop == 0 && t <= 20000; ++t) {
    d.tick(1.0, 0.0, options.tick_s);
    const double ml = d.totals().deficit_m3() * 1e6;
    if (warn == 0 && ml >= 0.4) warn = t;
    if (ml >= 0.8) stop = t;
  }
  ASSERT_GT(warn, 0u);
  EXPECT_EQ(ticks, stop);
  const FluidMonitor& m = sim.fluid_monitor();
  ASSERT_TRUE(m.warned_t_s() && m.stopped_t_s());
  EXPECT_DOUBLE_EQ(*m.warned_t_s(), static_cast<double>(warn) * options.tick_s);
  EXPECT_DOUBLE_EQ(*m.stopped_t_s(), static_cast<double>(stop) * options.tick_s);
  EXPECT_EQ(sim.distension().totals().deficit_m3(), d.totals().deficit_m3());
  // Filling above the patient's 70 mmHg shows in the pressure figures.
  EXPECT_GT(m.peak_pressure_pa(), physics::mmhg_to_pa(70.0));
  EXPECT_GT(m.above_map_fraction(), 0.0);
}

TEST(FluidMonitor, ACaseWithoutCurrentHasNoLoopElectrode) {
  SimulationOptions options;
  options.resect = true;
  options.energy = scenarios::Energy::cold;
  Simulation sim(scene_of(options), options);
  ASSERT_NE(sim.resection(), nullptr);
  EXPECT_EQ(sim.resection()->instrument(), Instrument::cold_loop);
  TickInputs in;
  in.instrument.connected = true;
  for (int press = 0; press < 4; ++press) {
    in.instrument.buttons = kSwitchBit;
    sim.tick(in);
    EXPECT_NE(sim.resection()->instrument(), Instrument::loop_electrode) << "press " << press;
    in.instrument.buttons = 0;
    sim.tick(in);
  }
}

}  // namespace
}  // namespace hysim::engine
