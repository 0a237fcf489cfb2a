#include "engine/input.hpp"

#include "pathology/mesh_query.hpp"

#include <algorithm>
#include <cmath>

namespace hysim::engine {

namespace {
// Valves when the input has none: inflow open, outflow partly open (continuous flow keeps the view
// clear). Device buttons: bit 0 closes the inflow, bit 1 opens the outflow fully.
void apply_valve_buttons(haptics::DeviceSample& s) {
  s.inflow = (s.buttons & 1u) ? 0.0 : 1.0;
  s.outflow = (s.buttons & 2u) ? 1.0 : 0.3;
}
}  // namespace

TourInput::TourInput(const SessionScene& scene, double tick_s)
    : config_(scene.scope), tick_s_(tick_s > 0.0 ? tick_s : 1e-3) {
  // The simulation's start (Simulation's constructor): the tip at the isthmus, on the entry axis.
  state_.insertion_m = config_.start_insertion_m;
  clamp_state(config_, state_);
  start_insertion_m_ = state_.insertion_m;
  // Aim: a third of the way from the internal os (just behind the start) to the ostia's midpoint.
  const Vec3 axis = config_.entry_axis.normalized();
  const Vec3 internal_os = config_.fulcrum_m + std::max(0.0, start_insertion_m_ - kStartPastInternalOsM) * axis;
  Vec3 ostia = Vec3::Zero();
  int landmarks = 0;
  for (const SceneTarget& t : scene.targets)
    if (t.outward.squaredNorm() == 0.0) ostia += t.position_m, ++landmarks;
  const Vec3 aim =
      landmarks > 0 ? Vec3(internal_os + (ostia / landmarks - internal_os) / 3.0) : Vec3(internal_os + 0.012 * axis);
  // Pitch and yaw of scope_pose() that put the shaft along fulcrum -> aim.
  const Vec3 anterior = (config_.anterior - config_.anterior.dot(axis) * axis).normalized();
  const Vec3 left = axis.cross(anterior);
  const Vec3 d = (aim - config_.fulcrum_m).normalized();
  aim_pitch_rad_ = std::asin(std::clamp(d.dot(anterior), -1.0, 1.0));
  aim_yaw_rad_ = std::asin(std::clamp(d.dot(left) / std::max(1e-9, std::cos(aim_pitch_rad_)), -1.0, 1.0));
  aim_insertion_m_ = std::min((aim - config_.fulcrum_m).norm(), config_.max_insertion_m);
  if (scene.mesh.triangle_count() > 0) {
    const pathology::MeshQuery query(scene.mesh);
    // The tip stops short of what lies ahead on its line (a large polyp filling the lower cavity):
    // by the sheath's radius and its 3 mm in-out, 5 mm in all.
    const Vec3 from = config_.fulcrum_m + start_insertion_m_ * d;
    if (const auto ahead = query.ray(from, d, 0.0, 1.0))
      aim_insertion_m_ =
          std::max(start_insertion_m_, std::min(aim_insertion_m_, start_insertion_m_ + ahead->t - 0.005));
    // The instrument comes out only as far as the cavity is free ahead of the aimed tip (a myoma in
    // the way would otherwise be poked at the device's force limit), less the tip's own travel.
    const Vec3 tip = config_.fulcrum_m + aim_insertion_m_ * d;
    const auto hit = query.ray(tip, d, 0.0, 1.0);
    const double room = hit ? hit->t : 1.0;
    extension_m_ = std::clamp(room - 0.006, 0.0, 0.012);
  }
}

TickInputs TourInput::next(std::uint64_t, double t) {
  // The planned pose at time t: a 2 s approach (smoothstep), then the lens rolls once every 10 s
  // while the tip moves 3 mm in and out and circles 2 degrees about the aim.
  constexpr double approach_s = 2.0;
  double insertion = aim_insertion_m_, pitch = aim_pitch_rad_, yaw = aim_yaw_rad_, roll = 0.0;
  if (t < approach_s) {
    const double u = t / approach_s, s = u * u * (3.0 - 2.0 * u);
    insertion = start_insertion_m_ + s * (aim_insertion_m_ - start_insertion_m_);
    pitch *= s;
    yaw *= s;
  } else {
    const double u = t - approach_s;
    roll = 2.0 * M_PI * u / 10.0;
    insertion += 0.003 * std::sin(2.0 * M_PI * u / 7.0);
    pitch += 0.035 * std::sin(2.0 * M_PI * u / 5.0);
    yaw += 0.035 * (std::cos(2.0 * M_PI * u / 5.0) - 1.0);
  }
  // Rates that reach it from the integrated state within a tick, where the speeds allow.
  const auto rate = [&](double error, double speed) { return std::clamp(error / (speed * tick_s_), -1.0, 1.0); };
  TickInputs in;
  auto& e = in.endoscope;
  e.connected = true;
  e.time_s = t;
  e.inflow = 1.0;
  e.outflow = 0.3;
  e.translation_rate = {rate(yaw - state_.yaw_rad, config_.tilt_speed_rad_per_s),
                        rate(pitch - state_.pitch_rad, config_.tilt_speed_rad_per_s),
                        rate(insertion - state_.insertion_m, config_.insertion_speed_m_per_s)};
  e.rotation_rate = {0.0, 0.0, rate(std::remainder(roll - state_.roll_rad, 2.0 * M_PI), config_.roll_speed_rad_per_s)};
  apply_rates(config_, state_, e, tick_s_);
  // The instrument comes out of the working channel for a while and goes back.
  auto& i = in.instrument;
  i.connected = true;
  i.time_s = t;
  const double ext = t > 6.0 && t < 12.0 ? extension_m_ * std::sin(M_PI * (t - 6.0) / 6.0) : 0.0;
  i.position_m = {0.0, 0.0, ext};
  return in;
}

ScriptInput::ScriptInput(haptics::DeviceScript script) : script_(std::move(script)) {
  current_.connected = true;
  apply_valve_buttons(current_);
}

TickInputs ScriptInput::next(std::uint64_t, double t) {
  bool nan_now = false;
  while (next_event_ < script_.events.size() && script_.events[next_event_].t_s <= t) {
    const auto& ev = script_.events[next_event_++];
    switch (ev.kind) {
      case haptics::ScriptEventKind::pose:
        current_.position_m = ev.position_m;
        current_.orientation_wxyz = ev.orientation_wxyz;
        current_.buttons = ev.buttons;
        current_.gripper = ev.gripper;
        apply_valve_buttons(current_);
        break;
      case haptics::ScriptEventKind::disconnect:
        connected_ = false;
        break;
      case haptics::ScriptEventKind::reconnect:
        connected_ = true;
        break;
      case haptics::ScriptEventKind::stall:
        stall_until_s_ = ev.t_s + ev.duration_s;
        break;
      case haptics::ScriptEventKind::nan:
        nan_now = true;
        break;
      case haptics::ScriptEventKind::malformed:
        break;  // a report the decoder would have rejected
    }
  }
  TickInputs in;
  in.endoscope = current_;
  in.endoscope.time_s = t;
  in.endoscope.connected = connected_;
  if (nan_now) in.endoscope.position_m[0] = std::nan("");  // the simulation must ignore it
  (void)stall_until_s_;  // while stalled the device repeats its last sample, as held here
  return in;
}

void ScriptInput::send_force(const Vec3& f, std::uint64_t, double) {
  ++forces_;
  max_force_n_ = std::max(max_force_n_, f.norm());
}

DeviceInput::DeviceInput(std::unique_ptr<haptics::Device> endoscope, std::unique_ptr<haptics::Device> instrument)
    : endoscope_(std::move(endoscope)), instrument_(std::move(instrument)) {
  // Force-feedback devices report an absolute pose; rate controllers (SpaceMouse) do not.
  absolute_ = endoscope_->info().spec.actuated_dof > 0;
}

DeviceInput::~DeviceInput() {
  // Forces to zero before the devices close.
  haptics::ForceCommand zero;
  zero.sequence = ++command_sequence_;
  endoscope_->command(zero);
  instrument_->command(zero);
  endoscope_->stop();
  instrument_->stop();
}

TickInputs DeviceInput::next(std::uint64_t, double t) {
  TickInputs in;
  in.endoscope = endoscope_->latest();
  in.instrument = instrument_->latest();
  if (in.endoscope.connected && endoscope_->info().spec.actuated_dof > 0) apply_valve_buttons(in.endoscope);
  if (in.endoscope.connected && in.endoscope.inflow == 0.0 && in.endoscope.outflow == 0.0)
    apply_valve_buttons(in.endoscope);  // a device without valve controls
  in.endoscope.time_s = t;
  in.instrument.time_s = t;
  return in;
}

void DeviceInput::send_force(const Vec3& f, std::uint64_t, double t) {
  haptics::ForceCommand c;
  c.sequence = ++command_sequence_;
  c.time_s = t;
  c.force_n = {f.x(), f.y(), f.z()};
  // The force goes to the actuated device; the safety layer clamps, ramps and watches it.
  if (endoscope_->info().spec.actuated_dof > 0)
    endoscope_->command(c);
  else if (instrument_->info().spec.actuated_dof > 0)
    instrument_->command(c);
}

std::string DeviceInput::pause_reason() const {
  const auto s = endoscope_->state();
  if (s == haptics::DeviceState::disconnected || s == haptics::DeviceState::stalled)
    return haptics::status_message(*endoscope_);
  return {};
}

std::string DeviceInput::describe() const {
  std::string d = "endoscope: " + endoscope_->info().name + " (" + endoscope_->info().backend + ")";
  if (instrument_->state() != haptics::DeviceState::absent)
    d += ", instrument: " + instrument_->info().name + " (" + instrument_->info().backend + ")";
  return d;
}

KeyboardConfig keyboard_config(const Simulation& sim) {
  return {.tick_s = sim.options().tick_s,
          .resect = sim.resection() != nullptr,
          .max_extension_m = sim.scene().scope.max_extension_m,
          .extension_speed_m_per_s = sim.scene().scope.extension_speed_m_per_s,
          .insertion_speed_m_per_s = sim.scene().scope.insertion_speed_m_per_s};
}

TickInputs KeyboardInput::next(std::uint64_t, double t) {
  const KeyState keys = slot_.read();
  const double dt = config_.tick_s;
  inflow_ = std::clamp(inflow_ + keys.inflow_rate * kKeyValveSpeedPerS * dt, 0.0, 1.0);
  outflow_ = std::clamp(outflow_ + keys.outflow_rate * kKeyValveSpeedPerS * dt, 0.0, 1.0);
  TickInputs in;
  auto& e = in.endoscope;
  e.connected = true;
  e.time_s = t;
  // The wheel's queue is delivered at the full insertion rate, as far as a tick allows.
  insertion_queue_m_ += (keys.wheel_notches - wheel_seen_) * kWheelNotchM;
  wheel_seen_ = keys.wheel_notches;
  const double step_m = std::max(config_.insertion_speed_m_per_s, 1e-9) * dt;
  const double wheel_rate = std::clamp(insertion_queue_m_ / step_m, -1.0, 1.0);
  insertion_queue_m_ -= wheel_rate * step_m;
  e.translation_rate = {std::clamp(keys.translation_rate[0] + keys.drag_rate[0], -1.0, 1.0),
                        std::clamp(keys.translation_rate[1] + keys.drag_rate[1], -1.0, 1.0),
                        std::clamp(keys.translation_rate[2] + wheel_rate, -1.0, 1.0)};
  e.rotation_rate = {keys.extension_rate, 0.0, keys.roll_rate};
  e.inflow = inflow_;
  e.outflow = outflow_;
  e.gripper = keys.grip ? 1.0 : 0.0;
  if (!config_.resect) return in;
  // A resection: the instrument's controls as a device script gives them (the simulation reads
  // the extension from the gripper axis, not from a rate).
  const double max_m = std::max(config_.max_extension_m, 1e-9);
  extension_m_ = std::clamp(extension_m_ + keys.extension_rate * config_.extension_speed_m_per_s * dt, 0.0, max_m);
  e.rotation_rate[0] = 0.0;
  e.gripper = extension_m_ / max_m;
  if (keys.pedal) e.buttons |= kCutPedalBit;
  if (keys.coag) e.buttons |= kCoagPedalBit;
  if (keys.grip) e.buttons |= kGraspBit;
  // One press: one tick down, then one up (the resection switches on the button's edge).
  if (switch_down_) {
    switch_down_ = false;
  } else if (keys.switch_presses != switches_sent_) {
    ++switches_sent_;
    switch_down_ = true;
    e.buttons |= kSwitchBit;
  }
  return in;
}

}  // namespace hysim::engine
