#include "engine/trainee_ui.hpp"

#include <imgui.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "engine/session_view.hpp"
#include "scenarios/case.hpp"

namespace hysim::engine {

std::filesystem::path case_library_dir() {
  if (const char* env = std::getenv("HYSIM_CASE_DIR"); env && *env) return env;
  return HYSIM_CASE_LIBRARY_DIR;
}

std::vector<LibraryCase> case_library(const std::filesystem::path& dir) {
  std::vector<LibraryCase> cases;
  cases.push_back({"", "Random patient",
                   "A new patient drawn at random: inspect the cavity, find both tubal ostia "
                   "and every pathology."});
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const std::filesystem::path& p = entry.path();
    if (p.extension() == ".toml" && p.filename() != "TEMPLATE.toml" && p.filename() != "random.toml")
      files.push_back(p);
  }
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    const scenarios::CaseLoad load = scenarios::load_case_file(f);
    if (!load.ok()) continue;
    cases.push_back({f.string(), load.spec->title.empty() ? f.stem().string() : load.spec->title, load.spec->briefing});
  }
  return cases;
}

namespace {

// A centred ImGui window covering `fraction` of the frame, without decorations.
bool begin_panel(const char* name, float fraction) {
  const ImVec2 size = ImGui::GetIO().DisplaySize;
  ImGui::SetNextWindowPos(ImVec2(0.5f * size.x, 0.5f * size.y), ImGuiCond_Always, ImVec2(0.5f, 0.5f));
  ImGui::SetNextWindowSize(ImVec2(fraction * size.x, fraction * size.y), ImGuiCond_Always);
  ImGui::SetNextWindowBgAlpha(0.92f);
  return ImGui::Begin(name, nullptr,
                      ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoCollapse |
                          ImGuiWindowFlags_NoSavedSettings);
}

// Presses of `key` since the last call, from the renderer's counts (every press counts, however
// short: ImGui 1.86 polls key state per frame and loses a tap between two frames).
struct KeyPresses {
  const render::Renderer& window;
  render::Key key;
  std::uint32_t seen = window.key_presses(key);
  std::uint32_t take() {
    const std::uint32_t now = window.key_presses(key), n = now - seen;
    seen = now;
    return n;
  }
};

// One empty frame: the interface draws over black (no scene yet, or none wanted); at most about
// 60 a second (the window has no vsync: the screens would otherwise take a core drawing menus).
void draw_frame(render::Renderer& window) {
  (void)window.draw(render::EndoscopeCamera{}, render::Instrument{}, render::Hud{});
  window.present();
  std::this_thread::sleep_for(std::chrono::milliseconds(16));
}

}  // namespace

std::optional<StartChoice> run_start_screen(render::Renderer& window, const std::vector<LibraryCase>& library,
                                            const std::string& trainee) {
  std::array<char, 128> name{};
  std::snprintf(name.data(), name.size(), "%s", trainee.c_str());
  std::size_t selected = 0;
  bool start = false;
  KeyPresses enter{window, render::Key::enter}, up{window, render::Key::up}, down{window, render::Key::down};
  window.set_ui([&] {
    // Keys typed into the name field are the field's (the renderer does not count them).
    selected = std::min(selected + down.take(), library.size() - 1);
    selected -= std::min<std::size_t>(selected, up.take());
    if (enter.take() > 0) start = true;
    if (begin_panel("hysim: a new session", 0.86f)) {
      ImGui::TextUnformatted("Trainee");
      ImGui::SameLine();
      ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.5f);
      if (ImGui::InputText("##trainee", name.data(), name.size(), ImGuiInputTextFlags_EnterReturnsTrue)) start = true;
      ImGui::Separator();
      ImGui::TextUnformatted("Case (Up/Down, or click)");
      const float list_h = ImGui::GetContentRegionAvail().y * 0.5f;
      if (ImGui::BeginChild("cases", ImVec2(0, list_h), true)) {
        for (std::size_t i = 0; i < library.size(); ++i)
          if (ImGui::Selectable(library[i].title.c_str(), selected == i)) selected = i;
      }
      ImGui::EndChild();
      if (selected < library.size()) {
        ImGui::TextWrapped("%s", library[selected].briefing.c_str());
        if (!library[selected].path.empty()) ImGui::TextDisabled("%s", library[selected].path.c_str());
      }
      ImGui::Separator();
      if (ImGui::Button("Start (Enter)")) start = true;
    }
    ImGui::End();
  });
  while (window.window_open() && !start) draw_frame(window);
  window.set_ui({});
  if (!start) return std::nullopt;
  // One frame saying what happens while the patient is built (seconds on two cores).
  window.set_ui([] {
    if (begin_panel("hysim: preparing", 0.4f)) ImGui::TextWrapped("Preparing the patient...");
    ImGui::End();
  });
  draw_frame(window);
  window.set_ui({});
  StartChoice choice;
  choice.case_path = selected < library.size() ? library[selected].path : std::string();
  choice.trainee = name.data();
  return choice;
}

