// Trainee metrics of one session (HystSim / HYST Mentor families, ../shared/clinical-facts.md):
// economy (duration, scope path length with jitter filtered, camera steadiness and alignment), safety (contact forces,
// wall contacts above the perforation-risk threshold), visualisation (fraction of the cavity seen, both tubal ostia and
// each pathology seen, and when), fluid used. Fed once per tick; no allocation per tick.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace hysim::engine {

struct MetricsConfig {
  double tick_s = 0.001;             //!< tick period [s]
  double safety_force_n = 1.0;       //!< contact force above which time is counted unsafe [N]
  double perforation_force_n = 2.5;  //!< wall force counted as a perforation-risk contact [N]
  //! A risk contact ends (and the next can be counted) once the force falls below this share of
  //! perforation_force_n: a press that flickers about the threshold counts once [-].
  double perforation_release_fraction = 0.8;
  //! ... and has stayed below it this long: a hand eases off for longer than the force on a wall
  //! chatters (the god-object pressed at the wall swings 1.8-3 N within 5 ms) [s].
  double perforation_release_hold_s = 0.1;
  //! The scope path is the path of the tip low-passed with this time constant (a hand moves below a
  //! few hertz; the proxy's chatter on a wall flips at the tick rate) [s] ...
  double path_filter_s = 0.05;
  //! ... counted in chords between points at least this far apart: jitter of the tip resting on the
  //! wall, or a trembling hand, adds nothing [m].
  double path_dead_band_m = 0.5e-3;
  std::size_t trace_capacity = 20000;  //!< samples kept for the report's plots (decimated)
};

//! What the loop observed in one tick.
struct TickObservation {
  Eigen::Vector3d scope_tip_m{0, 0, 0};  //!< scope tip position [m]
  Eigen::Vector3d view_dir{0, 0, 1};     //!< unit viewing direction
  Eigen::Vector3d image_up{0, 1, 0};     //!< unit image-up direction of the camera
  Eigen::Vector3d anterior{0, 1, 0};     //!< unit toward the patient's anterior wall (the true "up")
  double contact_force_n = 0.0;          //!< magnitude of the tool-tissue force [N]
  bool wall_contact = false;             //!< the force acts on the organ wall (not a pathology)
  double inflow_m3_per_s = 0.0;          //!< distension fluid flow into the cavity [m^3/s]
  double pressure_pa = 0.0;              //!< cavity pressure [Pa]
  double removed_m3 = 0.0;               //!< pathology volume removed so far (resection) [m^3]
  double deficit_m3 = 0.0;               //!< fluid deficit so far (inflow - outflow) [m^3]
};

//! A named thing the trainee should see (a tubal ostium, a pathology).
struct Target {
  std::string name;
  bool seen = false;
  double first_seen_s = -1.0;  //!< session time when first in view [s], -1 if never
};

struct TraceSample {
  double t_s;
  double force_n;
  double pressure_pa;
  Eigen::Vector3d tip_m;
  double removed_m3;  //!< pathology volume removed so far (resection) [m^3]
  double deficit_m3;  //!< fluid deficit so far [m^3]
};

struct SessionMetrics {
  double duration_s = 0.0;
  double scope_path_length_m = 0.0;
  double camera_steadiness_rad_per_s = 0.0;  //!< RMS angular speed of the view direction [rad/s]
  //! Camera alignment: mean angle between the image's up and the patient's anterior, both seen
  //! across the optical axis (the horizon kept level; 0 = always upright) [rad].
  double camera_misalignment_rad = 0.0;
  double max_force_n = 0.0;
  double mean_contact_force_n = 0.0;  //!< mean over ticks in contact [N]
  double time_above_safety_s = 0.0;
  int perforation_risk_contacts = 0;   //!< wall contacts rising above the threshold
  double surface_seen_fraction = 0.0;  //!< of the cavity surface area, [0, 1]
  double fluid_used_m3 = 0.0;
  std::vector<Target> targets;
};

class MetricsRecorder {
 public:
  //! targets: names of the landmarks to track; sizes every buffer up front.
  MetricsRecorder(const MetricsConfig& config, const std::vector<std::string>& targets);

  //! One tick of observations (allocation-free).
  void observe(const TickObservation& obs);
  //! Marks target i as in view now.
  void target_in_view(std::size_t target);
  //! The cavity surface fraction seen so far, from the visibility pass.
  void set_surface_seen_fraction(double fraction) { metrics_.surface_seen_fraction = fraction; }

  const SessionMetrics& metrics() const { return metrics_; }
  const std::vector<TraceSample>& trace() const { return trace_; }

 private:
  MetricsConfig config_;
  double path_gain_ = 1.0;  //!< the low-pass filter's gain per tick
  SessionMetrics metrics_;
  std::vector<TraceSample> trace_;
  std::uint64_t ticks_ = 0;
  std::uint64_t contact_ticks_ = 0;
  std::uint64_t trace_stride_ = 1;
  double force_sum_ = 0.0;
  double angular_speed_sq_sum_ = 0.0;
  double misalignment_sum_rad_ = 0.0;
  bool have_previous_ = false;
  bool above_perforation_ = false;
  double below_release_s_ = 0.0;  //!< how long a risk contact's force has been below its release level [s]
  Eigen::Vector3d previous_tip_{0, 0, 0};
  Eigen::Vector3d path_filtered_{0, 0, 0};  //!< the low-passed tip
  Eigen::Vector3d path_anchor_{0, 0, 0};    //!< the last point the path was counted to
  Eigen::Vector3d previous_dir_{0, 0, 1};
};

}  // namespace hysim::engine
