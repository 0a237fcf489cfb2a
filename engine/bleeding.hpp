// Bleeding in an operative hysteroscopy: the vessels a cut opens, the blood they add to the
// distension fluid, and what that blood does to the view. docs/fluid.md, "Bleeding".
//
// - Opening: each vascular tissue (the endometrium and a polyp's tissue, the myometrium under a
//   myoma, a polyp's stalk) opens bleeders as a Poisson process in the volume cut: the cut volume
//   between two bleeders is drawn (exponential, the tissue's mean), and so is each bleeder's rate
//   (log-uniform) and venous pressure (uniform), all from the session seed's "bleeding" stream in
//   the order of the cuts, so a replay opens the same bleeders.
// - Flow: a bleeder is a vessel of conductance g driven by its venous pressure: g (P_venous - P)
//   into the cavity while the cavity pressure P is below it (tamponade above), g = rate / P_venous
//   (its rate is what it bleeds into an undistended cavity). The distension model integrates the
//   sum exactly (engine/distension.hpp, BloodSource).
// - In the fluid: a bleeder's blood first stays in a plume at the bleeder (radius plume_radius_m)
//   and spreads into the cavity fluid with time constant plume_spread_s; the mixed blood leaves with
//   the fluid that leaves the cavity (outflow, absorption, a perforation's leak) at the rate
//   out-flow / cavity volume, each exactly over a tick.
// - The view: blood attenuates light by Beer-Lambert, optical depth blood_extinction_per_m x blood
//   volume fraction x path; the view is clouded when less than clouded_transmittance of the light
//   crosses view_distance_m along the optical axis.
// - Coagulation: the loop electrode with the coagulation pedal held, within coag_reach_m of a
//   bleeder for coag_time_s, seals it.
// Sized at construction; nothing allocates per tick.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "base/random.hpp"
#include "engine/distension.hpp"
#include "engine/resection.hpp"

namespace hysim::engine {

//! How one vascular tissue bleeds when cut (modelling values: clinical-facts.md gives none; they
//! are set so a careful resection at a distending pressure loses little blood into the view, and
//! one at a low pressure clouds it within a minute; docs/fluid.md).
struct TissueBleeding {
  double cut_per_bleeder_m3 = 20e-9;  //!< mean volume cut between two bleeders [m^3]
  double rate_min_m3_per_s = 0.5e-6 / 60.0, rate_max_m3_per_s = 2.0e-6 / 60.0;  //!< into an empty cavity
  double venous_min_pa = 2000.0, venous_max_pa = 4000.0;                        //!< its venous pressure [Pa]
};

struct BleedingConfig {
  //! Endometrium (and a polyp's tissue): oozing venules, 0.5-2 mL/min, 15-30 mmHg.
  TissueBleeding endometrium{30e-9, 0.5e-6 / 60.0, 2.0e-6 / 60.0, 2000.0, 4000.0};
  //! Myometrium under a myoma (its bed): larger sinuses, 1-6 mL/min, 30-60 mmHg.
  TissueBleeding myometrium{15e-9, 1.0e-6 / 60.0, 6.0e-6 / 60.0, 4000.0, 8000.0};
  //! A polyp's stalk (its feeding vessel): 1-4 mL/min, 35-65 mmHg.
  TissueBleeding stalk{6e-9, 1.0e-6 / 60.0, 4.0e-6 / 60.0, 4666.0, 8666.0};
  double plume_radius_m = 3.0e-3;       //!< blood near a bleeder stays in a sphere this big [m]
  double plume_spread_s = 3.0;          //!< ... and spreads into the cavity fluid this fast [s]
  double cavity_base_volume_m3 = 1e-6;  //!< fluid in the collapsed cavity and the sheath [m^3]
  //! Optical depth per metre per unit blood volume fraction: 1 % blood dims light to 1/e in 5 mm.
  double blood_extinction_per_m = 2.0e4;
  double view_distance_m = 0.010;      //!< the view is judged this far along the optical axis [m]
  double clouded_transmittance = 0.5;  //!< clouded below this transmittance [-]
  double coag_reach_m = 1.0e-3;        //!< beyond the loop's radius, around its centre [m]
  double coag_time_s = 0.3;            //!< touched this long with the coagulation current: sealed [s]
};

struct Bleeder {
  Vec3 position_m{0, 0, 0};  //!< on the wound [m]
  VascularTissue tissue = VascularTissue::endometrium;
  double conductance_m3_per_s_pa = 0.0;  //!< g [m^3/(s Pa)]
  double venous_pressure_pa = 0.0;
  double opened_t_s = 0.0;
  double stopped_t_s = -1.0;  //!< when coagulation sealed it [s]; negative: open
  double coag_s = 0.0;        //!< coagulation time received [s]
  double plume_m3 = 0.0;      //!< blood in its plume [m^3]
  double bled_m3 = 0.0;       //!< blood it has added [m^3]
  bool flowing = false;       //!< the cavity was below its venous pressure at the last tick's start
  bool open() const { return stopped_t_s < 0.0; }
  //! Its rate into an undistended cavity [m^3/s].
  double rate_m3_per_s() const { return conductance_m3_per_s_pa * venous_pressure_pa; }
};
inline constexpr std::size_t kMaxBleeders = 128;

class Bleeding {
 public:
  Bleeding(const BleedingConfig& config, std::uint64_t session_seed);

