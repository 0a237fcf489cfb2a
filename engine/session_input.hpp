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
    "instrument, I/K inflow, L/J outflow, O outside view, Esc end";

//! The keys held in `window` and the switch presses counted, for the keyboard input.
KeyState keyboard_state(const render::Renderer& window);

//! Whether a display (X11 or Wayland) is there to open a window on.
bool have_display();

//! Chooses the input source for `o.input`; sets `keyboard` when the keyboard drives the session.
//! Leaves `input` empty for the tour, which is made once the scene is loaded (it plans on the
//! scene). Returns the exit code: 0, 2 for a bad --input, 1 when a device asked for is not found.
int make_input(const RunOptions& o, bool window, std::unique_ptr<InputSource>& input, KeyboardInput*& keyboard,
               std::ostream& out, std::ostream& err);

}  // namespace hysim::engine
