// The procedure score: the session's raw metrics (report.json) mapped to points in four groups,
// like the published simulator scores (../shared/clinical-facts.md, "What trainee metrics proved
// meaningful"): economy (time, scope path, camera alignment: Panel et al. 2018), resection
// (removed against the target, residual, healthy tissue removed, chips left), safety (forces,
// perforation, fluid deficit and pressure, bleeders left open) and visualisation (time with a
// clouded view, surface and targets seen). docs/score.md gives every term.
//
// A term maps one raw metric x to points linearly: 100 at or better than `good`, 0 at or worse than
// `bad`. A group is the weighted mean of its terms' points; the total is the mean of the groups the
// session has (an inspection has no resection group). Each term names the report.json field it
// reads, so every number can be traced.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "engine/report.hpp"

namespace hysim::engine {

enum class ScoreGroup : std::uint8_t { economy, resection, safety, visualisation };
inline constexpr std::size_t kScoreGroupCount = 4;
const char* to_string(ScoreGroup group);

struct ScoreTerm {
  ScoreGroup group = ScoreGroup::economy;
  std::string name;    //!< "procedure time"
  std::string metric;  //!< the report.json field it reads, e.g. "metrics.duration_s"
  double value = 0.0;  //!< the raw metric, in that field's unit
  double good = 0.0;   //!< value worth 100 points
  double bad = 1.0;    //!< value worth 0 points
  double weight = 1.0;
  double points = 0.0;  //!< [0, 100]
};

struct ProcedureScore {
  std::vector<ScoreTerm> terms;
  //! Per group (ScoreGroup order): its points [0, 100], empty when the session has no such term.
  std::optional<double> groups[kScoreGroupCount];
  double total = 0.0;
  std::optional<double> group(ScoreGroup g) const { return groups[static_cast<std::size_t>(g)]; }
};

//! Points of a raw value between its good and bad anchors (either order) [0, 100].
double term_points(double value, double good, double bad);

//! Scores a session from what its report states.
ProcedureScore score_session(const ReportInput& in);

}  // namespace hysim::engine
