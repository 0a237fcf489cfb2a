#include "pathology/nurbs.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace hysim::pathology {

Expected<NurbsCurve> NurbsCurve::create(int degree, std::vector<Vec2> control_points, std::vector<double> weights,
                                        std::vector<double> knots) {
  const auto n = control_points.size();
  if (degree < 1) return fail("NURBS: degree must be >= 1, got " + std::to_string(degree));
  const auto p = static_cast<std::size_t>(degree);
  if (n < p + 1)
    return fail("NURBS: degree " + std::to_string(degree) + " needs at least " + std::to_string(p + 1) +
                " control points, got " + std::to_string(n));
  if (weights.size() != n) return fail("NURBS: one weight per control point expected");
  if (knots.size() != n + p + 1)
    return fail("NURBS: " + std::to_string(n + p + 1) + " knots expected, got " + std::to_string(knots.size()));
  for (double w : weights)
    if (!(w > 0.0) || !std::isfinite(w)) return fail("NURBS: weights must be finite and > 0");
  for (const Vec2& q : control_points)
    if (!q.allFinite()) return fail("NURBS: control points must be finite");
  for (std::size_t i = 1; i < knots.size(); ++i)
    if (!(knots[i] >= knots[i - 1]) || !std::isfinite(knots[i])) return fail("NURBS: knots must be non-decreasing");
  for (std::size_t i = 0; i <= p; ++i)
    if (knots[i] != 0.0 || knots[knots.size() - 1 - i] != 1.0)
      return fail("NURBS: knot vector must be clamped on [0, 1] (degree+1 zeros and ones)");
  for (std::size_t i = 1; i + 1 < n; ++i)
    if (knots[i + p] == knots[i]) return fail("NURBS: interior knot multiplicity exceeds the degree");
  NurbsCurve curve;
  curve.degree_ = degree;
  curve.points_ = std::move(control_points);
  curve.weights_ = std::move(weights);
  curve.knots_ = std::move(knots);
  return curve;
}

Expected<NurbsCurve> NurbsCurve::clamped_uniform(int degree, std::vector<Vec2> control_points,
                                                 std::vector<double> weights) {
  const auto n = control_points.size();
  if (weights.empty()) weights.assign(n, 1.0);
  if (degree < 1 || n < static_cast<std::size_t>(degree) + 1)
    return create(degree, std::move(control_points), std::move(weights), {});
  const auto p = static_cast<std::size_t>(degree);
  std::vector<double> knots(n + p + 1, 0.0);
  const std::size_t interior = n - p - 1;
  for (std::size_t i = 0; i < interior; ++i)
    knots[p + 1 + i] = static_cast<double>(i + 1) / static_cast<double>(interior + 1);
  for (std::size_t i = n; i < n + p + 1; ++i) knots[i] = 1.0;
  return create(degree, std::move(control_points), std::move(weights), std::move(knots));
}

// The span index k with knots[k] <= t < knots[k+1] (t = 1 maps to the last non-empty span).
std::size_t NurbsCurve::find_span(double t) const {
  const auto p = static_cast<std::size_t>(degree_);
  const std::size_t n = points_.size() - 1;
  if (t >= knots_[n + 1]) return n;
  if (t <= knots_[p]) return p;
  const auto it = std::upper_bound(knots_.begin() + static_cast<std::ptrdiff_t>(p),
                                   knots_.begin() + static_cast<std::ptrdiff_t>(n + 1), t);
  return static_cast<std::size_t>(it - knots_.begin()) - 1;
}

Eigen::Vector3d NurbsCurve::homogeneous(double t) const {
  t = std::clamp(t, 0.0, 1.0);
  const auto p = static_cast<std::size_t>(degree_);
  const std::size_t k = find_span(t);
  // de Boor on the weighted points P_i^w = (w x, w y, w).
  Eigen::Vector3d d[32];
  std::vector<Eigen::Vector3d> heap;
  Eigen::Vector3d* work = d;
  if (p + 1 > 32) {
    heap.resize(p + 1);
    work = heap.data();
  }
  for (std::size_t j = 0; j <= p; ++j) {
    const std::size_t i = j + k - p;
    work[j] = Eigen::Vector3d(weights_[i] * points_[i].x(), weights_[i] * points_[i].y(), weights_[i]);
  }
  for (std::size_t r = 1; r <= p; ++r)
    for (std::size_t j = p; j >= r; --j) {
      const std::size_t i = j + k - p;
      const double denom = knots_[i + p + 1 - r] - knots_[i];
      const double alpha = denom > 0.0 ? (t - knots_[i]) / denom : 0.0;
      work[j] = (1.0 - alpha) * work[j - 1] + alpha * work[j];
    }
  return work[p];
}

Eigen::Vector3d NurbsCurve::homogeneous_derivative(double t) const {
  // The derivative of a degree-p B-spline is a degree-(p-1) B-spline with control points
  // Q_i = p (P_{i+1} - P_i) / (u_{i+p+1} - u_{i+1}) on the knots without their end copies.
  t = std::clamp(t, 0.0, 1.0);
  const auto p = static_cast<std::size_t>(degree_);
  const std::size_t k = find_span(t);
  std::vector<Eigen::Vector3d> q(p);
  auto hp = [&](std::size_t i) {
    return Eigen::Vector3d(weights_[i] * points_[i].x(), weights_[i] * points_[i].y(), weights_[i]);
  };
  for (std::size_t j = 0; j < p; ++j) {
    const std::size_t i = j + k - p;  // Q_i uses P_i, P_{i+1}
    const double denom = knots_[i + p + 1] - knots_[i + 1];
    q[j] =
        denom > 0.0 ? Eigen::Vector3d(static_cast<double>(p) * (hp(i + 1) - hp(i)) / denom) : Eigen::Vector3d::Zero();
  }
  if (p == 1) return q[0];
  // de Boor for degree p-1 on knots u_{i+1}.
  const std::size_t pd = p - 1;
  for (std::size_t r = 1; r <= pd; ++r)
    for (std::size_t j = pd; j >= r; --j) {
      const std::size_t i = j + k - p;  // index of Q
      const double lo = knots_[i + 1];
      const double hi = knots_[i + 1 + pd + 1 - r];
      const double alpha = hi > lo ? (t - lo) / (hi - lo) : 0.0;
      q[j] = (1.0 - alpha) * q[j - 1] + alpha * q[j];
    }
  return q[pd];
}

Vec2 NurbsCurve::evaluate(double t) const {
  const Eigen::Vector3d h = homogeneous(t);
  return {h.x() / h.z(), h.y() / h.z()};
}

Vec2 NurbsCurve::derivative(double t) const {
  const Eigen::Vector3d a = homogeneous(t);
  const Eigen::Vector3d da = homogeneous_derivative(t);
  const Vec2 c(a.x() / a.z(), a.y() / a.z());
  return (Vec2(da.x(), da.y()) - da.z() * c) / a.z();
}

}  // namespace hysim::pathology
