// Driving a session in a window: the tick on its own protected thread against absolute
// deadlines, the view on the calling thread from a lock-free triple buffer, the keyboard (when it
// drives the session) read from the renderer's window each frame.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>

#include "engine/input.hpp"
#include "engine/session_tick.hpp"
#include "engine/sight.hpp"
#include "engine/simulation.hpp"

namespace hysim::engine {

//! Opens the window and runs until it is closed, `ticks` have run, a hash mismatches or an
//! interrupt; then prints the timing and sight lines. The tick thread is protected and pinned to
//! tick_cpu (>= 0 when there are two cores or more). Returns the exit code: 0, or 1 when no window
//! can be opened.
int drive_window(Simulation& sim, InputSource& input, KeyboardInput* keyboard, const std::string& briefing,
                 int tick_cpu, std::uint64_t ticks, TickHooks& hooks, SightWorker& worker, std::ostream& out,
                 std::ostream& err);

}  // namespace hysim::engine
