#include "engine/score.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hysim::engine {

const char* to_string(ScoreGroup group) {
  switch (group) {
    case ScoreGroup::economy:
      return "economy";
    case ScoreGroup::resection:
      return "resection";
    case ScoreGroup::safety:
      return "safety";
    case ScoreGroup::visualisation:
      return "visualisation";
  }
  return "economy";
}

double term_points(double value, double good, double bad) {
  if (!std::isfinite(value)) return 0.0;
  if (good == bad) return value == good ? 100.0 : 0.0;
  return 100.0 * std::clamp((bad - value) / (bad - good), 0.0, 1.0);
}

namespace {

// The anchors (docs/score.md says where each comes from). Time and path scale with the work: an
// inspection, then each cubic centimetre of pathology to resect.
constexpr double kInspectionTimeS = 60.0;     //!< an expert's inspection of the cavity [s]
constexpr double kTimePerCm3S = 150.0;        //!< an expert's resection pace [s per cm^3]
constexpr double kInspectionPathMm = 250.0;   //!< scope path of an expert inspection [mm]
constexpr double kPathPerCm3Mm = 600.0;       //!< scope path an expert adds per cm^3 resected [mm]
constexpr double kBadOverGood = 3.0;          //!< time and path worth 0 at this multiple of the good one
constexpr double kGoodMisalignmentDeg = 5.0;  //!< horizon kept within 5 degrees: level
constexpr double kBadMisalignmentDeg = 45.0;  //!< the image half turned on its side
// Healthy wall taken: a careful hand takes a little with the base (more with a large intramural
// myoma, whose bed is wall): 50 mm^3 + 10 % of the pathology is worth 100, 500 mm^3 + 50 % nothing.
constexpr double kHealthyGoodMm3 = 50.0, kHealthyGoodShare = 0.10;
constexpr double kHealthyBadMm3 = 500.0, kHealthyBadShare = 0.50;
constexpr double kStalkGoodMm = 0.5;           //!< a base cut flush with the wall [mm]
constexpr double kStalkBadMm = 4.0;            //!< a stalk left standing: recurrence
constexpr double kChipsBad = 10.0;             //!< chips left in the cavity worth 0
constexpr double kSafeForceN = 1.0;            //!< MetricsConfig::safety_force_n
constexpr double kBadForceN = 3.3;             //!< the device limit: pressed as hard as the device can
constexpr double kBadAboveSafetyS = 10.0;      //!< time above the safe force worth 0 [s]
constexpr double kBadRiskContacts = 10.0;      //!< perforation-risk contacts worth 0
constexpr double kGoodDeficitOfWarning = 0.2;  //!< deficit worth 100: a fifth of the warning level
constexpr double kBadAboveMap = 0.5;           //!< half the session above the mean arterial pressure
constexpr double kBadBleedersLeft = 5.0;       //!< bleeders left bleeding at the end worth 0
constexpr double kBadCloudedFraction = 0.3;    //!< a third of the session without a clear view
constexpr double kGoodSurfaceSeen = 0.8, kBadSurfaceSeen = 0.2;

}  // namespace

