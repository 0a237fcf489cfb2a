// Distension of the cavity by fluid: a pump at a set pressure feeds the cavity through the inflow
// valve, the outflow valve drains it, the cavity wall is a compliance, and fluid leaves the
// circuit three more ways: an always-open path (tubal loss, intact endometrium), the venous
// sinuses a resection opens (intravasation: it grows with the opened area and with the pressure
// above the mean arterial pressure, ../shared/clinical-facts.md "Operative hysteroscopy"), and a
// perforation. A piecewise-linear RC model, stepped exactly (exponential update; the regime of the
// opened path is that of the tick's start), so it is stable at any tick and deterministic. The
// balance is kept exactly: over any run, inflow - outflow (the deficit a fluid monitor shows) =
// absorbed + leaked + the fluid stored in the cavity - the blood that bleeders added to it. A
// bleeder is a source g (P_venous - P) while the cavity is below its venous pressure (decided at the
// tick's start, like the opened path): engine/bleeding.hpp sums them into a BloodSource.
#pragma once

namespace hysim::engine {

struct DistensionConfig {
  double pump_pressure_pa = 13332.2;                //!< pump set pressure, 100 mmHg [Pa]
  double inflow_resistance_pa_s_per_m3 = 2.7e9;     //!< fully open: ~300 mL/min into an empty cavity
  double outflow_resistance_pa_s_per_m3 = 5.4e9;    //!< fully open: ~150 mL/min out at 100 mmHg
  double absorption_resistance_pa_s_per_m3 = 4e11;  //!< intravasation/tubal loss, always open
  double compliance_m3_per_pa = 3.75e-10;           //!< ~5 mL of cavity per 100 mmHg
  double mean_arterial_pressure_pa = 12399.0;       //!< the patient's (93 mmHg) [Pa]
  //! Opened sinuses: flow per opened area and pressure above the mean arterial pressure
  //! [m^3 / (s Pa m^2)]. Calibrated so that 2 cm^2 opened at 40 mmHg above it absorb 1 L in 20 min
  //! (an overload in a long myomectomy); there is no measured value in clinical-facts.md.
  double opened_conductance_m_per_s_pa = 7.8e-7;
  double perforation_resistance_pa_s_per_m3 = 1.0e9;  //!< a perforation: ~800 mL/min out at 100 mmHg
};

//! Where the fluid went, summed since the start [m^3].
struct FluidTotals {
  double inflow_m3 = 0.0;
  double outflow_m3 = 0.0;
  double absorbed_m3 = 0.0;         //!< through the always-open path and the opened sinuses
  double absorbed_opened_m3 = 0.0;  //!< of which through the opened sinuses
  double leaked_m3 = 0.0;           //!< through a perforation
  double blood_m3 = 0.0;            //!< blood the open bleeders added to the cavity
  //! What a fluid monitor shows: in minus out [m^3].
  double deficit_m3() const { return inflow_m3 - outflow_m3; }
};

//! The open bleeders as one source for a tick: sum of g_i and of g_i P_venous_i over the bleeders
//! below whose venous pressure the cavity is (engine/bleeding.hpp).
struct BloodSource {
  double conductance_m3_per_s_pa = 0.0;
  double driven_m3_per_s = 0.0;  //!< sum of g_i P_venous_i [m^3/s]
};

//! The flows of the last tick, at the tick's exact mean pressure.
struct TickFlows {
  double mean_pressure_pa = 0.0;
  double out_of_cavity_m3_per_s = 0.0;  //!< outflow + absorbed + leaked: what exchanges the cavity fluid
};

class Distension {
 public:
  explicit Distension(const DistensionConfig& config, double initial_pressure_pa = 0.0);

  //! Advances by dt [s] with valve openings in [0, 1] (clamped; non-finite counts as closed), the
  //! area of opened vessels [m^2] (non-finite or negative: none) and whether the wall is perforated.
  void tick(double inflow_open, double outflow_open, double dt_s, double opened_area_m2 = 0.0, bool perforated = false,
            const BloodSource& blood = {});

  double pressure_pa() const { return pressure_pa_; }
  //! Flow through the inflow valve during the last tick [m^3/s] (fluid used).
  double inflow_m3_per_s() const { return inflow_m3_per_s_; }
  //! Fluid volume in the cavity relative to the collapsed cavity [m^3].
  double volume_m3() const { return pressure_pa_ * config_.compliance_m3_per_pa; }
  const FluidTotals& totals() const { return totals_; }
  const TickFlows& last_tick() const { return last_; }
  const DistensionConfig& config() const { return config_; }

 private:
  DistensionConfig config_;
  double pressure_pa_;
  double inflow_m3_per_s_ = 0.0;
  FluidTotals totals_;
  TickFlows last_;
};

}  // namespace hysim::engine
