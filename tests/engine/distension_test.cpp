#include "engine/distension.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace hysim::engine {
namespace {

TEST(Distension, ConvergesToTheResistorDividerPressure) {
  const DistensionConfig c;
  Distension d(c);
  for (int i = 0; i < 60000; ++i) d.tick(1.0, 1.0, 0.001);
  const double g_in = 1 / c.inflow_resistance_pa_s_per_m3;
  const double g_out = 1 / c.outflow_resistance_pa_s_per_m3 + 1 / c.absorption_resistance_pa_s_per_m3;
  EXPECT_NEAR(d.pressure_pa(), c.pump_pressure_pa * g_in / (g_in + g_out), 1e-6);
}

TEST(Distension, ExactUpdateIsIndependentOfTheTick) {
  Distension a(DistensionConfig{}), b(DistensionConfig{});
  for (int i = 0; i < 100; ++i) a.tick(0.7, 0.2, 0.001);
  b.tick(0.7, 0.2, 0.1);
  EXPECT_NEAR(a.pressure_pa(), b.pressure_pa(), 1e-9 * b.pressure_pa());
}

TEST(Distension, FluidBalance) {
  // Inflow volume = stored volume + what drained through outflow and absorption.
  const DistensionConfig c;
  Distension d(c);
  double in = 0, drained = 0;
  for (int i = 0; i < 5000; ++i) {
    const double p0 = d.pressure_pa();
    d.tick(1.0, 0.5, 0.001);
    in += d.inflow_m3_per_s() * 0.001;
    const double mean_p = 0.5 * (p0 + d.pressure_pa());  // trapezoid: tick << time constant
    drained += mean_p * (0.5 / c.outflow_resistance_pa_s_per_m3 + 1 / c.absorption_resistance_pa_s_per_m3) * 0.001;
  }
  EXPECT_NEAR(in, d.volume_m3() + drained, 1e-6 * in);
}

TEST(Distension, CollapsesWhenInflowCloses) {
  Distension d(DistensionConfig{}, 13000.0);
  for (int i = 0; i < 10000; ++i) d.tick(0.0, 1.0, 0.001);
  EXPECT_LT(d.pressure_pa(), 13000.0 * 0.01);
  EXPECT_EQ(d.inflow_m3_per_s(), 0.0);
  d.tick(NAN, NAN, 0.001);  // non-finite valves count as closed
  EXPECT_GE(d.pressure_pa(), 0.0);
}

// With nothing opened, the deficit (in - out) is the always-open path's absorption plus what the
// cavity holds, exactly as the RC model integrates it (rounding only).
TEST(Distension, TheDeficitIsTheAlwaysOpenPathWhenNothingIsOpened) {
  const DistensionConfig c;
  Distension d(c);
  for (int i = 0; i < 20000; ++i) d.tick(1.0, i < 10000 ? 0.6 : 0.2, 0.001);
  const FluidTotals& t = d.totals();
  EXPECT_EQ(t.absorbed_opened_m3, 0.0);
  EXPECT_EQ(t.leaked_m3, 0.0);
  EXPECT_NEAR(t.deficit_m3(), t.absorbed_m3 + d.volume_m3(), 1e-9 * t.inflow_m3);
  EXPECT_GT(t.absorbed_m3, 0.0);
}

// Opened sinuses absorb g A (P - MAP) above the mean arterial pressure (to 1 %, at the steady
// pressure the closed form gives) and nothing below it; the balance stays exact.
TEST(Distension, OpenedSinusesAbsorbAboveTheMeanArterialPressureOnly) {
  DistensionConfig c;
  c.pump_pressure_pa = 150.0 * 133.322387415;  // pump high enough to stand above MAP
  const double area = 2e-4;                    // 2 cm^2
  Distension d(c, 12000.0);
  for (int i = 0; i < 60000; ++i) d.tick(1.0, 0.3, 0.001, area);
  const double g_in = 1 / c.inflow_resistance_pa_s_per_m3, g_out = 0.3 / c.outflow_resistance_pa_s_per_m3,
               g_abs = 1 / c.absorption_resistance_pa_s_per_m3, g_open = c.opened_conductance_m_per_s_pa * area;
  const double p_ss =
      (g_in * c.pump_pressure_pa + g_open * c.mean_arterial_pressure_pa) / (g_in + g_out + g_abs + g_open);
  ASSERT_GT(p_ss, c.mean_arterial_pressure_pa);
  EXPECT_NEAR(d.pressure_pa(), p_ss, 1e-6 * p_ss);
  const double before = d.totals().absorbed_opened_m3;
  for (int i = 0; i < 1000; ++i) d.tick(1.0, 0.3, 0.001, area);
  const double law = g_open * (p_ss - c.mean_arterial_pressure_pa) * 1.0;  // one second at the steady pressure
  EXPECT_NEAR(d.totals().absorbed_opened_m3 - before, law, 0.01 * law);
  const FluidTotals& t = d.totals();
  EXPECT_NEAR(t.deficit_m3(), t.absorbed_m3 + t.leaked_m3 + d.volume_m3() - 12000.0 * c.compliance_m3_per_pa,
              1e-9 * t.inflow_m3);

  // Below the mean arterial pressure the same area absorbs nothing.
  Distension low(DistensionConfig{}, 8000.0);
  for (int i = 0; i < 5000; ++i) low.tick(1.0, 1.0, 0.001, area);
  ASSERT_LT(low.pressure_pa(), low.config().mean_arterial_pressure_pa);
  EXPECT_EQ(low.totals().absorbed_opened_m3, 0.0);
}

// A perforation drains the cavity: it will not distend, and the deficit climbs at the leak's rate.
TEST(Distension, APerforationLeaksAndTheCavityWillNotDistend) {
  const DistensionConfig c;
  Distension whole(c, 10000.0), torn(c, 10000.0);
  for (int i = 0; i < 30000; ++i) whole.tick(1.0, 0.5, 0.001), torn.tick(1.0, 0.5, 0.001, 0.0, true);
  EXPECT_LT(torn.pressure_pa(), 0.5 * whole.pressure_pa());
  const double g_leak = 1 / c.perforation_resistance_pa_s_per_m3;
  const double before = torn.totals().leaked_m3;
  torn.tick(1.0, 0.5, 1.0, 0.0, true);
  EXPECT_NEAR(torn.totals().leaked_m3 - before, g_leak * torn.pressure_pa() * 1.0, 1e-6 * g_leak * torn.pressure_pa());
  EXPECT_GT(torn.totals().deficit_m3(), 5.0 * whole.totals().deficit_m3());
}

}  // namespace
}  // namespace hysim::engine
