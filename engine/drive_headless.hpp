// Driving a session without a window: the tick on the calling thread, as fast as the machine
// allows or (realtime) paced against absolute deadlines on a protected thread; a device that is
// lost pauses the session until it is back.
#pragma once

#include <cstdint>
#include <ostream>

#include "engine/input.hpp"
#include "engine/session_tick.hpp"
#include "engine/sight.hpp"
#include "engine/simulation.hpp"

namespace hysim::engine {

//! Runs `ticks` ticks (fewer on a hash mismatch or an interrupt), then the timing and sight lines.
//! Realtime: this thread is protected (docs/session.md, "Real-time privileges") and pinned to
//! tick_cpu (>= 0 when there are two cores or more). Returns the exit code (0).
int drive_headless(Simulation& sim, InputSource& input, bool realtime, int tick_cpu, std::uint64_t ticks,
                   TickHooks& hooks, SightWorker& worker, std::ostream& out, std::ostream& err);

}  // namespace hysim::engine
