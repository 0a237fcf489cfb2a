#include "haptics/falcon_kinematics.hpp"

#include <cmath>

namespace hysim::haptics {
namespace {

Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 add(const Vec3& a, const Vec3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
Vec3 mul(const Vec3& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

// Elbow of arm i, shifted inwards by the effector radius so the effector reduces to a point.
Vec3 elbow(const DeltaGeometry& g, int i, double theta) {
  const double radial = g.base_radius_m - g.effector_radius_m + g.upper_arm_m * std::cos(theta);
  const double phi = g.arm_angle_rad[static_cast<std::size_t>(i)];
  return {radial * std::cos(phi), radial * std::sin(phi), g.upper_arm_m * std::sin(theta)};
}

}  // namespace

bool delta_forward(const DeltaGeometry& g, const Vec3& theta, Vec3& position) {
  // Intersection of three spheres (radius = forearm) around the shifted elbows (trilateration).
  const Vec3 p1 = elbow(g, 0, theta[0]), p2 = elbow(g, 1, theta[1]), p3 = elbow(g, 2, theta[2]);
  const Vec3 d21 = sub(p2, p1);
  const double d = std::sqrt(dot(d21, d21));
  if (!(d > 0.0)) return false;
  const Vec3 ex = mul(d21, 1.0 / d);
  const Vec3 d31 = sub(p3, p1);
  const double i = dot(ex, d31);
  Vec3 ey = sub(d31, mul(ex, i));
  const double ey_n = std::sqrt(dot(ey, ey));
  if (!(ey_n > 0.0)) return false;
  ey = mul(ey, 1.0 / ey_n);
  Vec3 ez = cross(ex, ey);
  const double j = dot(ey, d31);
  const double r = g.forearm_m;
  const double x = d / 2.0;  // equal radii: (r^2 - r^2 + d^2) / 2d
  const double y = (i * i + j * j) / (2.0 * j) - (i / j) * x;
  const double z2 = r * r - x * x - y * y;
  if (z2 < 0.0) return false;
  // The solution on the +z side of the base (the effector hangs away from the motors).
  if (ez[2] < 0.0) ez = mul(ez, -1.0);
  position = add(add(p1, mul(ex, x)), add(mul(ey, y), mul(ez, std::sqrt(z2))));
  return std::isfinite(position[0]) && std::isfinite(position[1]) && std::isfinite(position[2]);
}

bool delta_inverse(const DeltaGeometry& g, const Vec3& p, Vec3& theta) {
  for (int k = 0; k < 3; ++k) {
    // In the arm's plane: x radial, y tangential. Solve A cos(t) + B sin(t) = C for the arm angle.
    const double phi = g.arm_angle_rad[static_cast<std::size_t>(k)];
    const double px = p[0] * std::cos(phi) + p[1] * std::sin(phi) - (g.base_radius_m - g.effector_radius_m);
    const double py = -p[0] * std::sin(phi) + p[1] * std::cos(phi);
    const double pz = p[2];
    const double la = g.upper_arm_m, lb = g.forearm_m;
    const double a = 2.0 * la * px, b = 2.0 * la * pz;
    const double c = px * px + py * py + pz * pz + la * la - lb * lb;
    const double n = std::sqrt(a * a + b * b);
    if (!(n > 0.0) || std::fabs(c) > n) return false;
    // Of the two elbow configurations, the one with the elbow outside (larger radial reach).
    const double base = std::atan2(b, a), spread = std::acos(c / n);
    const double t1 = base - spread, t2 = base + spread;
    theta[static_cast<std::size_t>(k)] = std::cos(t1) >= std::cos(t2) ? t1 : t2;
  }
  return true;
}

bool delta_torques(const DeltaGeometry& g, const Vec3& theta, const Vec3& force_n, Vec3& torque_nm) {
  // J column k = dP/dtheta_k by central differences of the forward kinematics; tau_k = J_k . F.
  constexpr double h = 1e-6;  // [rad]
  for (int k = 0; k < 3; ++k) {
    Vec3 plus = theta, minus = theta;
    plus[static_cast<std::size_t>(k)] += h;
    minus[static_cast<std::size_t>(k)] -= h;
    Vec3 pp{}, pm{};
    if (!delta_forward(g, plus, pp) || !delta_forward(g, minus, pm)) return false;
    torque_nm[static_cast<std::size_t>(k)] = dot(mul(sub(pp, pm), 1.0 / (2.0 * h)), force_n);
  }
  return true;
}

}  // namespace hysim::haptics
