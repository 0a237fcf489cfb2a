// The load stage of a session (run and replay alike): case text -> validated spec -> seed ->
// resolved session -> scene (redrawn when a draw cannot be built) -> simulation.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <ostream>
#include <string>

#include "engine/simulation.hpp"
#include "scenarios/case.hpp"
#include "scenarios/resolve.hpp"

namespace hysim::engine {

//! Everything a loaded session needs besides its input.
struct LoadedSession {
  scenarios::CaseSpec spec;
  scenarios::Session session;  //!< its seed is the drawn scene's own (a redrawn case's derived one)
  //! The seed the session printed ("case FILE, seed N"): `--seed N` reproduces the session, and a
  //! session's folder is named after it.
  std::uint64_t printed_seed = 0;
  std::unique_ptr<Simulation> sim;
};

//! "hysim VERSION (git HASH)": written into recordings and reports, compared on replay.
std::string build_version();

//! Loads `text` (named `file` in messages) with `seed` (none: the case's, else a fresh one) into
//! `loaded`, printing the seed and the scene summary on `out`. Returns the exit code: 0, or the
//! code of the error printed on `err` (2 for a bad or impossible case, 1 for an internal failure).
int load_session(const std::string& file, const std::string& text, std::optional<std::uint64_t> seed,
                 const SimulationOptions& sim_options, LoadedSession& loaded, std::ostream& out, std::ostream& err);

}  // namespace hysim::engine
