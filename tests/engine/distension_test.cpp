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

}  // namespace
}  // namespace hysim::engine
