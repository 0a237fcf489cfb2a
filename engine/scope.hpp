// The hysteroscope as the trainee moves it: a rigid shaft pivoting about the fulcrum at the
// external os, inserted along its own axis, with the lens rolled about the shaft and the view
// tilted by the oblique angle. Inputs are rates (SpaceMouse, keyboard) or absolute poses
// (haptic instruments); the state is integrated once per tick, deterministically.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "haptics/sample.hpp"

namespace hysim::engine {

using Vec3 = Eigen::Vector3d;

//! A rate-driven session starts the tip this far past the internal os, at the isthmus [m].
inline constexpr double kStartPastInternalOsM = 0.004;

struct ScopeConfig {
  Vec3 fulcrum_m{0, 0, 0};                 //!< pivot point: the external os [m]
  Vec3 entry_axis{0, 0, 1};                //!< unit, along the cervical canal into the cavity
  Vec3 anterior{0, 1, 0};                  //!< unit, toward the anterior wall (the image's "up" at zero roll)
  double oblique_deg = 30.0;               //!< view angle from the shaft axis: 0, 12 or 30 [deg]
  double max_insertion_m = 0.12;           //!< shaft length past the fulcrum [m]
  double start_insertion_m = 0.02;         //!< tip depth at the start of a rate-driven session [m]
  double max_tilt_rad = 0.7;               //!< pivot range about the fulcrum [rad]
  double max_extension_m = 0.030;          //!< instrument travel ahead of the lens [m]
  double insertion_speed_m_per_s = 0.020;  //!< at full rate input [m/s]
  double tilt_speed_rad_per_s = 0.6;       //!< at full rate input [rad/s]
  double roll_speed_rad_per_s = 1.5;       //!< at full rate input [rad/s]
  double extension_speed_m_per_s = 0.015;  //!< at full rate input [m/s]
};

//! The integrated scope state (what a recording's replay reproduces).
struct ScopeState {
  double insertion_m = 0.0;  //!< depth of the tip past the fulcrum [m]
  double pitch_rad = 0.0;    //!< tilt toward anterior (+) / posterior (-) [rad]
  double yaw_rad = 0.0;      //!< tilt toward the patient's left (+) / right (-) [rad]
  double roll_rad = 0.0;     //!< lens rotation about the shaft [rad]
  double extension_m = 0.0;  //!< instrument tip ahead of the lens [m]
  double gripper = 0.0;      //!< 0 open .. 1 closed
};

struct ScopePose {
  Vec3 tip_m{0, 0, 0};             //!< the lens, at the shaft's distal end [m]
  Vec3 shaft_dir{0, 0, 1};         //!< unit shaft axis, pointing distally
  Vec3 view_dir{0, 0, 1};          //!< unit optical axis (shaft tilted by the oblique angle)
  Vec3 up{0, 1, 0};                //!< unit image-up direction
  Vec3 instrument_tip_m{0, 0, 0};  //!< working-channel instrument tip [m]
};

ScopePose scope_pose(const ScopeConfig& config, const ScopeState& state);

//! Rate control: translation_rate z inserts, x/y tilt; rotation_rate z rolls the lens, x extends the
//! instrument; all rates in [-1, 1] (clamped; non-finite ignored). Limits clamp the state.
void apply_rates(const ScopeConfig& config, ScopeState& state, const haptics::DeviceSample& sample, double dt_s);

//! Absolute control (a haptic instrument held like the scope): the device position [m] relative to
//! its workspace centre maps to insertion (z) and tilt (x, y scaled by the lever arm), orientation
//! roll to the lens. Non-finite inputs leave the state unchanged.
void apply_absolute(const ScopeConfig& config, ScopeState& state, const haptics::DeviceSample& sample);

//! Aims the shaft so that the tip is at `tip_m` (insertion, pitch and yaw; roll, instrument and gripper
//! kept), then clamps. A non-finite or fulcrum-coincident target leaves the state unchanged.
void aim_tip(const ScopeConfig& config, ScopeState& state, const Vec3& tip_m);

//! Clamps every state variable into its range.
void clamp_state(const ScopeConfig& config, ScopeState& state);

}  // namespace hysim::engine
