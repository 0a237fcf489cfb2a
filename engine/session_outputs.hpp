// The last stage of a session: the summary line, the report (report.json, report.html) and the
// screenshot of the final view.
#pragma once

#include <optional>
#include <ostream>
#include <string>

#include "engine/report.hpp"
#include "engine/session_load.hpp"
#include "engine/sight.hpp"

namespace hysim::engine {

//! What the session's report states (metrics, resection, fluid, bleeding, complications).
ReportInput session_report_input(const LoadedSession& l, const std::string& case_name, const SightTracker& sight);

//! Where a session's result goes in the trainee's history (engine/history.hpp).
struct HistoryTarget {
  bool enabled = true;
  std::string trainee = "anonymous";
  std::string db;  //!< SQLite file or postgresql:// URI; empty: $HYSIM_HISTORY_DB, else default_history_path()
};

//! Prints the summary lines (the score against `reference` when there is one), writes the report
//! into `report` and the screenshot to `screenshot` (each when not empty), and appends the result to
//! the history. Returns the exit code: 0, or 1 when an output could not be written (a result the
//! history could not take is kept in a report folder to import later).
int finish(LoadedSession& l, const std::string& case_name, const SightTracker& sight, const std::string& report,
           const std::string& screenshot, const std::optional<ReferenceScore>& reference, const HistoryTarget& history,
           std::ostream& out, std::ostream& err);

}  // namespace hysim::engine
