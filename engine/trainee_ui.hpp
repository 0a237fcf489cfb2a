// The trainee's screens in a session window, on Dear ImGui over the frame: the start screen (the
// case library and a random patient, the trainee's name), the pause menu and the debrief with the
// report's figures. The widgets are ImGui calls run inside the renderer's interface frame
// (Renderer::set_ui with ui_over_frame); GLFW and GL stay in render. docs/session.md.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "engine/report.hpp"
#include "engine/score.hpp"
#include "render/renderer.hpp"

namespace hysim::engine {

//! A case of the library the start screen lists.
struct LibraryCase {
  std::string path;  //!< the case file; empty: the built-in random patient
  std::string title;
  std::string briefing;
};

//! The case library's folder: $HYSIM_CASE_DIR when set, else the shipped scenarios/cases.
std::filesystem::path case_library_dir();

//! "Random patient" (the built-in random case) first, then every valid case file in `dir` but the
//! template and random.toml, by file name, with its title and briefing (an invalid file is left out).
std::vector<LibraryCase> case_library(const std::filesystem::path& dir);

//! What the trainee chose on the start screen.
struct StartChoice {
  std::string case_path;  //!< empty: a random patient
  std::string trainee;
};

//! Shows the start screen in `window` until Start (the button, or Enter) is chosen: the choice; or
//! the window closed: nothing. `trainee` fills the name field.
std::optional<StartChoice> run_start_screen(render::Renderer& window, const std::vector<LibraryCase>& library,
                                            const std::string& trainee);

//! The pause menu's answer for a frame.
enum class PauseChoice : std::uint8_t { none, resume, end, quit };
//! The pause menu's widgets (inside an interface frame): Resume (or Esc, which the caller handles),
//! End session (or `enter`, Enter pressed this frame: the report is written and the debrief shown),
//! Quit (the report is still written, no debrief).
PauseChoice pause_menu(bool enter);

//! One figure of the debrief.
struct DebriefRow {
  std::string label, value;
};
//! The report's figures as the debrief shows them: the score (each group and the total), time,
//! path, max force, cavity seen, targets, complications, the fluid deficit, a resection's figures,
//! and where report.json was written (`report_dir`; empty: not written).
std::vector<DebriefRow> debrief_rows(const ReportInput& in, const ProcedureScore& score, const std::string& report_dir);

//! Shows the debrief in `window` under `heading` until it is closed, or Enter or Esc is pressed.
void run_debrief(render::Renderer& window, const std::string& heading, const std::vector<DebriefRow>& rows);

}  // namespace hysim::engine
