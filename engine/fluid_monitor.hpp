// The fluid monitor of an operative hysteroscopy: every tick, the deficit (inflow - outflow)
// against the case's warning and stop levels (scenarios/fluid.hpp: the AAGL 2013 limits by medium),
// and the cavity pressure against the patient's mean arterial pressure. Passing the warning level
// is told to the trainee; passing the stop level ends the procedure as the complication
// fluid_overload, as the guidelines require.
#pragma once

#include <algorithm>
#include <cstdint>
#include <optional>

#include "engine/distension.hpp"
#include "scenarios/fluid.hpp"

namespace hysim::engine {

class FluidMonitor {
 public:
  explicit FluidMonitor(const scenarios::FluidSpec& spec) : spec_(spec) {}

  //! Reads the circuit after a tick that ended at t_s [s].
  void observe(const Distension& d, double t_s) {
    const double deficit_ml = d.totals().deficit_m3() * 1e6;
    if (!warned_t_s_ && deficit_ml >= spec_.warning_ml) warned_t_s_ = t_s;
    if (!stopped_t_s_ && deficit_ml >= spec_.stop_ml) stopped_t_s_ = t_s;
    peak_pressure_pa_ = std::max(peak_pressure_pa_, d.pressure_pa());
    pressure_sum_pa_ += d.pressure_pa();
    if (d.pressure_pa() > d.config().mean_arterial_pressure_pa) ++ticks_above_map_;
    ++ticks_;
  }
  //! The stop level was passed: the procedure ends.
  bool stop() const { return stopped_t_s_.has_value(); }
  const std::optional<double>& warned_t_s() const { return warned_t_s_; }
  const std::optional<double>& stopped_t_s() const { return stopped_t_s_; }
  const scenarios::FluidSpec& spec() const { return spec_; }
  double peak_pressure_pa() const { return peak_pressure_pa_; }
  double mean_pressure_pa() const { return ticks_ ? pressure_sum_pa_ / static_cast<double>(ticks_) : 0.0; }
  //! Share of the ticks with the cavity above the mean arterial pressure [-].
  double above_map_fraction() const {
    return ticks_ ? static_cast<double>(ticks_above_map_) / static_cast<double>(ticks_) : 0.0;
  }

 private:
  scenarios::FluidSpec spec_;
  std::optional<double> warned_t_s_, stopped_t_s_;
  double peak_pressure_pa_ = 0.0, pressure_sum_pa_ = 0.0;
  std::uint64_t ticks_ = 0, ticks_above_map_ = 0;
};

}  // namespace hysim::engine
