// The integrators against analytic answers: oscillator period, chain eigenfrequencies, convergence
// order, energy and momentum.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>
#include <vector>

#include "physics/stability.hpp"
#include "physics/step.hpp"

namespace hysim::physics {
namespace {

SolverOptions raw_options(Integrator integrator) {
  SolverOptions o;
  o.integrator = integrator;
  o.mass_scaling = false;
  o.safety = 1.0;
  return o;
}

// Upward zero crossings of samples y_n = y(n h), linearly interpolated [s].
std::vector<double> upward_crossings(const std::vector<double>& y, double h) {
  std::vector<double> t;
  for (std::size_t n = 1; n < y.size(); ++n)
    if (y[n - 1] < 0.0 && y[n] >= 0.0) t.push_back(h * (static_cast<double>(n - 1) + y[n - 1] / (y[n - 1] - y[n])));
  return t;
}

double mean_period(const std::vector<double>& crossings) {
  return (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
}

// Both integrators advance positions like Stormer's x+ - 2x + x- = -(omega h)^2 x, whose discrete
// angular frequency is theta / h with theta = 2 asin(omega h / 2).
double discrete_period(double omega, double h) { return std::numbers::pi * h / std::asin(omega * h / 2.0); }

class PerIntegrator : public ::testing::TestWithParam<Integrator> {};

TEST_P(PerIntegrator, MassOnSpringPeriodMatchesCorrectedAnalytic) {
  const double m = 0.01, k = 100.0, rest = 0.01, omega = std::sqrt(k / m);  // omega = 100 rad/s
  ModelBuilder b;
  b.add_node({0, 0, 0}, 1.0, Material::myoma);
  b.fix_node(0);
  b.add_node({rest, 0, 0}, m, Material::myoma);
  b.add_spring({.a = 0, .b = 1, .rest_length_m = rest, .stiffness_n_per_m = k});
  const auto model = b.build(raw_options(GetParam()));
  ASSERT_TRUE(model) << model.error().message;
  State s = make_state(*model);
  s.set_position(1, {rest + 1e-3, 0, 0});
  const double h = 0.005;  // omega h = 0.5: the integrator's period error is 1 %, ten times the tolerance
  std::vector<double> y;
  for (int n = 0; n < 4000; ++n) {
    y.push_back(s.position(1).x() - rest);
    ASSERT_TRUE(advance(*model, s, h, 1));
  }
  const auto crossings = upward_crossings(y, h);
  ASSERT_GT(crossings.size(), 20u);
  const double measured = mean_period(crossings);
  const double analytic = 2.0 * std::numbers::pi * std::sqrt(m / k);
  EXPECT_NEAR(measured / discrete_period(omega, h), 1.0, 1e-3);
  EXPECT_GT(std::abs(measured / analytic - 1.0), 5e-3);  // the correction is needed at this step
}

TEST_P(PerIntegrator, FixedFixedChainShowsEigenfrequenciesOfMinvK) {
  // Eight masses of different size between two fixed nodes, springs of different stiffness.
  const int n = 8;
  const double spacing = 0.005;
  const double masses[n] = {1.0e-3, 1.4e-3, 0.7e-3, 1.1e-3, 0.9e-3, 1.3e-3, 0.6e-3, 1.2e-3};
  const double ks[n + 1] = {80, 120, 60, 100, 90, 140, 70, 110, 95};
  ModelBuilder b;
  b.fix_node(b.add_node({0, 0, 0}, 1.0, Material::myometrium));
  for (int i = 0; i < n; ++i) b.add_node({spacing * (i + 1), 0, 0}, masses[i], Material::myometrium);
  b.fix_node(b.add_node({spacing * (n + 1), 0, 0}, 1.0, Material::myometrium));
  for (int i = 0; i <= n; ++i)
    b.add_spring({.a = static_cast<std::uint32_t>(i),
                  .b = static_cast<std::uint32_t>(i + 1),
                  .rest_length_m = spacing,
                  .stiffness_n_per_m = ks[i]});
  const auto model = b.build(raw_options(GetParam()));
  ASSERT_TRUE(model) << model.error().message;

  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n, n), M = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    M(i, i) = masses[i];
    K(i, i) = ks[i] + ks[i + 1];
    if (i + 1 < n) K(i, i + 1) = K(i + 1, i) = -ks[i + 1];
  }
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(K, M);
  const double omega_max = std::sqrt(eig.eigenvalues()(n - 1));
  const double h = 0.1 / omega_max;
  for (int mode = 0; mode < n; ++mode) {
    const double omega = std::sqrt(eig.eigenvalues()(mode));
    const Eigen::VectorXd phi = eig.eigenvectors().col(mode);
    State s = make_state(*model);
    const double amp = 2e-4 / phi.cwiseAbs().maxCoeff();
    for (int i = 0; i < n; ++i)
      s.set_position(static_cast<std::size_t>(i + 1), {spacing * (i + 1) + amp * phi(i), 0, 0});
    std::vector<double> q;  // modal coordinate phi^T M u
    const int steps = static_cast<int>(30.0 * 2.0 * std::numbers::pi / omega / h);
    for (int t = 0; t < steps; ++t) {
      double sum = 0.0;
      for (int i = 0; i < n; ++i)
        sum += phi(i) * masses[i] * (s.position(static_cast<std::size_t>(i + 1)).x() - spacing * (i + 1));
      q.push_back(sum);
      ASSERT_TRUE(advance(*model, s, h, 1));
    }
    const auto crossings = upward_crossings(q, h);
    ASSERT_GT(crossings.size(), 10u) << "mode " << mode;
    const double measured_omega = 2.0 * std::numbers::pi / mean_period(crossings);
    const double expected_omega = 2.0 * std::numbers::pi / discrete_period(omega, h);
    EXPECT_NEAR(measured_omega / expected_omega, 1.0, 0.01) << "mode " << mode;
    EXPECT_NEAR(measured_omega / omega, 1.0, 0.01) << "mode " << mode;  // small step: close to exact as well
  }
}

// Elastic pendulum in a plane under gravity, reference by classical RK4 in double at a tiny step.
struct Pendulum {
  double m = 0.02, k = 40.0, rest = 0.02, g = 9.81;
  Eigen::Vector4d rhs(const Eigen::Vector4d& y) const {
    const Eigen::Vector2d x = y.head<2>();
    const double len = x.norm();
    const Eigen::Vector2d a = -k / m * (len - rest) / len * x + Eigen::Vector2d(0, -g);
    return {y(2), y(3), a(0), a(1)};
  }
  Eigen::Vector2d reference(const Eigen::Vector2d& x0, double t_end) const {
    Eigen::Vector4d y(x0(0), x0(1), 0, 0);
    const int steps = 200000;
    const double h = t_end / steps;
    for (int i = 0; i < steps; ++i) {
      const Eigen::Vector4d k1 = rhs(y), k2 = rhs(y + 0.5 * h * k1), k3 = rhs(y + 0.5 * h * k2), k4 = rhs(y + h * k3);
      y += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    return y.head<2>();
  }
};

double pendulum_error(Integrator integrator, double h, double t_end) {
  const Pendulum p;
  SolverOptions o = raw_options(integrator);
  o.gravity_m_s2 = Vec3(0, -p.g, 0);
  ModelBuilder b;
  b.fix_node(b.add_node({0, 0, 0}, 1.0, Material::polyp));
  b.add_node({0.012, -0.018, 0}, p.m, Material::polyp);
  b.add_spring({.a = 0, .b = 1, .rest_length_m = p.rest, .stiffness_n_per_m = p.k});
  const auto model = b.build(o);
  State s = make_state(*model);
  const auto steps = static_cast<std::size_t>(std::lround(t_end / h));
  EXPECT_TRUE(advance(*model, s, h, steps));
  const Eigen::Vector2d ref = p.reference({0.012, -0.018}, t_end);
  return (Eigen::Vector2d(s.position(1).x(), s.position(1).y()) - ref).norm();
}

TEST(Convergence, SymplecticEulerIsFirstOrder) {
  const double e1 = pendulum_error(Integrator::symplectic_euler, 1e-3, 0.25);
  const double e2 = pendulum_error(Integrator::symplectic_euler, 0.5e-3, 0.25);
  const double e3 = pendulum_error(Integrator::symplectic_euler, 0.25e-3, 0.25);
  EXPECT_NEAR(std::log2(e1 / e2), 1.0, 0.15);
  EXPECT_NEAR(std::log2(e2 / e3), 1.0, 0.15);
}

TEST(Convergence, VelocityVerletIsSecondOrder) {
  const double e1 = pendulum_error(Integrator::velocity_verlet, 1e-3, 0.25);
  const double e2 = pendulum_error(Integrator::velocity_verlet, 0.5e-3, 0.25);
  const double e3 = pendulum_error(Integrator::velocity_verlet, 0.25e-3, 0.25);
  EXPECT_NEAR(std::log2(e1 / e2), 2.0, 0.2);
  EXPECT_NEAR(std::log2(e2 / e3), 2.0, 0.2);
}

// A free-floating cube of eight nodes, every pair joined (28 springs), spinning and vibrating.
Model relaxed_cube(Integrator integrator, double damping) {
  ModelBuilder b;
  const double h = 0.004;
  std::vector<Vec3> p;
  for (int i = 0; i < 8; ++i) {
    p.push_back({h * (i & 1), h * ((i >> 1) & 1), h * ((i >> 2) & 1)});
    b.add_node(p.back(), 1e-3 * (1.0 + 0.1 * i), Material::myoma);
  }
  for (std::uint32_t i = 0; i < 8; ++i)
    for (std::uint32_t j = i + 1; j < 8; ++j)
      b.add_spring({.a = i,
                    .b = j,
                    .rest_length_m = (p[i] - p[j]).norm(),
                    .stiffness_n_per_m = 50.0 + 5.0 * (i + j),
                    .damping_n_s_per_m = damping});
  auto m = b.build(raw_options(integrator));
  EXPECT_TRUE(m) << m.error().message;
  return std::move(*m);
}

void perturb(State& s) {
  for (std::size_t i = 0; i < s.node_count(); ++i) {
    const double phase = 1.7 * static_cast<double>(i);
    s.set_position(i, s.position(i) + 3e-4 * Vec3(std::sin(phase), std::cos(2 * phase), std::sin(3 * phase)));
    s.set_velocity(i, Vec3(0.02 * std::cos(phase), 0.01 + 0.015 * std::sin(phase), -0.01));
  }
}

TEST_P(PerIntegrator, UndampedEnergyStaysBoundedOverAMillionSteps) {
  const Model model = relaxed_cube(GetParam(), 0.0);
  State s = make_state(model);
  perturb(s);
  // No net drift: float positions keep their resolution near the origin (as tissue does, anchored).
  const Vec3 drift = momentum(model, s) / (1e-3 * (8.0 + 0.1 * 28.0));
  for (std::size_t i = 0; i < 8; ++i) s.set_velocity(i, s.velocity(i) - drift);
  const double h = 0.05 * critical_step(model);
  const double e0 = energy(model, s);
  double worst = 0.0, first = 0.0, last = 0.0;
  const int samples = 1000, per_sample = 1000;  // 10^6 steps
  for (int i = 0; i < samples; ++i) {
    ASSERT_TRUE(advance(model, s, h, per_sample));
    const double e = energy(model, s);
    worst = std::max(worst, std::abs(e - e0) / e0);
    if (i < 100) first += e / 100.0;
    if (i >= samples - 100) last += e / 100.0;
  }
  const double bound = GetParam() == Integrator::velocity_verlet ? 0.01 : 0.1;  // O(h^2) vs O(h) shadow energy
  EXPECT_LT(worst, bound);
  EXPECT_LT(std::abs(last - first) / e0, 2e-3) << "energy drifts";
}

TEST_P(PerIntegrator, MomentumConservedWithoutExternalForces) {
  const Model model = relaxed_cube(GetParam(), 0.02);  // dashpots are internal forces too
  State s = make_state(model);
  perturb(s);
  const Vec3 p0 = momentum(model, s);
  ASSERT_TRUE(advance(model, s, 0.3 * critical_step(model), 20000));
  EXPECT_LT((momentum(model, s) - p0).norm(), 1e-4 * p0.norm());
}

INSTANTIATE_TEST_SUITE_P(Integrators, PerIntegrator,
                         ::testing::Values(Integrator::symplectic_euler, Integrator::velocity_verlet),
                         [](const ::testing::TestParamInfo<Integrator>& p) { return std::string(to_string(p.param)); });

}  // namespace
}  // namespace hysim::physics
