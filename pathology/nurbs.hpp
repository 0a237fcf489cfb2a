// Planar NURBS curves (rational, clamped knot vector, any degree), evaluated with de Boor's
// algorithm in homogeneous coordinates (Piegl & Tiller, The NURBS Book, A4.1).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "base/expected.hpp"

namespace hysim::pathology {

using Vec2 = Eigen::Vector2d;

class NurbsCurve {
 public:
  //! Checks sizes, weights (> 0), knots (non-decreasing, clamped: degree+1 equal ends, domain [0, 1]).
  static Expected<NurbsCurve> create(int degree, std::vector<Vec2> control_points, std::vector<double> weights,
                                     std::vector<double> knots);
  //! A clamped curve with knots spread uniformly over [0, 1] (all weights 1 if `weights` is empty).
  static Expected<NurbsCurve> clamped_uniform(int degree, std::vector<Vec2> control_points,
                                              std::vector<double> weights = {});

  //! The point at parameter t in [0, 1] (clamped to the domain).
  Vec2 evaluate(double t) const;
  //! First derivative dC/dt at t (quotient rule on the homogeneous curve).
  Vec2 derivative(double t) const;

  int degree() const { return degree_; }
  const std::vector<Vec2>& control_points() const { return points_; }
  const std::vector<double>& weights() const { return weights_; }
  const std::vector<double>& knots() const { return knots_; }

 private:
  NurbsCurve() = default;
  std::size_t find_span(double t) const;
  // Homogeneous point (w x, w y, w) at t, and its derivative.
  Eigen::Vector3d homogeneous(double t) const;
  Eigen::Vector3d homogeneous_derivative(double t) const;

  int degree_ = 0;
  std::vector<Vec2> points_;
  std::vector<double> weights_;
  std::vector<double> knots_;
};

}  // namespace hysim::pathology
