#include "engine/distension.hpp"

#include <algorithm>
#include <cmath>

namespace hysim::engine {

Distension::Distension(const DistensionConfig& config, double initial_pressure_pa)
    : config_(config), pressure_pa_(std::max(0.0, initial_pressure_pa)) {}

void Distension::tick(double inflow_open, double outflow_open, double dt_s) {
  const double in = std::isfinite(inflow_open) ? std::clamp(inflow_open, 0.0, 1.0) : 0.0;
  const double out = std::isfinite(outflow_open) ? std::clamp(outflow_open, 0.0, 1.0) : 0.0;
  // C dP/dt = g_in (P_pump - P) - (g_out + g_abs) P, with conductances g = opening / R.
  const double g_in = in / config_.inflow_resistance_pa_s_per_m3;
  const double g_drain = out / config_.outflow_resistance_pa_s_per_m3 + 1.0 / config_.absorption_resistance_pa_s_per_m3;
  const double g_total = g_in + g_drain;
  const double p_eq = g_in * config_.pump_pressure_pa / g_total;
  const double decay = std::exp(-g_total * dt_s / config_.compliance_m3_per_pa);
  const double p0 = pressure_pa_;
  pressure_pa_ = p_eq + (p0 - p_eq) * decay;
  // Mean inflow over the tick: g_in (P_pump - mean P), with the exact mean of the exponential.
  const double mean_p = p_eq + (p0 - p_eq) * (1.0 - decay) * config_.compliance_m3_per_pa / (g_total * dt_s);
  inflow_m3_per_s_ = g_in * (config_.pump_pressure_pa - mean_p);
}

}  // namespace hysim::engine
