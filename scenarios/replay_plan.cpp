#include "scenarios/replay_plan.hpp"

namespace hysim::scenarios {

Expected<ReplayPlan> plan_replay(const Recording& recording, const std::string& name) {
  const RecordingHeader& h = recording.header;
  if (!(h.tick_period_ns >= kReplayMinTickNs && h.tick_period_ns <= kReplayMaxTickNs))
    return fail(name + ": header tick period " + std::to_string(h.tick_period_ns) + " ns out of range (allowed: " +
                std::to_string(kReplayMinTickNs) + " to " + std::to_string(kReplayMaxTickNs) + ")");
  ReplayPlan plan;
  for (const auto& record : recording.records) {
    if (const auto* t = std::get_if<TickRecord>(&record)) {
      if (plan.gap_at) break;
      if (t->tick != plan.inputs.size())
        return fail(name + ": tick record " + std::to_string(t->tick) + " out of sequence (expected " +
                    std::to_string(plan.inputs.size()) + ")");
      std::array<haptics::DeviceSample, 2> in{};
      for (std::size_t k = 0; k < t->sample_count && k < kMaxRoles; ++k)
        if (t->roles[k] < 2) in[t->roles[k]] = t->samples[k];
      plan.inputs.push_back(in);
    } else if (const auto* s = std::get_if<StateHashRecord>(&record)) {
      if (!plan.gap_at) plan.hashes.emplace_back(s->tick, s->hash);
    } else if (std::holds_alternative<GapRecord>(record)) {
      if (!plan.gap_at) plan.gap_at = plan.inputs.size();
    }
  }
  return plan;
}

}  // namespace hysim::scenarios
