// What a device can do, with units on every field (after CHAI3D's cHapticDeviceInfo).
#pragma once

#include <cstdint>
#include <string>

namespace hysim::haptics {

//! Roles a physical device may serve; one device may serve both.
enum class Role : std::uint8_t { endoscope = 1, instrument = 2, both = 3 };

struct DeviceSpec {
  std::string model_name;                 //!< human-readable model
  std::string manufacturer;               //!< vendor name
  std::uint16_t vendor_id = 0;            //!< USB VID
  std::uint16_t product_id = 0;           //!< USB PID
  Role role = Role::instrument;           //!< what the device is used for
  double max_force_n = 0.0;               //!< Max force [N]
  double max_torque_nm = 0.0;             //!< Max torque [N·m]
  double max_stiffness_n_per_m = 0.0;     //!< Max closed-loop stiffness [N/m]
  double max_damping_n_s_per_m = 0.0;     //!< Max damping [N·s/m]
  double device_damping_n_s_per_m = 0.0;  //!< Intrinsic (physical) damping b [N·s/m]
  double workspace_radius_m = 0.0;        //!< Workspace radius [m]
  int sensed_dof = 0;                     //!< Sensed degrees of freedom
  int actuated_dof = 0;                   //!< Actuated degrees of freedom (0: no force output)
};

//! Passivity bound on virtual-coupling stiffness, K < 2b/T (Colgate & Schenkel 1997) [N/m],
//! for device damping b [N·s/m] and servo period T [s].
double passivity_stiffness_limit(double device_damping_n_s_per_m, double period_s);

}  // namespace hysim::haptics
