#include "engine/replay_input.hpp"

namespace hysim::engine {

ReplayInput::ReplayInput(const scenarios::ReplayPlan& plan) {
  ticks_.reserve(plan.inputs.size());
  for (const auto& [endoscope, instrument] : plan.inputs) {
    TickInputs in;
    in.endoscope = endoscope;
    in.instrument = instrument;
    ticks_.push_back(in);
  }
}

}  // namespace hysim::engine
