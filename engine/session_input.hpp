// Choosing what drives a session (--input): a device script, the inspection tour, the keyboard,
// or the haptic devices found (auto falls back to the keyboard with a window, else the tour);
// and the keyboard's layout, read from the renderer's window.
#pragma once

#include <memory>
#include <ostream>

#include "engine/input.hpp"
#include "engine/session.hpp"
#include "haptics/sample.hpp"
#include "render/renderer.hpp"

namespace hysim::engine {

//! Keyboard layout of the window (shown in the window title and docs/session.md).
inline constexpr const char* kKeyHelp =
    "W/S insert/retract, arrows tilt, Q/A roll lens, E/D instrument out/in, Space grip, C cut pedal, V coagulation "
    "pedal, X switch "
    "instrument, I/K inflow, L/J outflow, O outside view, mouse drag tilt, wheel insert, Esc pause menu";

//! The keys held in `window` and the switch presses counted, for the keyboard input.
KeyState keyboard_state(const render::Renderer& window);

//! Offset from the press point [px, at content scale 1] that gives a full tilt rate.
inline constexpr double kDragFullRatePx = 120.0;
//! Offsets below this [px, at content scale 1] give no rate (a hand never holds perfectly still).
inline constexpr double kDragDeadZonePx = 6.0;

//! The mouse as the scope's controls, frame by frame: a left-button drag that starts over the view
//! (not over an interface window) tilts at a rate set by its offset from the press point, as a
//! joystick would (right: as the Right arrow, up: as the Up arrow); wheel notches turned over the
//! view insert (away from the user) or retract. docs/session.md, "Controls".
class MouseControls {
 public:
  //! Updates from this frame's mouse; scale: the interface's content scale (offsets scale with it).
  //! Inactive (paused): nothing the mouse does counts, now or later.
  void update(const render::MouseState& mouse, float scale, bool active = true);
  const std::array<double, 2>& drag_rate() const { return rate_; }
  double wheel_notches() const { return notches_; }

 private:
  bool dragging_ = false;
  float press_x_px_ = 0.0f, press_y_px_ = 0.0f;
  std::array<double, 2> rate_{};
  double scroll_seen_ = 0.0;  // the window's scroll total at the last update
  double notches_ = 0.0;      // over the view only
};

//! The keys held in `window` and its mouse through `mouse` (updated here), for the keyboard input.
KeyState window_controls(const render::Renderer& window, MouseControls& mouse);

//! Whether a display (X11 or Wayland) is there to open a window on.
bool have_display();

//! Chooses the input source for `o.input`; sets `keyboard` when the keyboard drives the session.
//! Leaves `input` empty for the tour, which is made once the scene is loaded (it plans on the
//! scene). Returns the exit code: 0, 2 for a bad --input, 1 when a device asked for is not found.
int make_input(const RunOptions& o, bool window, std::unique_ptr<InputSource>& input, KeyboardInput*& keyboard,
               std::ostream& out, std::ostream& err);

}  // namespace hysim::engine
