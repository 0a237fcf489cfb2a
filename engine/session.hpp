// A session end to end: case -> seed -> organ -> pathologies -> fusion -> live simulation, driven
// by an input source on a fixed-timestep loop (headless as fast as possible, or in real time),
// with optional recording, report and screenshot; and the exact replay of a recording.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>

namespace hysim::engine {

struct RunOptions {
  std::string case_path;               //!< empty: the built-in random case
  std::optional<std::uint64_t> seed;   //!< empty: the case's fixed seed, else a fresh one
  bool headless = false;               //!< no window
  bool realtime = false;               //!< headless at wall-clock pace
  std::optional<std::uint64_t> ticks;  //!< ticks to run; default: headless 10 s, window until closed
  std::string input = "auto";          //!< auto | tour | keyboard | mock:SCRIPT | hid | falcon
  std::string record;                  //!< recording file, or empty
  std::string report;                  //!< report directory, or empty
  std::string screenshot;              //!< PNG of the final view, or empty
  double tick_ms = 1.0;                //!< tick period [ms], 0.25 .. 2
  std::string falcon_firmware;         //!< Novint Falcon firmware file (for --input falcon)
  bool reference = false;              //!< score the demonstration on the same patient beside the trainee's
  std::string trainee;                 //!< who trains (the history's key); empty: $USER, else "anonymous"
  std::string db;                      //!< history database; empty: the default (engine/history.hpp)
  bool no_history = false;             //!< keep this session out of the history
  bool no_menus = false;               //!< a window without start screen, pause menu or debrief (Esc closes)
};

struct ReplayOptions {
  std::string file;
  bool headless = true;
  bool verify = false;
  std::string report;
  std::string screenshot;
  bool reference = false;  //!< as RunOptions::reference
  std::string trainee;     //!< as RunOptions (a replay is appended with --report, --trainee or --db)
  std::string db;
};

//! Runs a session; prints progress to out, errors to err; returns the exit code (0, 1, or 2).
int run_session(const RunOptions& options, std::ostream& out, std::ostream& err);
//! Replays a recording; with verify, exit 0 only if every stored state hash matches.
int replay_session(const ReplayOptions& options, std::ostream& out, std::ostream& err);

}  // namespace hysim::engine