ProcedureScore score_session(const ReportInput& in) {
  const DerivedFigures d = derived_figures(in);
  const SessionMetrics& m = in.metrics;
  ProcedureScore score;
  const auto add = [&score](ScoreGroup g, const char* name, const char* metric, double value, double good, double bad,
                            double weight = 1.0) {
    score.terms.push_back({g, name, metric, value, good, bad, weight, term_points(value, good, bad)});
  };
  using G = ScoreGroup;

  // Economy: the work's expected time and path, and the horizon.
  const double cm3 = in.resection ? d.pathology_volume_m3 * 1e6 : 0.0;
  const double good_time = kInspectionTimeS + kTimePerCm3S * cm3;
  const double good_path = kInspectionPathMm + kPathPerCm3Mm * cm3;
  add(G::economy, "procedure time", "metrics.duration_s", m.duration_s, good_time, kBadOverGood * good_time);
  add(G::economy, "scope path", "metrics.scope_path_length_mm", m.scope_path_length_m * 1e3, good_path,
      kBadOverGood * good_path);
  add(G::economy, "camera alignment", "metrics.camera_misalignment_deg",
      m.camera_misalignment_rad * 180.0 / std::numbers::pi, kGoodMisalignmentDeg, kBadMisalignmentDeg);

  if (in.resection) {
    const ResectionReport& r = *in.resection;
    add(G::resection, "removed of the target", "resection.removed_of_target", d.removed_of_target, 1.0, 0.5, 2.0);
    if (d.max_polyp_stalk_m)
      add(G::resection, "polyp stalk left", "resection.max_polyp_stalk_mm", *d.max_polyp_stalk_m * 1e3, kStalkGoodMm,
          kStalkBadMm);
    add(G::resection, "myoma cut free of its base", "resection.myomas_detached", d.myomas_detached, 0.0, 1.0, 2.0);
    const double mm3 = d.pathology_volume_m3 * 1e9;
    add(G::resection, "healthy tissue removed", "resection.healthy_removed_mm3", r.healthy_removed_m3 * 1e9,
        kHealthyGoodMm3 + kHealthyGoodShare * mm3, kHealthyBadMm3 + kHealthyBadShare * mm3);
    add(G::resection, "chips left", "resection.chips_left", r.chips_left, 0.0, kChipsBad);
  }

  add(G::safety, "peak force", "metrics.max_force_n", m.max_force_n, kSafeForceN, kBadForceN);
  add(G::safety, "time above the safe force", "metrics.time_above_safety_s", m.time_above_safety_s, 0.0,
      kBadAboveSafetyS);
  add(G::safety, "perforation-risk contacts", "metrics.perforation_risk_contacts", m.perforation_risk_contacts, 0.0,
      kBadRiskContacts);
  if (in.resection) {
    add(G::safety, "perforations", "resection.perforations", in.resection->perforations, 0.0, 1.0, 2.0);
    add(G::safety, "fluid deficit", "fluid.deficit_ml", in.fluid.deficit_m3 * 1e6,
        kGoodDeficitOfWarning * in.fluid.warning_m3 * 1e6, in.fluid.stop_m3 * 1e6);
    add(G::safety, "time above the mean arterial pressure", "fluid.above_map_fraction", in.fluid.above_map_fraction,
        0.0, kBadAboveMap);
  }
  if (in.bleeding)
    add(G::safety, "bleeders left bleeding", "bleeding.left_flowing", in.bleeding->left_flowing, 0.0, kBadBleedersLeft);

  if (in.bleeding)
    add(G::visualisation, "time with a clouded view", "bleeding.clouded_fraction", d.clouded_fraction, 0.0,
        kBadCloudedFraction, 2.0);
  add(G::visualisation, "cavity surface seen", "metrics.surface_seen_fraction", m.surface_seen_fraction,
      kGoodSurfaceSeen, kBadSurfaceSeen);
  add(G::visualisation, "landmarks and pathologies seen", "metrics.targets_seen_fraction", d.targets_seen_fraction, 1.0,
      0.0);

  // Groups: weighted means of their terms; the total: the mean of the groups present.
  double sum[kScoreGroupCount] = {}, weight[kScoreGroupCount] = {};
  for (const ScoreTerm& t : score.terms) {
    sum[static_cast<std::size_t>(t.group)] += t.weight * t.points;
    weight[static_cast<std::size_t>(t.group)] += t.weight;
  }
  double total = 0.0;
  int groups = 0;
  for (std::size_t g = 0; g < kScoreGroupCount; ++g) {
    if (weight[g] <= 0.0) continue;
    score.groups[g] = sum[g] / weight[g];
    total += *score.groups[g];
    ++groups;
  }
  score.total = groups ? total / groups : 0.0;
  return score;
}

}  // namespace hysim::engine
