// Bleeding against known answers: tamponade (nothing above the venous pressure, the documented law
// below it), coagulation, the fluid balance with blood in it, the exchange of the cavity fluid at
// the rate the flow model gives, the clouding law (Beer-Lambert), and the Poisson opening of
// bleeders by the volume cut, the same for the same seed.
#include "engine/bleeding.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace hysim::engine {
namespace {

constexpr double kDt = 1e-3;

// A bleeder of known rate and venous pressure.
Bleeding one_bleeder(double rate_m3_per_s, double venous_pa, Vec3 at = Vec3(0, 0, 0.05)) {
  Bleeding b(BleedingConfig{}, 7);
  b.open_bleeder(at, VascularTissue::myometrium, rate_m3_per_s, venous_pa, 0.0);
  return b;
}

// The distension held at a constant pressure: a stiff pump at p with the inflow open (tick it with
// inflow 1), nothing else, a tiny compliance: the pressure sits at the pump's whatever bleeds.
Distension held_at(double p_pa) {
  DistensionConfig c;
  c.pump_pressure_pa = p_pa;
  c.inflow_resistance_pa_s_per_m3 = 1e3;
  c.outflow_resistance_pa_s_per_m3 = 1e30;
  c.absorption_resistance_pa_s_per_m3 = 1e30;
  c.compliance_m3_per_pa = 1e-14;
  return Distension(c, p_pa);
}

TEST(Bleeding, ABleederAboveItsVenousPressureAddsNothing) {
  Bleeding b = one_bleeder(3e-6 / 60, 6000.0);
  ASSERT_EQ(b.opened(), 1u);
  Distension d = held_at(6500.0);
  for (int i = 0; i < 1000; ++i) {
    const BloodSource s = b.source(d.pressure_pa());
    EXPECT_EQ(s.conductance_m3_per_s_pa, 0.0);
    d.tick(1.0, 0.0, kDt, 0.0, false, s);
    b.flow(d, kDt);
  }
  EXPECT_EQ(b.bled_m3(), 0.0);
  EXPECT_EQ(d.totals().blood_m3, 0.0);
  EXPECT_EQ(b.flowing(), 0u);
}

TEST(Bleeding, BelowItsVenousPressureItBleedsAtTheDocumentedLaw) {
  // q = g (P_venous - P), g = rate / P_venous: at half its venous pressure, half its rate.
  const double rate = 4e-6 / 60, venous = 6000.0;
  Bleeding b = one_bleeder(rate, venous);
  DistensionConfig c;
  c.pump_pressure_pa = 3000.0;
  c.outflow_resistance_pa_s_per_m3 = 1e30;
  c.absorption_resistance_pa_s_per_m3 = 1e30;
  c.inflow_resistance_pa_s_per_m3 = 1e3;  // a stiff pump: the bleeder cannot lift the pressure
  c.compliance_m3_per_pa = 1e-14;
  Distension d(c, 3000.0);
  for (int i = 0; i < 10000; ++i) {
    const BloodSource s = b.source(d.pressure_pa());
    d.tick(1.0, 0.0, kDt, 0.0, false, s);
    b.flow(d, kDt);
  }
  const double expected = rate * (1.0 - 3000.0 / venous) * 10.0;
  EXPECT_NEAR(b.bled_m3(), expected, 1e-6 * expected);
  EXPECT_NEAR(d.totals().blood_m3, expected, 1e-6 * expected);
  EXPECT_EQ(b.flowing(), 1u);
  // Into an empty cavity: its full rate.
  Bleeding free = one_bleeder(rate, venous);
  Distension empty = held_at(0.0);
  for (int i = 0; i < 1000; ++i) {
    const BloodSource s = free.source(empty.pressure_pa());
    empty.tick(1.0, 0.0, kDt, 0.0, false, s);
    free.flow(empty, kDt);
  }
  EXPECT_NEAR(free.bled_m3(), rate * 1.0, 1e-6 * rate);
}

TEST(Bleeding, CoagulationStopsItAfterTheStatedTime) {
  Bleeding b = one_bleeder(3e-6 / 60, 6000.0, Vec3(0, 0, 0.05));
  const double loop_r = 2.2e-3;
  // Out of reach: nothing.
  for (int i = 0; i < 1000; ++i) b.coagulate(Vec3(0, 0.01, 0.05), loop_r, kDt, i * kDt);
  EXPECT_EQ(b.stopped(), 0u);
  // Within the loop's radius + reach, for coag_time_s: sealed, and it bleeds no more.
  const int ticks = static_cast<int>(std::ceil(b.config().coag_time_s / kDt));
  for (int i = 0; i < ticks - 1; ++i) b.coagulate(Vec3(0, 0.003, 0.05), loop_r, kDt, 1.0 + i * kDt);
  EXPECT_EQ(b.stopped(), 0u);
  b.coagulate(Vec3(0, 0.003, 0.05), loop_r, kDt, 2.0);
  EXPECT_EQ(b.stopped(), 1u);
  Distension d = held_at(0.0);
  const BloodSource s = b.source(0.0);
  EXPECT_EQ(s.conductance_m3_per_s_pa, 0.0);
  d.tick(1.0, 0.0, kDt, 0.0, false, s);
  b.flow(d, kDt);
  EXPECT_EQ(b.bled_m3(), 0.0);
}

TEST(Bleeding, TheFluidBalanceHoldsWithBloodInIt) {
  // in - out = absorbed + leaked + stored - blood, to rounding.
  Bleeding b = one_bleeder(6e-6 / 60, 8000.0);
  Distension d(DistensionConfig{}, 0.0);
  for (int i = 0; i < 30000; ++i) {
    const BloodSource s = b.source(d.pressure_pa());
    d.tick(i < 15000 ? 0.2 : 1.0, 0.5, kDt, 1e-5, false, s);
    b.flow(d, kDt);
  }
  const FluidTotals& t = d.totals();
  EXPECT_GT(t.blood_m3, 0.0);
  EXPECT_NEAR(t.deficit_m3(), t.absorbed_m3 + t.leaked_m3 + d.volume_m3() - t.blood_m3, 1e-9 * t.inflow_m3);
}

TEST(Bleeding, TheCavityFluidIsExchangedAtTheRateOfTheFlowModel) {
  // At the divider pressure, what leaves the cavity is (g_out + g_abs) P and the cavity holds
  // V0 + C P: blood mixed in it decays as exp(-(g_out + g_abs) P t / (V0 + C P)).
  const DistensionConfig c;
  Distension d(c);
  for (int i = 0; i < 60000; ++i) d.tick(1.0, 1.0, kDt);
  Bleeding b(BleedingConfig{}, 1);
  b.flow(d, 0.0);  // takes the cavity's volume
  b.set_mixed_blood_m3(0.05e-6);
  const double p = d.pressure_pa();
  const double v = b.config().cavity_base_volume_m3 + c.compliance_m3_per_pa * p;
  const double k = (1 / c.outflow_resistance_pa_s_per_m3 + 1 / c.absorption_resistance_pa_s_per_m3) * p / v;
  const double f0 = b.mixed_fraction();
  for (int i = 0; i < 5000; ++i) {
    d.tick(1.0, 1.0, kDt);
    b.flow(d, kDt);
  }
  EXPECT_NEAR(b.mixed_fraction(), f0 * std::exp(-k * 5.0), 1e-3 * f0 * std::exp(-k * 5.0));
  // Closing the outflow slows the exchange: the blood stays longer.
  Bleeding kept(BleedingConfig{}, 1);
  kept.flow(d, 0.0);
  kept.set_mixed_blood_m3(0.05e-6);
  Distension closed = d;
  for (int i = 0; i < 5000; ++i) {
    closed.tick(1.0, 0.0, kDt);
    kept.flow(closed, kDt);
  }
  EXPECT_GT(kept.mixed_blood_m3(), 3.0 * b.mixed_blood_m3());
}

TEST(Bleeding, TheViewCloudsByBeerLambertWithTheBloodInTheFluid) {
  Bleeding b(BleedingConfig{}, 1);
  Distension d = held_at(0.0);
  b.flow(d, 0.0);
  const Vec3 eye(0, 0, 0), dir(0, 0, 1);
  EXPECT_DOUBLE_EQ(b.view_transmittance(eye, dir), 1.0);
  // Fraction f over 10 mm: exp(-mu f d).
  b.set_mixed_blood_m3(0.002 * b.cavity_volume_m3());
  const double mu = b.config().blood_extinction_per_m;
  EXPECT_NEAR(b.view_transmittance(eye, dir), std::exp(-mu * 0.002 * 0.010), 1e-12);
  b.set_mixed_blood_m3(0.006 * b.cavity_volume_m3());
  EXPECT_LT(b.view_transmittance(eye, dir), 0.5);  // clouded
  b.observe_view(eye, dir, 0.25);
  EXPECT_DOUBLE_EQ(b.clouded_s(), 0.25);
}

TEST(Bleeding, APlumeDarkensOnlyTheSightLinesThroughIt) {
  Bleeding b = one_bleeder(4e-6 / 60, 8000.0, Vec3(0, 0, 0.006));
  Distension d = held_at(0.0);
  for (int i = 0; i < 200; ++i) {
    const BloodSource s = b.source(0.0);
    d.tick(1.0, 0.0, kDt, 0.0, false, s);
    b.flow(d, kDt);
  }
  const double c = b.plume_fraction(0);
  ASSERT_GT(c, 0.0);
  // Straight through the plume's centre: the line integral of its parabolic profile 2.5 c (1 -
  // rho^2/r^2) over two radii, (10/3) c r, on top of the mixed fluid.
  const double r = b.config().plume_radius_m, mu = b.config().blood_extinction_per_m;
  const double expected = mu * (b.mixed_fraction() * 0.010 + c * 10.0 / 3.0 * r);
  // Half a radius off the centre: (4/3) 2.5 c (r^2 - b^2)^(3/2) / r^2.
  const double off = 0.5 * r, side = mu * (b.mixed_fraction() * 0.010 +
                                           c * 2.5 * 4.0 / 3.0 * std::pow(r * r - off * off, 1.5) / (r * r));
  EXPECT_NEAR(b.optical_depth(Vec3(off, 0, 0), Vec3(0, 0, 1), 0.010), side, 1e-9 * side);
  EXPECT_NEAR(b.optical_depth(Vec3(0, 0, 0), Vec3(0, 0, 1), 0.010), expected, 1e-9 * expected);
  // A sight line 5 mm to the side misses it.
  EXPECT_NEAR(b.optical_depth(Vec3(0.005, 0, 0), Vec3(0, 0, 1), 0.010), mu * b.mixed_fraction() * 0.010, 1e-12);
}

// The trade-off a trainee must learn: the same wound at a low pressure bleeds and clouds the view;
// at a high one the bleeders stay shut and the view clear, but the opened sinuses absorb fluid.
TEST(Bleeding, AHigherPressureBleedsLessAndAbsorbsMore) {
  struct Outcome {
    double bled_m3, clouded_s, absorbed_opened_m3;
  };
  const auto session = [](double pump_mmhg) {
    DistensionConfig c;
    c.pump_pressure_pa = pump_mmhg * 133.322;
    // From the divider pressure of the open valves (the pressure set before the cut).
    const double g_in = 1 / c.inflow_resistance_pa_s_per_m3,
                 g_rest = 1 / c.outflow_resistance_pa_s_per_m3 + 1 / c.absorption_resistance_pa_s_per_m3;
    Distension d(c, c.pump_pressure_pa * g_in / (g_in + g_rest));
    Bleeding b(BleedingConfig{}, 11);
    const CutWound w{Vec3(0, 0, 0.008), VascularTissue::myometrium, 150e-9};  // ten bleeders or so
    b.open(std::span(&w, 1), 0.0);
    for (int i = 0; i < 60000; ++i) {
      const BloodSource s = b.source(d.pressure_pa());
      d.tick(1.0, 1.0, kDt, 1e-4, false, s);  // 1 cm^2 of opened sinuses
      b.flow(d, kDt);
      b.observe_view(Vec3(0, 0, 0), Vec3(0, 0, 1), kDt);
    }
    return Outcome{b.bled_m3(), b.clouded_s(), d.totals().absorbed_opened_m3};
  };
  const Outcome low = session(45.0);    // ~30 mmHg in the cavity
  const Outcome high = session(165.0);  // ~110 mmHg, above the mean arterial pressure
  EXPECT_GT(low.bled_m3, 0.0);
  EXPECT_EQ(high.bled_m3, 0.0);
  EXPECT_GT(low.clouded_s, 10.0);
  EXPECT_EQ(high.clouded_s, 0.0);
  EXPECT_EQ(low.absorbed_opened_m3, 0.0);
  EXPECT_GT(high.absorbed_opened_m3, 1e-6);
}

TEST(Bleeding, BleedersOpenAsAPoissonProcessInTheVolumeCut) {
  // The mean number opened is the volume cut over the tissue's mean volume per bleeder.
  const BleedingConfig c;
  Bleeding b(c, 42);
  const double per_wound = 0.25e-9;  // a cell a tick, half a millimetre cells
  const int wounds = 400;
  for (int i = 0; i < wounds; ++i) {
    const CutWound w{Vec3(0, 0, 0.05), VascularTissue::endometrium, per_wound};
    b.open(std::span(&w, 1), i * kDt);
  }
  const double mean = wounds * per_wound / c.endometrium.cut_per_bleeder_m3;  // 3.3
  EXPECT_GE(b.opened(), 1u);
  EXPECT_LE(b.opened(), static_cast<std::uint32_t>(mean + 5 * std::sqrt(mean)));
  // Each one's rate and venous pressure lie in the tissue's ranges.
  for (const Bleeder& x : b.bleeders()) {
    EXPECT_GE(x.rate_m3_per_s(), c.endometrium.rate_min_m3_per_s * (1 - 1e-9));
    EXPECT_LE(x.rate_m3_per_s(), c.endometrium.rate_max_m3_per_s * (1 + 1e-9));
    EXPECT_GE(x.venous_pressure_pa, c.endometrium.venous_min_pa);
    EXPECT_LT(x.venous_pressure_pa, c.endometrium.venous_max_pa);
  }
  // Over many wounds the count follows the mean.
  Bleeding many(c, 43);
  const CutWound big{Vec3(0, 0, 0.05), VascularTissue::stalk, 1e-9};
  for (int i = 0; i < 100; ++i) many.open(std::span(&big, 1), 0.0);
  const double mean_many = 100 * 1e-9 / c.stalk.cut_per_bleeder_m3;  // 16.7
  EXPECT_NEAR(many.opened(), mean_many, 4 * std::sqrt(mean_many));
  // The same seed and cuts: the same bleeders, bit for bit.
  Bleeding again(c, 42);
  for (int i = 0; i < wounds; ++i) {
    const CutWound w{Vec3(0, 0, 0.05), VascularTissue::endometrium, per_wound};
    again.open(std::span(&w, 1), i * kDt);
  }
  EXPECT_EQ(again.hash(0), b.hash(0));
  Bleeding other(c, 5);
  for (int i = 0; i < wounds; ++i) {
    const CutWound w{Vec3(0, 0, 0.05), VascularTissue::endometrium, per_wound};
    other.open(std::span(&w, 1), i * kDt);
  }
  EXPECT_NE(other.hash(0), b.hash(0));
}

}  // namespace
}  // namespace hysim::engine
