// An instructor's case file (TOML, documented in scenarios/cases/TEMPLATE.toml): what a session is
// made of, with values or {min, max} ranges the seed draws from. parse_case() validates everything
// before anything runs and reports every problem with its position.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "scenarios/diagnostic.hpp"
#include "scenarios/fluid.hpp"
#include "scenarios/pathology_params.hpp"

namespace hysim::scenarios {

//! The case file format this build reads (`format = 1`).
inline constexpr std::int64_t kCaseFormat = 1;
//! Largest case file read [bytes].
inline constexpr std::size_t kMaxCaseBytes = 1 << 20;
//! Most pathology instances one case may ask for (sum of the largest counts).
inline constexpr int kMaxPathologies = 10;

//! A value given as a number (min == max) or a {min, max} range drawn uniformly from the seed.
struct Range {
  double min = 0.0;
  double max = 0.0;
  bool fixed() const { return min == max; }
};

enum class TaskKind { inspect, find_and_identify, resect };
//! What a perforation of the wall does to the procedure ([task] on_perforation): it ends there
//! ("end", the default: a perforation ends a real procedure), or the session goes on ("continue").
enum class OnPerforation { end, continue_procedure };
//! How the split tip is chosen: never, always, or drawn (probability kSplitTipProbability).
enum class SplitTip { no, yes, random };
inline constexpr double kSplitTipProbability = 0.25;

//! A position in the case file (1-based).
struct SourcePos {
  std::uint32_t line = 1;
  std::uint32_t column = 1;
};

//! How many pathologies one [[pathology]] entry stands for.
struct CountSpec {
  int min = 1;
  int max = 1;
  bool clinical = false;  //!< "random": 1, or 2-3 with the clinical 20 % of multiple polyps
};
inline constexpr double kMultipleProbability = 0.20;

//! One [[pathology]] entry; an unset optional means "drawn from the clinical default".
struct PathologySpec {
  SourcePos where;                    //!< the entry's table in the file
  SourcePos location_where;           //!< its location key (the table when absent)
  std::optional<PathologyType> type;  //!< nullopt: "random" (myoma or polyp)
  CountSpec count;
  std::vector<std::string> regions;  //!< allowed locations; empty: drawn by clinical weights
  // Polyp
  std::optional<Range> length_mm;
  std::optional<Range> width1_mm;
  std::optional<Range> width2_mm;  //!< unset with width1 set: a round cross-section
  std::optional<PolypBase> base;   //!< nullopt: drawn 50:50
  SplitTip split_tip = SplitTip::no;
  // Myoma
  std::optional<Range> diameter_mm;
  unsigned figo_mask = 0b111;  //!< bit t set: FIGO type t allowed; drawn 86:298:81
  std::optional<Range> intramural_fraction;
  // Peduncle
  std::optional<Range> stalk_width_mm;
  std::optional<Range> stalk_length_mm;
  //! The surface perturbation's octaves (fixed values); nullopt: the type's default octaves, empty:
  //! the undistorted design.
  std::optional<std::vector<pathology::PerturbationOctave>> perturbation;
};

//! A validated case.
struct CaseSpec {
  std::string file;  //!< name as given (for messages)
  std::string text;  //!< the full file text (stored in recordings)
  std::string title;
  std::string briefing;
  TaskKind task = TaskKind::inspect;
  double time_limit_s = 0.0;                          //!< [s]
  Energy energy = Energy::cold;                       //!< [task] energy: the current the instruments cut with
  OnPerforation on_perforation = OnPerforation::end;  //!< [task] on_perforation
  FluidSpec fluid;                                    //!< [fluid]: medium, mean arterial pressure, deficit limits
  std::optional<std::uint64_t> seed;                  //!< fixed seed: every session of this case is the same
  std::vector<std::pair<std::string, Range>> organ;   //!< parameters the case sets (by table name)
  std::vector<PathologySpec> pathologies;
};

//! A parsed case, or every problem found in it.
struct CaseLoad {
  std::optional<CaseSpec> spec;  //!< set only when diagnostics is empty
  std::vector<Diagnostic> diagnostics;
  bool ok() const { return diagnostics.empty(); }
};

//! Parses and validates case text; `file` names it in diagnostics.
CaseLoad parse_case(std::string_view text, std::string_view file);

//! Reads and validates a case file (unreadable or oversized files are diagnostics too).
CaseLoad load_case_file(const std::filesystem::path& path);

std::string_view to_string(TaskKind task);

}  // namespace hysim::scenarios
