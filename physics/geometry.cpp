#include "physics/geometry.hpp"

#include <algorithm>
#include <cmath>

namespace hysim::physics {

TrianglePoint closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  // Voronoi regions of the triangle: vertices, edges, face (Ericson 5.1.5).
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return {a, 1, 0, 0};
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return {b, 0, 1, 0};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double v = d1 / (d1 - d3);
    return {a + v * ab, 1 - v, v, 0};
  }
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return {c, 0, 0, 1};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double w = d2 / (d2 - d6);
    return {a + w * ac, 1 - w, 0, w};
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {b + w * (c - b), 0, 1 - w, w};
  }
  const double denom = 1.0 / (va + vb + vc);
  const double v = vb * denom, w = vc * denom;
  return {a + ab * v + ac * w, 1 - v - w, v, w};
}

SegmentPair closest_segments(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1) {
  // Ericson 5.1.9, with the degenerate (point) cases.
  const Vec3 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  constexpr double eps = 1e-18;
  double s = 0.0, t = 0.0;
  if (a <= eps && e <= eps) {
    s = t = 0.0;
  } else if (a <= eps) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= eps) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > eps * a * e ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return {s, t, p0 + s * d1, q0 + t * d2};
}

SegmentTriangle closest_segment_triangle(const Vec3& p0, const Vec3& p1, const Vec3& a, const Vec3& b, const Vec3& c) {
  // Segment through the face: distance 0 at the crossing point.
  const Vec3 n = (b - a).cross(c - a);
  const double s0 = n.dot(p0 - a), s1 = n.dot(p1 - a);
  if ((s0 < 0.0) != (s1 < 0.0) && s0 != s1) {
    const double t = s0 / (s0 - s1);
    const Vec3 x = p0 + t * (p1 - p0);
    const TrianglePoint tp = closest_on_triangle(x, a, b, c);
    if ((tp.point - x).squaredNorm() <= 1e-24) return {x, tp, 0.0};
  }
  // Otherwise the minimum is at an endpoint against the face or at the segment against an edge.
  SegmentTriangle best{p0, {a, 1.0, 0.0, 0.0}, 1e300};
  for (const Vec3* p : {&p0, &p1}) {
    const TrianglePoint tp = closest_on_triangle(*p, a, b, c);
    const double d = (tp.point - *p).norm();
    if (d < best.distance_m) best = {*p, tp, d};
  }
  if ((p1 - p0).squaredNorm() > 0.0) {
    const Vec3* v[3] = {&a, &b, &c};
    for (int e = 0; e < 3; ++e) {
      const SegmentPair sp = closest_segments(p0, p1, *v[e], *v[(e + 1) % 3]);
      const double d = (sp.on_q - sp.on_p).norm();
      if (d < best.distance_m) {
        double w[3] = {0, 0, 0};
        w[e] = 1.0 - sp.t;
        w[(e + 1) % 3] = sp.t;
        best = {sp.on_p, {sp.on_q, w[0], w[1], w[2]}, d};
      }
    }
  }
  return best;
}

}  // namespace hysim::physics
