// Bending a designed polyp along the cavity (issue #17; paper section 4, Table 1: a soft polyp is
// "deformed according to the uterine cavity's shape"). A polyp that does not stand straight in
// front of its wall gets a curved skeleton that follows the free room of the cavity, found with rays
// on the scene mesh, and its rings ride along; the polyp collision step then resolves what still
// touches the wall. docs/fusion.md, "Bending a polyp along the cavity".
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <functional>
#include <vector>

#include "pathology/designer.hpp"
#include "pathology/mesh.hpp"

namespace hysim::pathology {

//! The polyp's centreline C(s) in its local frame (socket centre at the origin, axis +z at s = 0),
//! s the arc length: steps of `step_m`, each an arc of constant curvature (zero: straight).
struct BendPath {
  struct Step {
    Vec3 start_m = Vec3::Zero();                          //!< [m] C at the step's start
    Eigen::Matrix3d frame = Eigen::Matrix3d::Identity();  //!< columns N1, N2, T at the start
    double curvature_per_m = 0.0;                         //!< [1/m] 0: straight
    Vec3 towards = Vec3::UnitX();                         //!< unit, normal to T: the turn's direction
    //! [m] free room from the step's end across the tangent along +N1, +N2, -N1, -N2 (finite: the
    //! step is enclosed by the cavity)
    std::array<double, 4> across_m = {0, 0, 0, 0};
  };
  double step_m = 0.0;             //!< [m] arc length of every step
  double start_m = 0.0;            //!< [m] the centreline is straight (the identity) up to here
  std::vector<Step> steps;         //!< from s = 0; the last step's end is the path's end
  double free_length_m = 0.0;      //!< [m] arc length the centreline ran free of the wall (>= the polyp's
                                   //!< length when it fits)
  Vec3 first_turn = Vec3::Zero();  //!< unit direction of the first turn (zero: none)
  double turn_rad = 0.0;           //!< [rad] angle between the tangents at the socket and at the end

  //! The centreline point and its frame (columns N1, N2, T) at arc length s; straight beyond the end.
  Eigen::Matrix3d frame_at(double s_m, Vec3& centre_m) const;
};

//! First wall hit of a ray in the polyp's local frame: the distance along the unit direction, or
//! infinity when the ray leaves the scene (out of the external os).
using LocalRay = std::function<double(const Vec3& origin_m, const Vec3& direction)>;

//! Plans the centreline of `polyp` (designed in its local frame) from the socket: straight while the
//! room ahead holds the rest of the polyp, else turning toward the direction with the most free room
//! (rays within 90 degrees of the tangent, at most 120 degrees from the wall normal; the room counted
//! up to what the rest of the polyp needs and weighted up to 1.5 x toward `down`, the unit direction
//! toward the external os in the local frame: zero for none), never tighter than 1.3 x the polyp's
//! local radius so that no ring folds. It stops where the polyp's front would reach the wall, where
//! it would leave the organ, or where it would meet its own earlier part: `free_length_m` is then
//! shorter than the polyp.
BendPath plan_bend(const LocalRay& ray, const Pathology& polyp, const Vec3& down);

//! The polyp deformed along the path: each surface and skeleton point (x, y, z) goes to
//! C(z) + (o1 + f1 x) N1(z) + (o2 + f2 y) N2(z) (points below `start_m` stay bit for bit): o centres
//! the cross-section between the walls across the path, f fits it to the room there (a squeeze on
//! one axis widens the other, up to its room, keeping the area; never below 0.35), both smoothed
//! along s and ramped in over 2 mm from the start. The bent shape is the polyp's rest shape: model
//! rest positions and every spring's rest length are those of the bent shape.
Pathology bend_along(const Pathology& polyp, const BendPath& path);

}  // namespace hysim::pathology
