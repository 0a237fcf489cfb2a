// Where a session's per-tick inputs come from: the built-in inspection tour (headless default),
// a device script sampled at tick time (deterministic), real devices through the haptics layer,
// the keyboard, or a recording. The tick thread calls next() once per tick: no allocation, no lock.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "engine/scope.hpp"
#include "engine/simulation.hpp"
#include "haptics/device.hpp"
#include "haptics/latest_slot.hpp"
#include "haptics/scripted_device.hpp"

namespace hysim::engine {

class InputSource {
 public:
  virtual ~InputSource() = default;
  //! Inputs for tick `tick` at session time t [s].
  virtual TickInputs next(std::uint64_t tick, double t_s) = 0;
  //! The simulation's force for the actuated device [N] (devices with no actuator ignore it).
  virtual void send_force(const Vec3& force_n, std::uint64_t tick, double t_s) { (void)force_n, (void)tick, (void)t_s; }
  //! True when the endoscope input is an absolute pose rather than rates.
  virtual bool absolute() const { return false; }
  //! Non-empty while the session must pause (a device was lost); the message says why.
  virtual std::string pause_reason() const { return {}; }
  virtual std::string describe() const = 0;
  //! True once the input has nothing more to do (a demonstration that is done): the session ends.
  virtual bool finished() const { return false; }
};

//! A deterministic guided inspection, fluid on: from the isthmus the shaft turns onto the line from
//! the fulcrum to a point a third of the way up the cavity (the internal os to the midpoint of the
//! tubal ostia) and advances the tip there, then rolls the 30-degree lens round and round (fundus,
//! both cornua, the walls) with a slight in-out and circling of the tip, the instrument out for a
//! while. Rate-driven and closed-loop: it integrates the scope state exactly as the simulation does
//! (apply_rates from the same start), so each tick's rates steer toward the planned pose.
class TourInput final : public InputSource {
 public:
  //! The plan from the scene's scope and landmarks; tick_s is the session's tick.
  TourInput(const SessionScene& scene, double tick_s);
  TickInputs next(std::uint64_t tick, double t_s) override;
  std::string describe() const override { return "built-in inspection tour"; }

  //! The scope state the tour aims at after its approach: shaft tilt [rad] and tip depth [m].
  double aim_pitch_rad() const { return aim_pitch_rad_; }
  double aim_yaw_rad() const { return aim_yaw_rad_; }
  double aim_insertion_m() const { return aim_insertion_m_; }
  //! How far the instrument comes out [m]: up to 12 mm, less where tissue is ahead.
  double extension_m() const { return extension_m_; }

 private:
  ScopeConfig config_;
  ScopeState state_;  // the simulation's scope state, integrated alongside it
  double tick_s_ = 1e-3;
  double start_insertion_m_ = 0.0;
  double aim_pitch_rad_ = 0.0;
  double aim_yaw_rad_ = 0.0;
  double aim_insertion_m_ = 0.0;
  double extension_m_ = 0.012;  // instrument travel out of the channel [m]
};

//! A device script (haptics/scripted_device.hpp format) sampled at session time: the latest pose
//! at or before t drives the scope absolutely; disconnect/reconnect/stall/nan events act at their
//! times. Forces received are kept (counted) like a device would.
class ScriptInput final : public InputSource {
 public:
  explicit ScriptInput(haptics::DeviceScript script);
  TickInputs next(std::uint64_t tick, double t_s) override;
  void send_force(const Vec3& force_n, std::uint64_t tick, double t_s) override;
  bool absolute() const override { return true; }
  std::string describe() const override { return "script " + script_.source; }
  std::uint64_t forces_received() const { return forces_; }
  double max_force_received_n() const { return max_force_n_; }

 private:
  haptics::DeviceScript script_;
  std::size_t next_event_ = 0;
  haptics::DeviceSample current_;
  bool connected_ = true;
  double stall_until_s_ = -1.0;
  std::uint64_t forces_ = 0;
  double max_force_n_ = 0.0;
};

//! Real (or mock) devices from the haptics layer: newest samples in, forces out, wait-free.
class DeviceInput final : public InputSource {
 public:
  DeviceInput(std::unique_ptr<haptics::Device> endoscope, std::unique_ptr<haptics::Device> instrument);
  ~DeviceInput() override;
  TickInputs next(std::uint64_t tick, double t_s) override;
  void send_force(const Vec3& force_n, std::uint64_t tick, double t_s) override;
  bool absolute() const override { return absolute_; }
  std::string pause_reason() const override;
  std::string describe() const override;
  haptics::Device& endoscope() { return *endoscope_; }
  haptics::Device& instrument() { return *instrument_; }

