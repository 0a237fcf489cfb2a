// `hysim bench realtime`: the tick of the default fused myoma scene (kept awake) run at 1 kHz on a
// protected tick thread exactly as a session runs it, driven by the mock haptic device through its
// own I/O thread, with a bare clock_nanosleep(TIMER_ABSTIME) loop timed beside it in the same run
// (concurrently, on another core when there are two, at the same scheduling). Reports the lateness
// of both, the ticks dropped, and the device-to-force latency: from a sample set on the mock
// hardware to the hardware receiving the force of the tick that consumed it.
#pragma once

#include <cstdint>
#include <string>

#include "base/expected.hpp"
#include "engine/cli.hpp"
#include "engine/tick_clock.hpp"

namespace hysim::engine {

struct RealtimeBenchOptions {
  double seconds = 5.0;  //!< wall time the tick runs [s]
  double tick_ms = 1.0;  //!< tick period [ms]
};

struct RealtimeBenchResult {
  TickStats tick;                           //!< the session tick's loop
  TickStats baseline;                       //!< the bare timer loop beside it
  double tick_mean_us = 0.0;                //!< compute time of one tick (mean) [us]
  double tick_max_us = 0.0;                 //!< and its worst [us]
  std::uint64_t device_samples = 0;         //!< samples whose force reached the hardware
  double device_to_force_median_ticks = 0;  //!< sample set -> force received, median [ticks]
  double device_to_force_max_ticks = 0;     //!< and its worst [ticks]
  int tick_cpu = -1;                        //!< core the tick was pinned to (-1: none)
  bool realtime_scheduling = false, memory_locked = false;
  std::string protection;  //!< the tick thread's protection line
  std::uint64_t blowups = 0;
};

//! Runs the bench; an error message when the scene cannot be built.
Expected<RealtimeBenchResult> run_realtime_bench(const RealtimeBenchOptions& options);

//! Adds `realtime` under `hysim bench`.
void add_bench_realtime_command(CLI::App& bench, Commands& commands);

}  // namespace hysim::engine
