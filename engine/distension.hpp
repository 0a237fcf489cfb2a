// Distension of the cavity by fluid: a pump at a set pressure feeds the cavity through the inflow
// valve, the outflow valve drains it, the cavity wall is a compliance. A linear RC model, stepped
// exactly (exponential update), so it is stable at any tick and deterministic.
#pragma once

namespace hysim::engine {

struct DistensionConfig {
  double pump_pressure_pa = 13332.2;                //!< pump set pressure, 100 mmHg [Pa]
  double inflow_resistance_pa_s_per_m3 = 2.7e9;     //!< fully open: ~300 mL/min into an empty cavity
  double outflow_resistance_pa_s_per_m3 = 5.4e9;    //!< fully open: ~150 mL/min out at 100 mmHg
  double absorption_resistance_pa_s_per_m3 = 4e11;  //!< intravasation/tubal loss, always open
  double compliance_m3_per_pa = 3.75e-10;           //!< ~5 mL of cavity per 100 mmHg
};

class Distension {
 public:
  explicit Distension(const DistensionConfig& config, double initial_pressure_pa = 0.0);

  //! Advances by dt [s] with valve openings in [0, 1] (clamped; non-finite counts as closed).
  void tick(double inflow_open, double outflow_open, double dt_s);

  double pressure_pa() const { return pressure_pa_; }
  //! Flow through the inflow valve during the last tick [m^3/s] (fluid used).
  double inflow_m3_per_s() const { return inflow_m3_per_s_; }
  //! Fluid volume in the cavity relative to the collapsed cavity [m^3].
  double volume_m3() const { return pressure_pa_ * config_.compliance_m3_per_pa; }
  const DistensionConfig& config() const { return config_; }

 private:
  DistensionConfig config_;
  double pressure_pa_;
  double inflow_m3_per_s_ = 0.0;
};

}  // namespace hysim::engine
