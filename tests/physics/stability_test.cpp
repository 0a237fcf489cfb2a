// The derived critical step is the real threshold: bounded at 0.99 of it, divergent at 1.05.
#include <gtest/gtest.h>

#include <cmath>

#include "physics/stability.hpp"
#include "physics/step.hpp"

namespace hysim::physics {
namespace {

SolverOptions raw(Integrator integrator) {
  SolverOptions o;
  o.integrator = integrator;
  o.mass_scaling = false;
  o.safety = 1.0;
  return o;
}

// Uniform fixed-fixed chain of n free masses: Gershgorin gives omega_max <= 2 sqrt(k/m), the true
// highest mode is 2 sqrt(k/m) sin(n pi / (2 (n + 1))), 0.9995 of it for n = 50.
Model chain(Integrator integrator, int n, double m, double k) {
  ModelBuilder b;
  const double spacing = 0.004;
  for (int i = 0; i < n + 2; ++i) b.add_node({spacing * i, 0, 0}, m, Material::myoma);
  b.fix_node(0);
  b.fix_node(static_cast<std::uint32_t>(n + 1));
  for (int i = 0; i <= n; ++i)
    b.add_spring({.a = static_cast<std::uint32_t>(i),
                  .b = static_cast<std::uint32_t>(i + 1),
                  .rest_length_m = spacing,
                  .stiffness_n_per_m = k});
  return *b.build(raw(integrator));
}

// Largest displacement from rest after `steps` steps of h, starting from a small all-mode perturbation
// (infinite if a node went bad).
double growth(const Model& model, double h, int steps) {
  State s = make_state(model);
  const double amp = 1e-6;
  for (std::size_t i = 0; i < model.node_count(); ++i)
    if (model.inv_mass_per_kg[i] > 0.0)
      s.set_position(i, model.rest_position(i) + amp * Vec3(std::sin(3.1 * double(i)), std::cos(1.3 * double(i)),
                                                            std::sin(0.7 * double(i))));
  double worst = 0.0;
  for (int t = 0; t < steps; t += 100) {
    if (!advance(model, s, h, 100)) return INFINITY;
    for (std::size_t i = 0; i < model.node_count(); ++i)
      worst = std::max(worst, (s.position(i) - model.rest_position(i)).norm());
  }
  return worst / amp;
}

class Threshold : public ::testing::TestWithParam<Integrator> {};

TEST_P(Threshold, ChainBoundedBelowAndDivergentAboveDerivedStep) {
  const double m = 1e-3, k = 100.0;
  const Model model = chain(GetParam(), 50, m, k);
  const double hc = critical_step(model);
  EXPECT_NEAR(hc, std::sqrt(m / k), 1e-12);  // sqrt(2 m / sum k) with sum k = 2k
  EXPECT_LT(growth(model, 0.99 * hc, 20000), 50.0);
  EXPECT_GT(growth(model, 1.05 * hc, 20000), 1e3);
}

TEST_P(Threshold, ZeroLengthAnchorSpringBoundIsSharp) {
  // A node held by an isotropic zero-length spring to a fixed anchor, and to a second free node by
  // another zero-length spring: exercises the anchor (diagonal only) and zero-length rows.
  ModelBuilder b;
  b.fix_node(b.add_node({0, 0, 0}, 1.0, Material::myoma));
  b.add_node({0, 0, 0}, 2e-3, Material::myoma);  // at the anchor: the spring's rest state
  b.add_spring({.a = 0, .b = 1, .rest_length_m = 0.0, .stiffness_n_per_m = 300.0, .kind = SpringKind::anchor});
  const Model model = *b.build(raw(GetParam()));
  const double hc = critical_step(model);
  EXPECT_NEAR(hc, 2.0 * std::sqrt(2e-3 / 300.0), 1e-12);  // exact 2/omega for a single node
  EXPECT_LT(growth(model, 0.99 * hc, 20000), 50.0);
  EXPECT_GT(growth(model, 1.05 * hc, 20000), 1e3);
}

INSTANTIATE_TEST_SUITE_P(Integrators, Threshold,
                         ::testing::Values(Integrator::symplectic_euler, Integrator::velocity_verlet),
                         [](const ::testing::TestParamInfo<Integrator>& p) { return std::string(to_string(p.param)); });

TEST(StablePlan, DampingShrinksTheStepAsDerived) {
  const NodeRow row{.stiffness_n_per_m = 400.0, .damping_n_s_per_m = 0.05};
  const double m = 1e-3, alpha = 10.0;
  const double h = critical_step(m, row, alpha);
  // At the bound (R/m) h^2 + 2 h (C/m + alpha) = 4, and the mass that makes h stable inverts it.
  EXPECT_NEAR(row.stiffness_n_per_m / m * h * h + 2 * h * (row.damping_n_s_per_m / m + alpha), 4.0, 1e-9);
  EXPECT_LT(h, critical_step(m, NodeRow{.stiffness_n_per_m = 400.0}, 0.0));
  EXPECT_NEAR(stable_mass(h, row, alpha), m, 1e-12);
}

TEST(StablePlan, DampedThresholdHoldsInSimulation) {
  // One node on a damped anchor spring with mass damping: bounded at 0.99 h_c, divergent at 1.05.
  SolverOptions o = raw(Integrator::symplectic_euler);
  o.mass_damping_per_s = 20.0;
  ModelBuilder b;
  b.fix_node(b.add_node({0, 0, 0}, 1.0, Material::myoma));
  b.add_node({0.003, 0, 0}, 1e-3, Material::myoma);
  b.add_spring({.a = 0, .b = 1, .rest_length_m = 0.003, .stiffness_n_per_m = 200.0, .damping_n_s_per_m = 0.02});
  const Model model = *b.build(o);
  const double hc = critical_step(model);
  EXPECT_LT(growth(model, 0.99 * hc, 20000), 50.0);
  EXPECT_GT(growth(model, 1.05 * hc, 20000), 1e3);
}

TEST(StablePlan, MassScalingRunsStiffNodesAtTheTick) {
  // A stiff node and a soft node: only the stiff one gains mass; both are stable at the substep.
  SolverOptions o;
  o.tick_s = 1e-3;
  o.substeps_per_tick = 1;
  ModelBuilder b;
  b.fix_node(b.add_node({0, 0, 0}, 1.0, Material::myometrium));
  b.add_node({0.002, 0, 0}, 1e-3, Material::myoma);
  b.add_node({-0.002, 0, 0}, 1e-3, Material::polyp);
  b.add_spring({.a = 0, .b = 1, .rest_length_m = 0.002, .stiffness_n_per_m = 1.0e4});  // needs h < 0.63 ms
  b.add_spring({.a = 0, .b = 2, .rest_length_m = 0.002, .stiffness_n_per_m = 1.0});
  const auto model = b.build(o);
  ASSERT_TRUE(model) << model.error().message;
  EXPECT_EQ(model->substeps_per_tick, 1);
  EXPECT_GT(model->step_mass(1), 1e-3 * 2.0);
  EXPECT_DOUBLE_EQ(model->step_mass(2), 1.0 / static_cast<double>(static_cast<float>(1.0 / 1e-3)));
  EXPECT_GT(model->regions[static_cast<std::size_t>(Material::myoma)].max_mass_factor, 2.0);
  EXPECT_EQ(model->regions[static_cast<std::size_t>(Material::polyp)].max_mass_factor, 1.0);
  EXPECT_GE(model->regions[static_cast<std::size_t>(Material::myoma)].substeps_unscaled, 2);
  // Stable: the scaled node's own critical step exceeds the substep.
  EXPECT_GT(critical_step(model->step_mass(1), NodeRow{.stiffness_n_per_m = 1.0e4}, 0.0), model->substep_s);
}

TEST(StablePlan, RejectsTicksOutsideTheRange) {
  ModelBuilder b;
  b.add_node({0, 0, 0}, 1e-3, Material::myoma);
  for (const double tick : {0.1e-3, 3e-3}) {
    SolverOptions o;
    o.tick_s = tick;
    const auto model = b.build(o);
    ASSERT_FALSE(model);
    EXPECT_NE(model.error().message.find("tick_s"), std::string::npos);
  }
}

}  // namespace
}  // namespace hysim::physics