PauseChoice pause_menu(bool enter) {
  PauseChoice choice = PauseChoice::none;
  if (begin_panel("Paused", 0.4f)) {
    ImGui::TextWrapped("The session is paused: the simulation does not advance.");
    const float w = ImGui::GetContentRegionAvail().x;
    if (ImGui::Button("Resume (Esc)", ImVec2(w, 0))) choice = PauseChoice::resume;
    if (ImGui::Button("End session (Enter): report and debrief", ImVec2(w, 0))) choice = PauseChoice::end;
    if (ImGui::Button("Quit", ImVec2(w, 0))) choice = PauseChoice::quit;
    if (enter) choice = PauseChoice::end;
  }
  ImGui::End();
  return choice;
}

namespace {

std::string format(const char* f, double a) {
  char text[96];
  std::snprintf(text, sizeof text, f, a);
  return text;
}

}  // namespace

std::vector<DebriefRow> debrief_rows(const ReportInput& in, const ProcedureScore& score,
                                     const std::string& report_dir) {
  std::vector<DebriefRow> rows;
  for (std::size_t g = 0; g < kScoreGroupCount; ++g)
    if (score.groups[g])
      rows.push_back(
          {std::string("Score: ") + to_string(static_cast<ScoreGroup>(g)), format("%.0f / 100", *score.groups[g])});
  rows.push_back({"Score: total", format("%.0f / 100", score.total)});
  const SessionMetrics& m = in.metrics;
  rows.push_back({"Time", mm_ss(m.duration_s)});
  rows.push_back({"Scope path", format("%.0f mm", m.scope_path_length_m * 1e3)});
  rows.push_back({"Max force", format("%.2f N", m.max_force_n)});
  rows.push_back({"Perforation-risk contacts", std::to_string(m.perforation_risk_contacts)});
  rows.push_back({"Cavity seen", format("%.1f %%", 100.0 * m.surface_seen_fraction)});
  std::size_t seen = 0;
  for (const Target& t : m.targets) seen += t.seen;
  rows.push_back({"Targets seen", std::to_string(seen) + " of " + std::to_string(m.targets.size())});
  for (const Target& t : m.targets)
    rows.push_back({"  " + t.name, t.seen ? "seen at " + mm_ss(t.first_seen_s) : "not seen"});
  std::string complications;
  for (const ReportedComplication& c : in.complications)
    complications += (complications.empty() ? "" : ", ") + c.kind + " at " + mm_ss(c.t_s);
  rows.push_back({"Complications", complications.empty() ? "none" : complications});
  const FluidReport& f = in.fluid;
  rows.push_back({"Fluid deficit", format("%.0f mL", f.deficit_m3 * 1e6) + " of " + f.medium + " (warning " +
                                       format("%.0f", f.warning_m3 * 1e6) + ", stop " +
                                       format("%.0f mL)", f.stop_m3 * 1e6)});
  if (in.resection) {
    const ResectionReport& r = *in.resection;
    for (const ResectedPathology& p : r.pathologies)
      rows.push_back({"Resected: " + p.name, format("%.1f %%", 100.0 * p.removed_fraction) + " (target " +
                                                 format("%.0f %%)", 100.0 * p.target_fraction)});
    rows.push_back({"Cuts", std::to_string(r.cuts)});
    rows.push_back({"Healthy tissue removed", format("%.0f mm3", r.healthy_removed_m3 * 1e9)});
    rows.push_back({"Chips out / left", std::to_string(r.chips_out) + " / " + std::to_string(r.chips_left)});
    rows.push_back({"Complete", r.time_to_complete_s ? "at " + mm_ss(*r.time_to_complete_s) : "no"});
  }
  rows.push_back({"Report", report_dir.empty() ? "not written (run with --report DIR)"
                                               : (std::filesystem::path(report_dir) / "report.json").string()});
  return rows;
}

void run_debrief(render::Renderer& window, const std::string& heading, const std::vector<DebriefRow>& rows) {
  bool done = false;
  KeyPresses enter{window, render::Key::enter}, escape{window, render::Key::escape};
  window.set_ui([&] {
    if (enter.take() + escape.take() > 0) done = true;
    if (begin_panel("Debrief", 0.9f)) {
      ImGui::TextUnformatted(heading.c_str());
      ImGui::Separator();
      const float table_h = ImGui::GetContentRegionAvail().y - 2.0f * ImGui::GetFrameHeightWithSpacing();
      if (ImGui::BeginTable("figures", 2,
                            ImGuiTableFlags_RowBg | ImGuiTableFlags_ScrollY | ImGuiTableFlags_BordersInnerV,
                            ImVec2(0, table_h))) {
        ImGui::TableSetupColumn("figure", ImGuiTableColumnFlags_WidthStretch, 0.4f);
        ImGui::TableSetupColumn("value", ImGuiTableColumnFlags_WidthStretch, 0.6f);
        for (const DebriefRow& row : rows) {
          ImGui::TableNextRow();
          ImGui::TableSetColumnIndex(0);
          ImGui::TextUnformatted(row.label.c_str());
          ImGui::TableSetColumnIndex(1);
          ImGui::TextWrapped("%s", row.value.c_str());
        }
        ImGui::EndTable();
      }
      if (ImGui::Button("Close (Enter)")) done = true;
    }
    ImGui::End();
  });
  while (window.window_open() && !done) draw_frame(window);
  window.set_ui({});
}

}  // namespace hysim::engine