  //! The open bleeders below whose venous pressure the cavity is (pressure at the tick's start),
  //! for the distension tick; marks which of them flow.
  BloodSource source(double cavity_pressure_pa);
  //! After the distension tick: each flowing bleeder's blood into its plume, plumes into the mixed
  //! fluid, the mixed blood out with the fluid leaving the cavity.
  void flow(const Distension& distension, double dt_s);
  //! Opens the bleeders this tick's cuts reached (engine/resection.hpp, CutWound).
  void open(std::span<const CutWound> wounds, double t_s);
  //! Opens one bleeder of a known rate (into an undistended cavity) and venous pressure; when all
  //! kMaxBleeders are open, the last one takes its flow as well.
  void open_bleeder(const Vec3& at, VascularTissue tissue, double rate_m3_per_s, double venous_pa, double t_s);
  //! The loop electrode with the coagulation current, its centre at loop_centre_m: seals what it
  //! touches long enough.
  void coagulate(const Vec3& loop_centre_m, double loop_radius_m, double dt_s, double t_s);
  //! Counts the tick as clouded when the view along view_dir from eye_m is (see BleedingConfig).
  void observe_view(const Vec3& eye_m, const Vec3& view_dir, double dt_s);

  //! Optical depth of the blood along the segment from eye_m, distance_m along unit dir [-].
  double optical_depth(const Vec3& eye_m, const Vec3& dir, double distance_m) const;
  //! Light left after view_distance_m along the optical axis [-].
  double view_transmittance(const Vec3& eye_m, const Vec3& view_dir) const;
  //! Blood volume fraction of the mixed cavity fluid [-].
  double mixed_fraction() const;
  //! Blood volume fraction in bleeder i's plume, on top of the mixed fluid [-].
  double plume_fraction(std::size_t i) const;
  double mixed_blood_m3() const { return mixed_m3_; }
  double cavity_volume_m3() const { return cavity_m3_; }

  std::span<const Bleeder> bleeders() const { return {bleeders_.data(), count_}; }
  std::uint32_t opened() const { return static_cast<std::uint32_t>(count_); }
  std::uint32_t stopped() const;
  //! Open bleeders that bled at the last tick.
  std::uint32_t flowing() const;
  double clouded_s() const { return clouded_s_; }
  double bled_m3() const { return bled_m3_; }
  const BleedingConfig& config() const { return config_; }
  //! Folds the bleeding state into a hash.
  std::uint64_t hash(std::uint64_t seed) const;
  //! Sets the mixed blood directly (tests of the exchange law).
  void set_mixed_blood_m3(double v) { mixed_m3_ = v; }

 private:
  const TissueBleeding& tissue(VascularTissue t) const;

  BleedingConfig config_;
  base::Rng rng_;
  std::array<Bleeder, kMaxBleeders> bleeders_{};
  std::size_t count_ = 0;
  std::array<double, kVascularTissueCount> cut_m3_{};   //!< cut since the last bleeder, per tissue
  std::array<double, kVascularTissueCount> next_m3_{};  //!< cut volume the next bleeder opens at
  double mixed_m3_ = 0.0;                               //!< blood mixed in the cavity fluid [m^3]
  double cavity_m3_ = 1e-6;                             //!< fluid in the cavity at the last tick [m^3]
  double clouded_s_ = 0.0;
  double bled_m3_ = 0.0;
};

}  // namespace hysim::engine
