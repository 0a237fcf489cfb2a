// Delta-robot kinematics of the Novint Falcon: motor angles <-> effector position, and the
// Jacobian-transpose map from a Cartesian force to motor torques. A rotary (Clavel) delta with the
// Falcon's published link lengths; see docs/haptics.md "Novint Falcon" for what is approximate.
#pragma once

#include <array>

namespace hysim::haptics {

struct DeltaGeometry {
  double base_radius_m = 0.037234;      //!< motor axis distance from the centre [m]
  double effector_radius_m = 0.027331;  //!< forearm joint distance from the effector centre [m]
  double upper_arm_m = 0.060;           //!< motor arm length [m]
  double forearm_m = 0.1025;            //!< parallelogram length [m]
  std::array<double, 3> arm_angle_rad{1.5707963267948966, -0.5235987755982988, -2.6179938779914944};  //!< [rad]
};

using Vec3 = std::array<double, 3>;

//! Effector position [m] (delta frame: z along the base normal, away from the motors) for motor
//! angles theta [rad] (0 = arm in the base plane, positive = towards +z); false if unreachable.
bool delta_forward(const DeltaGeometry& g, const Vec3& theta, Vec3& position);
//! Motor angles [rad] for an effector position [m]; false if out of reach.
bool delta_inverse(const DeltaGeometry& g, const Vec3& position, Vec3& theta);
//! Motor torques [N·m] that render force_n [N] at the effector, tau = J^T F with J = dP/dtheta.
bool delta_torques(const DeltaGeometry& g, const Vec3& theta, const Vec3& force_n, Vec3& torque_nm);

}  // namespace hysim::haptics
