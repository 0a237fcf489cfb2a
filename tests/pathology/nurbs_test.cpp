// NURBS evaluation against exact analytic curves: rational quadratic circles, Bernstein-form
// Bézier curves of several degrees, and finite-difference derivatives.
#include "pathology/nurbs.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace hysim::pathology {
namespace {

constexpr double kPi = std::numbers::pi;

// The classic 9-point full circle (Piegl & Tiller, Fig. 7.16): degree 2, weights 1, sqrt(2)/2.
NurbsCurve unit_circle(double radius, Vec2 centre) {
  const double w = std::sqrt(0.5);
  std::vector<Vec2> p = {{1, 0}, {1, 1}, {0, 1}, {-1, 1}, {-1, 0}, {-1, -1}, {0, -1}, {1, -1}, {1, 0}};
  for (Vec2& q : p) q = centre + radius * q;
  auto c = NurbsCurve::create(2, p, {1, w, 1, w, 1, w, 1, w, 1}, {0, 0, 0, 0.25, 0.25, 0.5, 0.5, 0.75, 0.75, 1, 1, 1});
  EXPECT_TRUE(c.has_value());
  return *c;
}

TEST(Nurbs, RationalQuadraticReproducesACircleTo1e12) {
  const Vec2 centre(0.3, -1.7);
  const double radius = 2.5;
  const NurbsCurve circle = unit_circle(radius, centre);
  double worst = 0.0;
  for (int k = 0; k <= 10000; ++k) {
    const Vec2 p = circle.evaluate(k / 10000.0);
    worst = std::max(worst, std::abs((p - centre).norm() - radius) / radius);
  }
  EXPECT_LT(worst, 1e-12);
  // Quarter points are the control points on the circle.
  EXPECT_NEAR((circle.evaluate(0.25) - (centre + Vec2(0, radius))).norm(), 0.0, 1e-14);
  EXPECT_NEAR((circle.evaluate(0.5) - (centre + Vec2(-radius, 0))).norm(), 0.0, 1e-14);
}

TEST(Nurbs, ArcOfAnyAngleFromOneRationalSegmentIsExact) {
  // One segment of sweep theta: P1 at distance 1/cos(theta/2), weight cos(theta/2); the point at
  // t = 1/2 is the arc's midpoint.
  for (double theta : {0.1, 0.5, 1.0, kPi / 2, 2.0, 2.5}) {
    const double h = 0.5 * theta;
    auto c = NurbsCurve::clamped_uniform(
        2, {{1, 0}, {std::cos(h) / std::cos(h), std::sin(h) / std::cos(h)}, {std::cos(theta), std::sin(theta)}},
        {1, std::cos(h), 1});
    ASSERT_TRUE(c.has_value());
    for (int k = 0; k <= 200; ++k) EXPECT_NEAR(c->evaluate(k / 200.0).norm(), 1.0, 1e-13) << theta;
    EXPECT_NEAR(c->evaluate(0.5).x(), std::cos(h), 1e-13);
    EXPECT_NEAR(c->evaluate(0.5).y(), std::sin(h), 1e-13);
  }
}

double binomial(int n, int k) {
  double r = 1.0;
  for (int i = 1; i <= k; ++i) r = r * (n - k + i) / i;
  return r;
}

TEST(Nurbs, ClampedWithoutInteriorKnotsIsTheBernsteinBezierCurve) {
  for (int degree : {1, 2, 3, 5, 7}) {
    std::vector<Vec2> p;
    for (int i = 0; i <= degree; ++i) p.emplace_back(std::cos(1.3 * i) + i, std::sin(0.7 * i * i));
    auto c = NurbsCurve::clamped_uniform(degree, p);
    ASSERT_TRUE(c.has_value());
    for (int k = 0; k <= 50; ++k) {
      const double t = k / 50.0;
      Vec2 b = Vec2::Zero();
      for (int i = 0; i <= degree; ++i)
        b += binomial(degree, i) * std::pow(t, i) * std::pow(1 - t, degree - i) * p[static_cast<std::size_t>(i)];
      EXPECT_NEAR((c->evaluate(t) - b).norm(), 0.0, 1e-12) << "degree " << degree << " t " << t;
    }
  }
}

TEST(Nurbs, InterpolatesEndsAndDerivativeMatchesFiniteDifferences) {
  std::vector<Vec2> p = {{0, 0}, {1, 2}, {3, 3}, {4, 1}, {6, 2}, {7, 0}};
  auto c = NurbsCurve::create(3, p, {1, 2, 0.5, 1.5, 1, 1}, {0, 0, 0, 0, 0.3, 0.7, 1, 1, 1, 1});
  ASSERT_TRUE(c.has_value());
  EXPECT_NEAR((c->evaluate(0.0) - p.front()).norm(), 0.0, 1e-15);
  EXPECT_NEAR((c->evaluate(1.0) - p.back()).norm(), 0.0, 1e-15);
  for (double t : {0.05, 0.2, 0.31, 0.5, 0.69, 0.9}) {
    const double h = 1e-6;
    const Vec2 fd = (c->evaluate(t + h) - c->evaluate(t - h)) / (2 * h);
    EXPECT_NEAR((c->derivative(t) - fd).norm() / fd.norm(), 0.0, 1e-7) << t;
  }
  // Circle: the derivative is tangent, perpendicular to the radius.
  const NurbsCurve circle = unit_circle(1.0, Vec2::Zero());
  for (double t : {0.1, 0.33, 0.6, 0.8}) EXPECT_NEAR(circle.derivative(t).dot(circle.evaluate(t)), 0.0, 1e-12);
}

TEST(Nurbs, RejectsInvalidDefinitions) {
  const std::vector<Vec2> p = {{0, 0}, {1, 1}, {2, 0}};
  EXPECT_FALSE(NurbsCurve::create(0, p, {1, 1, 1}, {0, 1, 1}).has_value());
  EXPECT_FALSE(NurbsCurve::create(3, p, {1, 1, 1}, {0, 0, 0, 0, 1, 1, 1}).has_value());  // too few points
  EXPECT_FALSE(NurbsCurve::create(2, p, {1, 1}, {0, 0, 0, 1, 1, 1}).has_value());        // weights
  EXPECT_FALSE(NurbsCurve::create(2, p, {1, -1, 1}, {0, 0, 0, 1, 1, 1}).has_value());    // negative weight
  EXPECT_FALSE(NurbsCurve::create(2, p, {1, 0, 1}, {0, 0, 0, 1, 1, 1}).has_value());     // zero weight
  EXPECT_FALSE(NurbsCurve::create(2, p, {1, 1, 1}, {0, 0, 0, 1, 1}).has_value());        // knot count
  EXPECT_FALSE(NurbsCurve::create(2, p, {1, 1, 1}, {0, 0, 0.1, 1, 1, 1}).has_value());   // not clamped
  EXPECT_FALSE(NurbsCurve::create(2, {{0, 0}, {1, 1}, {2, 0}, {3, 1}}, {1, 1, 1, 1}, {0, 0, 0, 0.6, 0.5, 1, 1})
                   .has_value());  // decreasing
  EXPECT_FALSE(NurbsCurve::create(2, {{0, 0}, {NAN, 1}, {2, 0}}, {1, 1, 1}, {0, 0, 0, 1, 1, 1}).has_value());
  EXPECT_TRUE(NurbsCurve::create(2, p, {1, 1, 1}, {0, 0, 0, 1, 1, 1}).has_value());
}

}  // namespace
}  // namespace hysim::pathology
