// The width profile of a pathology (paper section 3): a planar NURBS curve C(t) = (rho, z), t in
// [0, 1], from the socket on Σ (t = 0) to the tip on the axis (t = 1, rho = 0), built from the
// physician's parameters. rho is the radius along x [m]; the ring at z has semi-axes rho and
// aspect_y · rho (elliptical polyps; 1 for myomas).
#pragma once

#include "pathology/designer.hpp"
#include "pathology/nurbs.hpp"

namespace hysim::pathology {

struct Profile {
  NurbsCurve curve;        //!< (rho [m], z [m])
  double aspect_y = 1.0;   //!< y semi-axis / x semi-axis of every ring [-]
  double height_m = 0.0;   //!< [m] z of the tip
  double max_rho_m = 0.0;  //!< [m] largest rho of the curve
  //! Myomas: the sphere the body lies on (centre on the axis) and the parameter where it starts.
  double sphere_radius_m = 0.0;
  double sphere_center_z_m = 0.0;
  double sphere_start_t = 1.0;
  //! Pedunculated designs: the parameter up to which the curve is the straight stalk rho = stalk_rho_m.
  double stalk_end_t = 0.0;
  double stalk_rho_m = 0.0;
};

//! Control points from validated parameters (after with_defaults); profile.cpp documents the designs.
Expected<Profile> design_profile(const PathologyParams& params);

}  // namespace hysim::pathology
