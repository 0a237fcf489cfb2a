// Force-displacement curve of a tissue as the device feels it: a sphere tool is pressed into the
// surface in steps, each held until the tissue settles, and the device force is read.
#pragma once

#include <span>
#include <vector>

#include "physics/model.hpp"
#include "physics/state.hpp"

namespace hysim::physics {

struct ProbeSpec {
  Vec3 surface_point_m = Vec3::Zero();  //!< a point on the undeformed surface [m]
  Vec3 outward = Vec3::UnitZ();         //!< unit direction from the surface into the cavity (away from tissue)
  double tool_radius_m = 2.0e-3;        //!< sphere tip radius [m]
  HapticParams haptic{};                //!< coupling and device limits
  int settle_ticks = 1500;              //!< ticks held at each displacement
  double pressure_pa = 0.0;             //!< cavity pressure during the probe [Pa]
};

//! One point of the curve.
struct ProbePoint {
  double displacement_m = 0.0;       //!< device past the undeformed surface [m]
  double device_force_n = 0.0;       //!< device force along `outward` [N]
  double tissue_deflection_m = 0.0;  //!< proxy (tool surface) past the undeformed surface [m]
};

//! Presses the device to each displacement in turn (a 100-tick ramp, then settle_ticks) and records
//! the settled device force. Runs on a copy of the state at rest.
std::vector<ProbePoint> probe_curve(const Model& model, const ProbeSpec& spec, std::span<const double> displacements_m);

}  // namespace hysim::physics
