// (case, seed) -> a fully specified session: every range drawn, every location placed, with the
// project PRNG on named sub-streams so that the same case and seed give the same bits.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "base/expected.hpp"
#include "scenarios/case.hpp"
#include "scenarios/pathology_params.hpp"
#include "scenarios/placement.hpp"

namespace hysim::scenarios {

//! Share of myomas when a case says type = "random" (hysim's choice: no clinical ratio in
//! ../shared/clinical-facts.md; documented in docs/scenarios.md).
inline constexpr double kRandomMyomaShare = 0.5;

//! What a session is made of, all values concrete (organ in mm / deg, pathologies in mm).
struct Session {
  std::uint64_t seed = 0;
  std::string title;
  std::string briefing;
  TaskKind task = TaskKind::inspect;
  double time_limit_s = 0.0;                     //!< [s]
  OrganValues organ;                             //!< every organ parameter by table name
  std::vector<PathologyParameters> pathologies;  //!< each with its region
};

//! The seed a session runs with: the command line's if given, else the case's fixed seed, else
//! a fresh one from draw_seed().
std::uint64_t choose_seed(const CaseSpec& spec, std::optional<std::uint64_t> command_line);

//! Draws the session; fails only if the pathologies cannot be placed in the drawn organ.
Expected<Session> resolve(const CaseSpec& spec, std::uint64_t seed);

//! The session as TOML text (for `hysim validate --resolve`, logs and reports).
std::string to_toml(const Session& session);

}  // namespace hysim::scenarios
