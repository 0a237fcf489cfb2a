// What a replay re-runs, decoded from a recording: the inputs of every tick from 0 in order, the
// state hashes to verify, and where a gap stops the replay. Every inconsistency is an error naming
// the recording; nothing past a gap is trusted.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "base/expected.hpp"
#include "haptics/sample.hpp"
#include "scenarios/recording.hpp"

namespace hysim::scenarios {

//! The tick periods a replay accepts [ns] (the session's --tick-ms range, 0.25 to 2 ms).
inline constexpr std::uint64_t kReplayMinTickNs = 250000, kReplayMaxTickNs = 2000000;

struct ReplayPlan {
  //! Per tick, the sample of each of the first two roles (endoscope, instrument); absent roles
  //! keep a default sample.
  std::vector<std::array<haptics::DeviceSample, 2>> inputs;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> hashes;  //!< (tick, hash) before any gap
  std::optional<std::uint64_t> gap_at;                          //!< ticks before the first gap
};

Expected<ReplayPlan> plan_replay(const Recording& recording, const std::string& name);

}  // namespace hysim::scenarios
