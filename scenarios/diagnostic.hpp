// One problem found in an input file, positioned like a compiler error so editors can jump to it:
// `FILE:LINE:COL: key.path: what is wrong (allowed: ...)`.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace hysim::scenarios {

struct Diagnostic {
  std::string file;          //!< file name as the user gave it
  std::uint32_t line = 1;    //!< 1-based line
  std::uint32_t column = 1;  //!< 1-based column
  std::string key_path;      //!< e.g. "pathology[1].stalk_width_mm", or "<toml>" for syntax errors
  std::string message;       //!< what is wrong
  std::string allowed;       //!< what would be accepted; empty when there is nothing to say

  //! The one-line form `FILE:LINE:COL: key.path: message (allowed: ...)`.
  std::string format() const;
};

//! Most errors reported per file; the rest are summarised in one extra line.
inline constexpr std::size_t kMaxDiagnosticsPerFile = 50;

//! Formats every diagnostic (one per line, capped at kMaxDiagnosticsPerFile plus a summary line).
std::string format_all(const std::vector<Diagnostic>& diagnostics);

}  // namespace hysim::scenarios
