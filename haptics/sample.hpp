// One decoded reading of a device, and one force command to it: the values that cross the
// lock-free slots between a device's I/O thread and the 1 kHz loop, and that recordings store.
#pragma once

#include <array>
#include <cstdint>

namespace hysim::haptics {

//! State of a device at one instant, in the device's workspace frame.
struct DeviceSample {
  std::uint64_t sequence = 0;                          //!< increments with every new reading
  double time_s = 0.0;                                 //!< device/host time of the reading [s]
  std::array<double, 3> position_m{};                  //!< tip / handle position [m]
  std::array<double, 4> orientation_wxyz{1, 0, 0, 0};  //!< unit quaternion
  std::array<double, 3> translation_rate{};            //!< rate-control axes (SpaceMouse), [-1, 1]
  std::array<double, 3> rotation_rate{};               //!< rate-control axes (SpaceMouse), [-1, 1]
  double lens_rotation_rad = 0.0;                      //!< camera/lens rotation about the shaft [rad]
  double oblique_angle_rad = 0.0;                      //!< scope's oblique view angle (0°, 12°, 30°) [rad]
  double gripper = 0.0;                                //!< gripper / loop trigger, 0 open .. 1 closed
  double inflow = 0.0;                                 //!< inflow valve opening, 0 .. 1
  double outflow = 0.0;                                //!< outflow valve opening, 0 .. 1
  std::uint32_t buttons = 0;                           //!< bit i = button i pressed
  bool connected = false;                              //!< false: no reading, or device lost
};

//! A force (and torque) the loop asks the device to render, in the device frame.
struct ForceCommand {
  std::uint64_t sequence = 0;         //!< increments with every command (the watchdog's heartbeat)
  double time_s = 0.0;                //!< loop time when issued [s]
  std::array<double, 3> force_n{};    //!< [N]
  std::array<double, 3> torque_nm{};  //!< [N·m]
};

}  // namespace hysim::haptics
