// Where a session's per-tick inputs come from: the built-in inspection tour (headless default),
// a device script sampled at tick time (deterministic), real devices through the haptics layer,
// the keyboard, or a recording. The tick thread calls next() once per tick: no allocation, no lock.
#pragma once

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

//! Keyboard state written by the window thread, read by the tick thread (lock-free slot).
class KeyboardInput final : public InputSource {
 public:
  //! Window thread: the current key-derived sample (rates, valves, gripper).
  void publish(const haptics::DeviceSample& sample) { slot_.publish(sample); }
  TickInputs next(std::uint64_t tick, double t_s) override;
  std::string describe() const override { return "keyboard and mouse"; }

 private:
  haptics::LatestSlot<haptics::DeviceSample> slot_;
};

}  // namespace hysim::engine
