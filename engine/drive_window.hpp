// Driving a session in a window: the tick on its own protected thread against absolute
// deadlines, the view on the calling thread from a lock-free triple buffer with the Dear ImGui HUD,
// the keyboard and mouse (when they drive the session) read from the renderer's window each
// frame, and (with menus) Esc pausing the ticks under a pause menu.
#pragma once

#include <cstdint>
#include <memory>
#include <ostream>
#include <string>

#include "engine/input.hpp"
#include "engine/session_tick.hpp"
#include "engine/session_view.hpp"
#include "engine/sight.hpp"
#include "engine/simulation.hpp"
#include "render/renderer.hpp"

namespace hysim::engine {

//! Opens the session's window (1024 x 768, the keys in its title); with menus, Esc is the pause
//! menu's, else it closes the window. Call with the tick's core already kept free (llvmpipe's
//! threads are limited to the others). Null (and the reason on err) when no window can be had;
//! `rc` is then the exit code.
std::unique_ptr<render::Renderer> open_session_window(int tick_cpu, bool menus, int& rc, std::ostream& err);

//! How a window session ended.
enum class WindowEnd : std::uint8_t {
  closed,    //!< the window was closed (or an interrupt)
  ended,     //!< End session in the pause menu: report, then the debrief
  quit,      //!< Quit in the pause menu: report, no debrief
  finished,  //!< the ticks ran out (the time limit), the input finished or the simulation stopped
};

struct WindowDrive {
  HudContext hud;                     //!< the briefing and the session's levels
  bool menus = false;                 //!< Esc pauses the ticks and shows the pause menu
  WindowEnd end = WindowEnd::closed;  //!< set on return
};

//! Runs in `window` until it is closed, `ticks` have run, a hash mismatches, the input finishes,
//! the simulation stops, the pause menu ends the session, or an interrupt; then prints the timing
//! and sight lines. While paused no tick runs (the recording and the replay see nothing of it).
//! The tick thread is protected and pinned to tick_cpu (>= 0 when there are two cores or more).
//! Returns the exit code: 0.
int drive_window(Simulation& sim, InputSource& input, KeyboardInput* keyboard, render::Renderer& window,
                 WindowDrive& drive, int tick_cpu, std::uint64_t ticks, TickHooks& hooks, SightWorker& worker,
                 std::ostream& out, std::ostream& err);

}  // namespace hysim::engine
