// The last stage of a session: the summary line, the report (report.json, report.html) and the
// screenshot of the final view.
#pragma once

#include <ostream>
#include <string>

#include "engine/session_load.hpp"
#include "engine/sight.hpp"

namespace hysim::engine {

//! Prints the summary line, writes the report into `report` and the screenshot to `screenshot`
//! (each when not empty). Returns the exit code: 0, or 1 when an output could not be written.
int finish(LoadedSession& l, const std::string& case_name, const SightTracker& sight, const std::string& report,
           const std::string& screenshot, std::ostream& out, std::ostream& err);

}  // namespace hysim::engine
