#include "engine/session_input.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>

#include "haptics/device_handler.hpp"
#include "haptics/profile.hpp"
#include "haptics/scripted_device.hpp"

namespace hysim::engine {

KeyState keyboard_state(const render::Renderer& window) {
  using render::Key;
  auto key = [&](Key k) { return window.key_down(k) ? 1.0 : 0.0; };
  KeyState s;
  s.translation_rate = {key(Key::left) - key(Key::right), key(Key::up) - key(Key::down), key(Key::w) - key(Key::s)};
  s.roll_rate = key(Key::q) - key(Key::a);
  s.extension_rate = key(Key::e) - key(Key::d);
  s.inflow_rate = key(Key::i) - key(Key::k);
  s.outflow_rate = key(Key::l) - key(Key::j);
  s.grip = window.key_down(Key::space);
  s.pedal = window.key_down(Key::c);
  s.coag = window.key_down(Key::v);
  s.switch_presses = window.key_presses(Key::x);
  return s;
}

void MouseControls::update(const render::MouseState& m, float scale, bool active) {
  const double s = scale >= 1.0f ? scale : 1.0;
  if (!active) {
    scroll_seen_ = m.scroll_notches;
    dragging_ = false;
    rate_ = {};
    return;
  }
  // The wheel: only notches turned over the view count (over a menu they scroll the menu).
  const double delta = m.scroll_notches - scroll_seen_;
  scroll_seen_ = m.scroll_notches;
  if (!m.over_ui) notches_ += delta;
  // The drag: starts with a press over the view, ends with the release.
  if (!m.left) dragging_ = false;
  if (m.left && !dragging_ && !m.over_ui) {
    dragging_ = true;
    press_x_px_ = m.x_px;
    press_y_px_ = m.y_px;
  }
  const auto rate = [&](double offset_px) {
    const double beyond = std::max(0.0, std::abs(offset_px) - kDragDeadZonePx * s);
    return std::copysign(std::min(1.0, beyond / (kDragFullRatePx * s)), offset_px);
  };
  rate_ = dragging_ ? std::array<double, 2>{-rate(m.x_px - press_x_px_), -rate(m.y_px - press_y_px_)}
                    : std::array<double, 2>{};
}

KeyState window_controls(const render::Renderer& window, MouseControls& mouse) {
  KeyState s = keyboard_state(window);
  mouse.update(window.mouse(), window.content_scale());
  s.drag_rate = mouse.drag_rate();
  s.wheel_notches = mouse.wheel_notches();
  return s;
}

bool have_display() {
  const char* d = std::getenv("DISPLAY");
  const char* w = std::getenv("WAYLAND_DISPLAY");
  return (d && *d) || (w && *w);
}

int make_input(const RunOptions& o, bool window, std::unique_ptr<InputSource>& input, KeyboardInput*& keyboard,
               std::ostream& out, std::ostream& err) {
  keyboard = nullptr;
  const std::string& kind = o.input;
  if (kind.rfind("mock:", 0) == 0) {
    const auto script = haptics::load_device_script(kind.substr(5));
    if (!script) {
      err << "--input " << kind << ": " << script.error().message << "\n";
      return exit_code(script.error().kind);
    }
    input = std::make_unique<ScriptInput>(*script);
    return 0;
  }
  if (kind == "tour" || kind == "demo") return 0;  // made once the scene is loaded (they plan on it)
  if (kind == "keyboard") {
    if (!window) {
      err << "--input keyboard: needs a window (drop --headless, and have a display)\n";
      return exit_code(ErrorKind::bad_input);
    }
    auto k = std::make_unique<KeyboardInput>();
    keyboard = k.get();
    input = std::move(k);
    return 0;
  }
  if (kind != "auto" && kind != "hid" && kind != "falcon") {
    err << "--input " << kind << ": unknown input (allowed: auto, tour, demo, keyboard, mock:SCRIPT, hid, falcon)\n";
    return exit_code(ErrorKind::bad_input);
  }
  haptics::DeviceHandler handler(haptics::load_profile_dir(haptics::default_profile_dir()));
  if (!o.falcon_firmware.empty()) handler.set_falcon_firmware(o.falcon_firmware);
  auto endoscope = handler.open_role(haptics::Role::endoscope);
  auto instrument = handler.open_role(haptics::Role::instrument);
  const bool none =
      endoscope->state() == haptics::DeviceState::absent && instrument->state() == haptics::DeviceState::absent;
  if (none && kind != "auto") {
    err << "--input " << kind << ": no device found (see `hysim devices` for permissions and udev rules)\n";
    return exit_code(ErrorKind::device);
  }
  if (none) {
    if (window) {
      auto k = std::make_unique<KeyboardInput>();
      keyboard = k.get();
      input = std::move(k);
      out << "hysim: no device connected: keyboard (" << kKeyHelp << ")\n";
    } else {
      out << "hysim: no device connected: built-in inspection tour\n";  // made with the scene
    }
    return 0;
  }
  // The instrument device may be the endoscope itself (one device serving both roles).
  if (endoscope->state() == haptics::DeviceState::absent) std::swap(endoscope, instrument);
  endoscope->start();
  instrument->start();
  input = std::make_unique<DeviceInput>(std::move(endoscope), std::move(instrument));
  return 0;
}

}  // namespace hysim::engine
