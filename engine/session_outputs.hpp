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

//! Prints the summary lines (the score against `reference` when there is one), writes the report
//! into `report` and the screenshot to `screenshot` (each when not empty). Returns the exit code:
//! 0, or 1 when an output could not be written.
int finish(LoadedSession& l, const std::string& case_name, const SightTracker& sight, const std::string& report,
           const std::string& screenshot, const std::optional<ReferenceScore>& reference, std::ostream& out,
           std::ostream& err);

}  // namespace hysim::engine
