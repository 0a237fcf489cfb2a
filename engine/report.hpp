// The instructor's session report: report.json (every number) and a self-contained report.html
// (the case, the numbers, and inline-SVG plots of force over time, the scope path and a map of the
// inspected cavity surface) that opens in any browser with no network.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "base/expected.hpp"
#include "engine/metrics.hpp"

namespace hysim::engine {

//! One pathology's resection, as the report states it.
struct ResectedPathology {
  std::string name;
  bool myoma = false;              //!< a myoma (else a polyp)
  double volume_m3 = 0.0;          //!< its tissue at the start [m^3]
  double removed_fraction = 0.0;   //!< by volume [-]
  double target_fraction = 0.95;   //!< what completes it [-]
  double residual_base_m3 = 0.0;   //!< pathology left on the wall [m^3]
  double residual_height_m = 0.0;  //!< how far it still stands above the wall (the stalk left) [m]
  bool peduncle_cut = false;       //!< cut off or torn from its base
  bool taken_out = false;          //!< out through the cervix once free
};

struct ResectionReport {
  std::vector<ResectedPathology> pathologies;
  double healthy_removed_m3 = 0.0;  //!< wall (myometrium) cut away [m^3]
  std::uint32_t cuts = 0;           //!< strokes of the active loop that removed tissue
  std::uint32_t chips_left = 0;     //!< chips and free pieces still in the cavity
  std::uint32_t chips_out = 0;      //!< chips taken out
  std::uint32_t perforations = 0;
  std::optional<double> time_to_complete_s;  //!< every target reached and nothing left inside [s]
};

//! The distension fluid over the session, as the report states it (docs/fluid.md).
struct FluidReport {
  std::string medium;                      //!< "glycine-1.5", ...
  double deficit_m3 = 0.0;                 //!< inflow - outflow at the end [m^3]
  double absorbed_m3 = 0.0;                //!< into the patient: always-open path and opened sinuses [m^3]
  double absorbed_opened_m3 = 0.0;         //!< of which through sinuses the resection opened [m^3]
  double leaked_m3 = 0.0;                  //!< out through a perforation [m^3]
  double warning_m3 = 0.0, stop_m3 = 0.0;  //!< the case's deficit levels [m^3]
  double mean_arterial_pressure_pa = 0.0;  //!< the patient's [Pa]
  double peak_pressure_pa = 0.0, mean_pressure_pa = 0.0;
  double above_map_fraction = 0.0;              //!< share of the session above the mean arterial pressure [-]
  std::optional<double> warning_t_s, stop_t_s;  //!< when the deficit passed each level [s]
};

//! The bleeders a resection opened and the blood in the view (docs/fluid.md, "Bleeding").
struct BleedingReport {
  std::uint32_t opened = 0, stopped = 0;  //!< bleeders opened by cuts, sealed by coagulation
  std::uint32_t left_flowing = 0;         //!< open and bleeding at the end
  double bled_m3 = 0.0;                   //!< blood into the cavity [m^3]
  double clouded_s = 0.0;                 //!< time with a clouded view [s]
  double end_transmittance = 1.0;         //!< light left 10 mm along the view at the end [-]
};

//! The built-in demonstration's score on the same case and seed: the expert reference.
struct ReferenceScore {
  double groups[4] = {0, 0, 0, 0};  //!< economy, resection, safety, visualisation [0, 100]
  bool has_group[4] = {false, false, false, false};
  double total = 0.0;
  double duration_s = 0.0;
};

struct ReportedComplication {
  std::string kind;  //!< "perforation", "myoma_detached", "chips_left", "fluid_overload"
  double t_s = 0.0;
};

struct ReportInput {
  std::string case_name;  //!< case file name, or "random"
  std::string trainee;    //!< who trained (--trainee; the history's key)
  std::string date_utc;   //!< when the session ended, ISO 8601 UTC
  std::string briefing;   //!< the trainee's briefing text
  std::uint64_t seed = 0;
  std::string hysim_version;      //!< version and git hash
  std::string pathology_summary;  //!< one line per pathology
  SessionMetrics metrics;
  std::vector<TraceSample> trace;
  std::vector<Eigen::Vector3d> surface_centroids_m;  //!< cavity triangles (for the coverage map)
  std::vector<std::uint8_t> surface_seen;            //!< one per centroid
  double safety_force_n = 1.0;
  double perforation_force_n = 2.5;
  std::optional<ResectionReport> resection;  //!< a resect case
  FluidReport fluid;
  std::optional<BleedingReport> bleeding;  //!< a resect case
  std::vector<ReportedComplication> complications;
  std::optional<ReferenceScore> reference;  //!< --reference: the demonstration on the same patient
};

//! Figures report.json derives from the raw ones (the score reads them; docs/score.md).
struct DerivedFigures {
  double removed_of_target = 0.0;           //!< volume-weighted mean of min(1, removed / target) [-]
  std::optional<double> max_polyp_stalk_m;  //!< highest residual of a polyp above its base plane [m]
  std::uint32_t myomas_detached = 0;        //!< myomas cut off their base (they float free)
  double targets_seen_fraction = 0.0;       //!< landmarks and pathologies seen [-]
  double clouded_fraction = 0.0;            //!< clouded time / duration [-]
  double pathology_volume_m3 = 0.0;         //!< all the pathology of the case [m^3]
};
DerivedFigures derived_figures(const ReportInput& in);

//! report.json as a string (also embedded in the HTML).
std::string report_json(const ReportInput& in);
//! The HTML page as a string.
std::string report_html(const ReportInput& in);
//! Writes DIR/report.json and DIR/report.html (creating DIR); error names the path.
//! Why `dir` cannot take a report, before a session starts (a file in its place, a folder named
//! report.json inside it, a missing parent); empty if it can.
std::optional<std::string> report_problem(const std::filesystem::path& dir);
Status write_report(const std::filesystem::path& dir, const ReportInput& in);

}  // namespace hysim::engine
