#include "engine/distension.hpp"

#include <algorithm>
#include <cmath>

namespace hysim::engine {

Distension::Distension(const DistensionConfig& config, double initial_pressure_pa)
    : config_(config), pressure_pa_(std::max(0.0, initial_pressure_pa)) {}

void Distension::tick(double inflow_open, double outflow_open, double dt_s, double opened_area_m2, bool perforated,
                      const BloodSource& blood) {
  const double in = std::isfinite(inflow_open) ? std::clamp(inflow_open, 0.0, 1.0) : 0.0;
  const double out = std::isfinite(outflow_open) ? std::clamp(outflow_open, 0.0, 1.0) : 0.0;
  const double area = std::isfinite(opened_area_m2) ? std::max(0.0, opened_area_m2) : 0.0;
  // C dP/dt = g_in (P_pump - P) - (g_out + g_abs + g_leak) P - g_open (P - P_map), the last term
  // only while P > P_map (decided at the tick's start), + sum g_i (P_venous_i - P) of the bleeders
  // (BloodSource): C dP/dt = a - b P, exact over the tick.
  const double g_blood =
      std::isfinite(blood.conductance_m3_per_s_pa) ? std::max(0.0, blood.conductance_m3_per_s_pa) : 0.0;
  const double q_blood = std::isfinite(blood.driven_m3_per_s) ? std::max(0.0, blood.driven_m3_per_s) : 0.0;
  const double g_in = in / config_.inflow_resistance_pa_s_per_m3;
  const double g_out = out / config_.outflow_resistance_pa_s_per_m3;
  const double g_abs = 1.0 / config_.absorption_resistance_pa_s_per_m3;
  const double g_leak = perforated ? 1.0 / config_.perforation_resistance_pa_s_per_m3 : 0.0;
  const double p_map = config_.mean_arterial_pressure_pa;
  const double g_open = pressure_pa_ > p_map ? config_.opened_conductance_m_per_s_pa * area : 0.0;
  const double a = g_in * config_.pump_pressure_pa + g_open * p_map + q_blood;
  const double b = g_in + g_out + g_abs + g_leak + g_open + g_blood;
  const double p_eq = a / b;
  const double decay = std::exp(-b * dt_s / config_.compliance_m3_per_pa);
  const double p0 = pressure_pa_;
  pressure_pa_ = p_eq + (p0 - p_eq) * decay;
  // Each flow over the tick from the exact mean pressure of the exponential.
  const double mean_p = p_eq + (p0 - p_eq) * (1.0 - decay) * config_.compliance_m3_per_pa / (b * dt_s);
  inflow_m3_per_s_ = g_in * (config_.pump_pressure_pa - mean_p);
  const double opened = g_open * (mean_p - p_map);
  totals_.inflow_m3 += inflow_m3_per_s_ * dt_s;
  totals_.outflow_m3 += g_out * mean_p * dt_s;
  totals_.absorbed_m3 += (g_abs * mean_p + opened) * dt_s;
  totals_.absorbed_opened_m3 += opened * dt_s;
  totals_.leaked_m3 += g_leak * mean_p * dt_s;
  totals_.blood_m3 += (q_blood - g_blood * mean_p) * dt_s;
  last_.mean_pressure_pa = mean_p;
  last_.out_of_cavity_m3_per_s = (g_out + g_abs + g_leak) * mean_p + opened;
}

}  // namespace hysim::engine