 private:
  std::unique_ptr<haptics::Device> endoscope_;
  std::unique_ptr<haptics::Device> instrument_;
  bool absolute_ = false;
  std::uint64_t command_sequence_ = 0;
};

//! The keys held in a window and the presses counted, as the window thread last saw them
//! (engine/session_input.hpp reads them; docs/session.md has the layout).
struct KeyState {
  std::array<double, 3> translation_rate{};  //!< tilt x, tilt y, insert: -1, 0 or 1 (arrows, W/S)
  double roll_rate = 0.0;                    //!< Q/A: roll the lens
  double extension_rate = 0.0;               //!< E/D: instrument out (+1) or in (-1)
  double inflow_rate = 0.0;                  //!< I/K: inflow valve opening (+1) or closing (-1)
  double outflow_rate = 0.0;                 //!< L/J: likewise the outflow
  bool grip = false;                         //!< Space held: the gripper (a resection: the grasper closes)
  bool pedal = false;                        //!< C held: the cut pedal (a resection)
  bool coag = false;                         //!< V held: the coagulation pedal (a resection)
  std::uint32_t switch_presses = 0;          //!< X presses since the window opened (a resection)
  //! The mouse: a left-button drag tilts as a joystick would, a rate from the offset to the press
  //! point, each in [-1, 1] (added to the arrows', then clamped).
  std::array<double, 2> drag_rate{};
  double wheel_notches = 0.0;  //!< wheel notches since the window opened (+: insert), over the view only
};

//! How the keyboard turns key states into a session's inputs.
struct KeyboardConfig {
  double tick_s = 1e-3;                    //!< the session's tick [s]
  bool resect = false;                     //!< a resect case: instrument controls as docs/haptics.md
  double max_extension_m = 0.030;          //!< the scope's instrument travel [m]
  double extension_speed_m_per_s = 0.015;  //!< instrument speed with E or D held [m/s]
  double insertion_speed_m_per_s = 0.02;   //!< the scope's insertion speed at full rate [m/s]
};

//! Insertion per wheel notch [m]: delivered over the next ticks at the scope's insertion speed.
inline constexpr double kWheelNotchM = 0.002;
//! The keyboard's configuration for a loaded session.
KeyboardConfig keyboard_config(const Simulation& sim);

//! Valve travel per second with its key held (fully closed to fully open in one second).
inline constexpr double kKeyValveSpeedPerS = 1.0;

//! Keyboard state written by the window thread, read by the tick thread (lock-free slot). The keys
//! act per tick of simulated time, not per rendered frame: the tick integrates the valves and (a
//! resection) the instrument's extension from the keys held, and turns each counted switch press
//! into one tick with kSwitchBit down followed by one with it up. A resection's sample is what a
//! device script gives (docs/haptics.md): gripper = extension 0..1, kCutPedalBit while C is held,
//! kCoagPedalBit while V is held, kGraspBit while Space is held, kSwitchBit once per press of X.
//! The mouse acts the same way: the drag's rate is held until the next frame, and each wheel notch
//! queues kWheelNotchM of insertion that the ticks deliver at the full insertion rate, so neither
//! depends on the frame rate.
class KeyboardInput final : public InputSource {
 public:
  explicit KeyboardInput(const KeyboardConfig& config = {}) : config_(config) {}
  //! Before the session's first tick.
  void configure(const KeyboardConfig& config) { config_ = config; }
  //! Window thread: the keys as of this frame.
  void publish(const KeyState& keys) { slot_.publish(keys); }
  TickInputs next(std::uint64_t tick, double t_s) override;
  std::string describe() const override { return "keyboard and mouse"; }

 private:
  KeyboardConfig config_;
  haptics::LatestSlot<KeyState> slot_;
  double inflow_ = 1.0, outflow_ = 0.3;  // valves at the start: inflow open, outflow partly open
  double extension_m_ = 0.0;
  double wheel_seen_ = 0.0;         // notches already queued
  double insertion_queue_m_ = 0.0;  // wheel insertion not yet delivered [m] (negative: retraction)
  std::uint32_t switches_sent_ = 0;
  bool switch_down_ = false;
};

}  // namespace hysim::engine
