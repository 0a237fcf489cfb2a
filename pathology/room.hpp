// Room for a myoma of clinical size: before its hole is cut, the organ around the placement gives
// way, as a uterus carrying a large submucous myoma does. Three maps deform the whole work mesh
// (lining and outer wall together, so the wall keeps its thickness and the uterus grows):
//   flatten  the wall under the base is drawn toward the base plane (a stiff myoma's base is flat),
//   push     the wall in front of the myoma moves away along its axis (the opposite wall gives way),
//   widen    the walls beside it move outwards from its axis (the cavity takes its width).
// Each map moves a point only along one fibre (a line parallel to the axis; a ray from the axis
// within a plane across it) and monotonically along that fibre, so each is a bijection of space that
// keeps orientation: a closed, oriented organ without self-intersections stays one (up to its
// straight triangles, which the fusion's local check verifies). docs/fusion.md has the derivation.
#pragma once

#include <Eigen/Core>
#include <string>

#include "base/expected.hpp"
#include "pathology/designer.hpp"
#include "pathology/fusion.hpp"

namespace hysim::pathology {

//! The hole a pathology's base needs, as make_room sees it (the fusion's plan).
struct RoomRequest {
  Eigen::Matrix3d frame;      //!< columns ex, ey, ez: the pathology's frame at the placement
  double hole_semi_axis_a_m;  //!< [m] removed ellipse along ex
  double hole_semi_axis_b_m;  //!< [m] removed ellipse along ey
  double rim_spacing_m;       //!< [m] the pathology's rim spacing
};

//! What make_room did.
struct RoomOutcome {
  double base_level_m = 0.0;    //!< [m] the base plane's height along the axis from the origin point
  double flattened_m = 0.0;     //!< [m] largest height of the base area over that plane before
  double pushed_m = 0.0;        //!< [m] total axial push of the wall in front of the myoma
  double widened_m = 0.0;       //!< [m] total outward push of the walls beside it
  int rounds = 0;               //!< push/widen rounds
  double largest_move_m = 0.0;  //!< [m] largest displacement of any organ vertex
};

//! Free room the myoma keeps to the cavity wall: in front of its top (the fusion's 90 % rule) and
//! beside it.
double room_top_clearance_m(double height_m);
double room_side_clearance_m(double diameter_m);

//! Deforms `work` so that the myoma `path` standing at `place` (base plane at the mean level of the
//! wall around its hole) has its clearances to the cavity wall. Earlier pathologies and the
//! external os must not move: a place whose room would move them fails with does_not_fit, as does
//! a push beyond what an enlarged uterus takes (kMaxRoomPushM).
Expected<RoomOutcome> make_room(WorkMesh& work, const Pathology& path, const Placement& place,
                                const RoomRequest& request, const std::string& what);

//! The largest axial or lateral push make_room gives a myoma [m].
inline constexpr double kMaxRoomPushM = 0.060;

}  // namespace hysim::pathology
