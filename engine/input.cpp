#include "engine/input.hpp"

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

TickInputs TourInput::next(std::uint64_t, double t) {
  TickInputs in;
  auto& e = in.endoscope;
  e.connected = true;
  e.time_s = t;
  e.inflow = 1.0;
  e.outflow = 0.3;
  if (t < 0.8) {
    e.translation_rate = {0.0, 0.0, 1.0};  // from the isthmus about 16 mm up into the cavity
  } else {
    // Sweep the tilt around a circle (fundus, both cornua, the walls), rolling the lens slowly,
    // with a gentle in-out motion.
    const double u = t - 0.8;
    e.translation_rate = {0.5 * std::sin(0.8 * u), 0.5 * std::cos(0.8 * u), 0.25 * std::sin(0.5 * u)};
    e.rotation_rate = {0.0, 0.0, 0.3};
  }
  // The instrument comes out of the working channel for a while and goes back.
  auto& i = in.instrument;
  i.connected = true;
  i.time_s = t;
  const double ext = t > 6.0 && t < 12.0 ? 0.012 * std::sin(M_PI * (t - 6.0) / 6.0) : 0.0;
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

TickInputs KeyboardInput::next(std::uint64_t, double t) {
  TickInputs in;
  in.endoscope = slot_.read();
  in.endoscope.connected = true;
  in.endoscope.time_s = t;
  return in;
}

}  // namespace hysim::engine
