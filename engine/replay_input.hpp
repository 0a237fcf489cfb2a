// The replay reader: a recording's plan (scenarios::plan_replay) turned into the per-tick inputs
// a freshly loaded session consumes, as an input source.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/input.hpp"
#include "scenarios/replay_plan.hpp"

namespace hysim::engine {

//! Replays a recording's inputs, tick by tick; past its end, no input.
class ReplayInput final : public InputSource {
 public:
  explicit ReplayInput(const scenarios::ReplayPlan& plan);
  TickInputs next(std::uint64_t tick, double) override { return tick < ticks_.size() ? ticks_[tick] : TickInputs{}; }
  std::string describe() const override { return "recording"; }
  std::size_t size() const { return ticks_.size(); }

 private:
  std::vector<TickInputs> ticks_;
};

}  // namespace hysim::engine
