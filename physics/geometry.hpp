// Closest-point queries between points, segments and triangles (Ericson, Real-Time Collision
// Detection, 5.1.5 and 5.1.9), in double precision: the narrow phase of tool and pathology contact.
#pragma once

#include "physics/model.hpp"

namespace hysim::physics {

//! Closest point on triangle abc to p, with its barycentric weights (wa + wb + wc = 1).
struct TrianglePoint {
  Vec3 point;
  double wa, wb, wc;
};
TrianglePoint closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

//! Closest points between segments p0p1 and q0q1: parameters s, t in [0, 1].
struct SegmentPair {
  double s, t;
  Vec3 on_p, on_q;
};
SegmentPair closest_segments(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1);

//! Closest points between segment p0p1 (a point when p0 == p1) and triangle abc.
struct SegmentTriangle {
  Vec3 on_segment;
  TrianglePoint on_triangle;
  double distance_m;
};
SegmentTriangle closest_segment_triangle(const Vec3& p0, const Vec3& p1, const Vec3& a, const Vec3& b, const Vec3& c);

}  // namespace hysim::physics
