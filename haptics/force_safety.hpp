// The safety filter every force passes through on its way to a device, whatever the physics asks:
// clamp, ramp-in after (re)connect once the command is small, watchdog, NaN guard, zero when not open.
#pragma once

#include <array>
#include <cstdint>

#include "haptics/sample.hpp"

namespace hysim::haptics {

struct SafetyConfig {
  double max_force_n = 0.0;          //!< Max force magnitude sent [N] (device spec)
  double max_torque_nm = 0.0;        //!< Max torque magnitude sent [N·m] (device spec)
  double ramp_time_s = 1.0;          //!< Ramp-in duration after connect/reconnect [s]
  double ramp_start_force_n = 0.25;  //!< Ramp starts only once |command| is below this [N]
  double watchdog_s = 0.005;         //!< Zero force when no new command for longer [s]
};

//! Why the last output was what it was (for status displays and tests).
enum class SafetyState : std::uint8_t {
  not_open,           //!< device not open: nothing may be sent
  no_command,         //!< the loop never sent a command
  watchdog,           //!< the loop stopped sending commands: zero
  non_finite,         //!< NaN/Inf in the command: zero
  waiting_for_small,  //!< after (re)connect, waiting for a small command before ramping
  ramping,            //!< ramping in
  active,             //!< passing (clamped) commands through
};

const char* to_string(SafetyState state);

//! Force and torque actually sent to a device.
struct SafeOutput {
  std::array<double, 3> force_n{};    //!< [N]
  std::array<double, 3> torque_nm{};  //!< [N·m]
  SafetyState state = SafetyState::not_open;
  bool clamped = false;  //!< the command exceeded a maximum and was scaled down
};

//! State machine of the rules above; used by one device I/O thread, with its own clock now_s [s].
class ForceSafety {
 public:
  explicit ForceSafety(const SafetyConfig& config);

  //! The device has just been opened (first connect or reconnect): forces ramp in again.
  void on_connect(double now_s);
  //! The device was lost or closed: output zero until the next on_connect.
  void on_disconnect();
  //! The safe output for the newest command at time now_s [s].
  SafeOutput filter(const ForceCommand& newest, double now_s);

  const SafetyConfig& config() const { return config_; }
  bool open() const { return open_; }

 private:
  enum class Phase : std::uint8_t { waiting_for_small, ramping, active };
  SafetyConfig config_;
  bool open_ = false;
  Phase phase_ = Phase::waiting_for_small;
  double ramp_start_s_ = 0.0;
  std::uint64_t last_sequence_ = 0;
  double last_command_s_ = 0.0;
  bool seen_command_ = false;
};

}  // namespace hysim::haptics
