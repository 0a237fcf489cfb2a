#include "engine/session.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "base/output_files.hpp"
#include "engine/demo_input.hpp"
#include "engine/drive_headless.hpp"
#include "engine/drive_window.hpp"
#include "engine/input.hpp"
#include "engine/interrupt.hpp"
#include "engine/replay_input.hpp"
#include "engine/report.hpp"
#include "engine/score.hpp"
#include "engine/session_input.hpp"
#include "engine/session_load.hpp"
#include "engine/session_outputs.hpp"
#include "engine/session_tick.hpp"
#include "engine/sight.hpp"
#include "engine/simulation.hpp"
#include "engine/tick_protection.hpp"
#include "engine/trainee_ui.hpp"
#include "hysim/default_case.hpp"
#include "scenarios/case.hpp"
#include "scenarios/recording.hpp"
#include "scenarios/recording_writer.hpp"
#include "scenarios/replay_plan.hpp"

namespace hysim::engine {

namespace {

constexpr int kExitOk = 0, kExitFailure = 1, kExitBadInput = 2;

// Runs the loop; nothing but the tick runs on the tick thread. Visibility runs on the sight
// worker in both drives: unpaced, the tick may wait for it (nothing is real time); paced (window
// or realtime), it never blocks and a full queue skips a pass (reported). In the paced modes the
// tick thread is protected and pinned to tick_cpu, which the caller already keeps itself off.
// `window` set: in that window (its drive says how it ended); else headless.
int drive(LoadedSession& l, InputSource& input, KeyboardInput* keyboard, render::Renderer* window,
          WindowDrive* window_drive, bool realtime, int tick_cpu, std::uint64_t ticks, TickHooks& hooks,
          SightTracker& sight, std::ostream& out, std::ostream& err) {
  const bool paced = window || realtime;
  SightWorker worker(sight, *l.sim, paced ? SightWorker::WhenFull::skip : SightWorker::WhenFull::wait, tick_cpu,
                     sight_slots(*l.sim));
  if (!window) return drive_headless(*l.sim, input, realtime, tick_cpu, ticks, hooks, worker, out, err);
  window_drive->hud = hud_context(*l.sim, l.session.briefing);
  return drive_window(*l.sim, input, keyboard, *window, *window_drive, tick_cpu, ticks, hooks, worker, out, err);
}

// The debrief's heading: how the session ended.
std::string debrief_heading(const Simulation& sim, WindowEnd end) {
  if (sim.fluid_monitor().stop()) return "The procedure was stopped: the fluid deficit passed the stop level.";
  if (sim.perforation_stop()) return "The procedure was stopped: a perforation.";
  if (end == WindowEnd::ended) return "Session ended.";
  return "The session is over.";
}

// Every file the session will write is checked before the scene is built: a folder in the way,
// a missing folder, or a recording over the case file is bad input, found before any work.
int check_outputs(const RunOptions& o, std::ostream& err) {
  const std::filesystem::path inputs[] = {o.case_path};
  for (const auto& [flag, path] : {std::pair{"--record", o.record}, std::pair{"--screenshot", o.screenshot}}) {
    if (path.empty()) continue;
    if (const auto problem = base::output_problem(path, inputs)) {
      err << flag << " '" << path << "' " << *problem << "\n";
      return kExitBadInput;
    }
  }
  if (!o.report.empty()) {
    if (const auto problem = report_problem(o.report)) {
      err << "--report '" << o.report << "' " << *problem << "\n";
      return kExitBadInput;
    }
    const std::filesystem::path report_files[] = {std::filesystem::path(o.report) / "report.json",
                                                  std::filesystem::path(o.report) / "report.html"};
    for (const auto& [flag, path] : {std::pair{"--record", o.record}, std::pair{"--screenshot", o.screenshot}})
      if (!path.empty() && base::output_problem(path, report_files)) {
        err << flag << " '" << path << "' is one of the report's files (allowed: another file)\n";
        return kExitBadInput;
      }
  }
  return kExitOk;
}

// The expert reference: the built-in demonstration on the same case and seed, unpaced and quiet,
// scored as the trainee's session is. Empty (with a line saying why) when it cannot run.
std::optional<ReferenceScore> demonstration_reference(const std::string& case_name, const std::string& case_text,
                                                      std::uint64_t seed, double tick_s, std::ostream& out) {
  std::ostringstream quiet;
  SimulationOptions options;
  options.tick_s = tick_s;
  LoadedSession l;
  if (load_session(case_name, case_text, seed, options, l, quiet, quiet) != kExitOk || !l.sim->resection()) {
    out << "hysim: no reference score: the demonstration resects, and " << case_name << " is not a resection\n";
    return std::nullopt;
  }
  out << "hysim: reference: the demonstration on the same patient (seed " << l.session.seed << ")\n";
  DemoInput demo(*l.sim);
  TickHooks hooks;
  SightTracker sight(*l.sim);
  drive(l, demo, nullptr, nullptr, nullptr, false, -1, static_cast<std::uint64_t>(1800.0 / tick_s), hooks, sight, quiet,
        quiet);
  const ProcedureScore score = score_session(session_report_input(l, case_name, sight));
  ReferenceScore ref;
  for (std::size_t g = 0; g < kScoreGroupCount; ++g) {
    ref.has_group[g] = score.groups[g].has_value();
    ref.groups[g] = score.groups[g].value_or(0.0);
  }
  ref.total = score.total;
  ref.duration_s = l.sim->time_s();
  return ref;
}

HistoryTarget history_target(const std::string& trainee, const std::string& db, bool enabled) {
  HistoryTarget t;
  t.enabled = enabled;
  t.db = db;
  const char* user = std::getenv("USER");
  t.trainee = !trainee.empty() ? trainee : (user && *user ? user : "anonymous");
  return t;
}

}  // namespace

int run_session(const RunOptions& o_in, std::ostream& out, std::ostream& err) {
  RunOptions o = o_in;
  if (!(o.tick_ms >= 0.25 && o.tick_ms <= 2.0)) {
    err << "--tick-ms " << o.tick_ms << ": out of range (allowed: 0.25 to 2)\n";
    return kExitBadInput;
  }
  // No window without a display: a short headless session with a screenshot (when GL can be had)
  // and a report, in a folder named after the seed.
  bool window = !o.headless && have_display();
  const bool defaulted_headless = !o.headless && !window;
  std::string case_name = kDefaultCaseName, case_text = kDefaultCaseText;
  if (!o.case_path.empty()) {
    auto load = scenarios::load_case_file(o.case_path);
    if (!load.ok()) {
      err << scenarios::format_all(load.diagnostics);
      return kExitBadInput;
    }
    case_name = o.case_path;
    case_text = load.spec->text;
  }
  if (const int rc = check_outputs(o, err); rc != kExitOk) return rc;
  std::unique_ptr<InputSource> input;
  KeyboardInput* keyboard = nullptr;
  if (const int rc = make_input(o, window, input, keyboard, out, err); rc != kExitOk) return rc;
  if (!keyboard && window && o.input.rfind("mock:", 0) == 0) window = have_display();

  SimulationOptions sim_options;
  sim_options.tick_s = o.tick_ms * 1e-3;
  sim_options.scope_absolute = input && input->absolute();  // no input yet: the tour (rates)
  if (auto* dev = dynamic_cast<DeviceInput*>(input.get())) {
    const auto& spec =
        dev->endoscope().info().spec.actuated_dof > 0 ? dev->endoscope().info().spec : dev->instrument().info().spec;
    if (spec.max_force_n > 0) sim_options.haptic.max_force_n = spec.max_force_n;
    if (spec.device_damping_n_s_per_m > 0) sim_options.haptic.device_damping_n_s_per_m = spec.device_damping_n_s_per_m;
    o.realtime = true;  // real devices live in wall-clock time
  }
  // The trainee's screens: in a window the keyboard (or a device) drives, unless --no-menus. The
  // start screen only when nothing chose the session yet (no --case, no --seed) and the keyboard
  // drives it; the window opens now (the tick's core kept free from here on).
  const bool menus = window && !o.no_menus && (keyboard || dynamic_cast<DeviceInput*>(input.get()));
  std::optional<KeepOffCpu> off_tick_core;
  std::unique_ptr<render::Renderer> view;
  if (menus && keyboard && o.case_path.empty() && !o.seed) {
    off_tick_core.emplace(choose_tick_cpu());
    int rc = kExitOk;
    view = open_session_window(off_tick_core->cpu(), true, rc, err);
    if (!view) return rc;
    const auto choice = run_start_screen(*view, case_library(case_library_dir()),
                                         history_target(o.trainee, o.db, !o.no_history).trainee);
    if (!choice) {
      out << "hysim: the start screen was closed: no session\n";
      return kExitOk;
    }
    o.trainee = choice->trainee;
    if (!choice->case_path.empty()) {
      auto load = scenarios::load_case_file(choice->case_path);
      if (!load.ok()) {
        err << scenarios::format_all(load.diagnostics);
        return kExitBadInput;
      }
      o.case_path = case_name = choice->case_path;
      case_text = load.spec->text;
    }
  }
  LoadedSession l;
  if (const int rc = load_session(case_name, case_text, o.seed, sim_options, l, out, err); rc != kExitOk) return rc;
  if (!input && o.input == "demo") {
    if (!l.sim->resection()) {
      err << "--input demo: the demonstration resects, and " << case_name
          << " is not a resection (allowed: a case with [task] kind = \"resect\")\n";
      return kExitBadInput;
    }
    input = std::make_unique<DemoInput>(*l.sim);
  }
  if (!input) input = std::make_unique<TourInput>(l.sim->scene(), sim_options.tick_s);
  if (keyboard) keyboard->configure(keyboard_config(*l.sim));
  out << "hysim: input: " << input->describe() << "\n";

  if (defaulted_headless && o.report.empty() && o.screenshot.empty()) {
    const std::string dir = "hysim-session-" + std::to_string(l.printed_seed);
    o.report = dir;
    if (std::getenv("DISPLAY")) o.screenshot = dir + "/view.png";
    out << "hysim: no display: running a short headless session into " << dir << "/\n";
  }

  // A paced session keeps this thread and every thread it starts from here on (recording writer,
  // sight worker, renderer) off the core the tick will take.
  if (!off_tick_core) off_tick_core.emplace(window || o.realtime ? choose_tick_cpu() : -1);
  std::unique_ptr<scenarios::RecordingWriter> writer;
  if (!o.record.empty()) {
    scenarios::RecordingHeader header;
    header.build_version = build_version();
    header.seed = l.session.seed;
    header.tick_period_ns = static_cast<std::uint64_t>(std::llround(sim_options.tick_s * 1e9));
    header.hash_interval_ticks = kHashInterval;
    header.created_unix_s = static_cast<std::int64_t>(std::time(nullptr));
    header.case_file = case_name;
    header.case_text = case_text;
    header.roles = {input->absolute() ? "endoscope:absolute" : "endoscope:rate", "instrument"};
    auto opened = scenarios::RecordingWriter::open(o.record, header);
    if (!opened) {
      err << "--record " << o.record << ": " << opened.error().message << "\n";
      return kExitBadInput;
    }
    writer = std::move(*opened);
  }
  const std::uint64_t default_ticks =
      window ? static_cast<std::uint64_t>(std::max(1.0, l.session.time_limit_s > 0 ? l.session.time_limit_s : 1800.0) /
                                          sim_options.tick_s)
             : static_cast<std::uint64_t>(10.0 / sim_options.tick_s);
  // The demonstration runs until it is done (at most half an hour of simulated time).
  const std::uint64_t ticks =
      o.ticks.value_or(o.input == "demo" ? static_cast<std::uint64_t>(1800.0 / sim_options.tick_s) : default_ticks);
  TickHooks hooks;
  hooks.writer = writer.get();
  SightTracker sight(*l.sim);
  const InterruptGuard interrupt_guard;
  int rc = kExitOk;  // a window that cannot be opened: exit 1, the (empty) session's outputs still written
  if (window && !view) view = open_session_window(off_tick_core->cpu(), menus, rc, err);
  WindowDrive window_drive;
  window_drive.menus = menus;
  if (rc == kExitOk)
    rc = drive(l, *input, keyboard, view.get(), &window_drive, o.realtime, off_tick_core->cpu(), ticks, hooks, sight,
               out, err);
  if (interrupted()) {
    out << "hysim: interrupted (signal " << interrupt_signal() << ") after " << l.sim->ticks()
        << " ticks: closing the session\n";
    rc = 128 + interrupt_signal();
  }
  if (writer) {
    if (const auto st = writer->close(); !st) {
      err << "--record " << o.record << ": " << st.error().message << "\n";
      rc = std::max(rc, kExitFailure);
    } else {
      out << "hysim: recording " << o.record << " (" << l.sim->ticks() << " ticks, " << writer->dropped()
          << " records dropped)\n";
    }
  }
  std::optional<ReferenceScore> reference;
  if (o.reference && !interrupted())
    reference = demonstration_reference(case_name, case_text, l.session.seed, sim_options.tick_s, out);
  rc = std::max(rc, finish(l, case_name, sight, o.report, o.screenshot, reference,
                           history_target(o.trainee, o.db, !o.no_history), out, err));
  // The debrief, once the report is written: until the trainee closes it.
  if (view && menus && window_drive.end != WindowEnd::quit && view->window_open() && !interrupted()) {
    const ReportInput in = session_report_input(l, case_name, sight);
    run_debrief(*view, debrief_heading(*l.sim, window_drive.end), debrief_rows(in, score_session(in), o.report));
  }
  return rc;
}

int replay_session(const ReplayOptions& o, std::ostream& out, std::ostream& err) {
  RunOptions outputs;
  outputs.case_path = o.file;  // a report or screenshot must not overwrite the recording
  outputs.report = o.report;
  outputs.screenshot = o.screenshot;
  if (const int rc = check_outputs(outputs, err); rc != kExitOk) return rc;
  auto rec = scenarios::read_recording(o.file);
  if (!rec) {
    err << rec.error().message << "\n";
    return kExitBadInput;
  }
  const auto& h = rec->header;
  auto plan = scenarios::plan_replay(*rec, o.file);
  if (!plan) {
    err << plan.error().message << "\n";
    return kExitBadInput;
  }
  const auto& hashes = plan->hashes;
  const auto& gap_at = plan->gap_at;
  SimulationOptions sim_options;
  sim_options.tick_s = static_cast<double>(h.tick_period_ns) * 1e-9;
  sim_options.scope_absolute = !h.roles.empty() && h.roles[0] == "endoscope:absolute";
  if (h.build_version != build_version())
    out << "hysim: note: recorded by " << h.build_version << ", replayed by " << build_version()
        << " (hashes match only on the same build)\n";
  LoadedSession l;
  if (const int rc = load_session(h.case_file, h.case_text, h.seed, sim_options, l, out, err); rc != kExitOk) return rc;
  ReplayInput input(*plan);
  TickHooks hooks;
  hooks.expected_hashes = o.verify ? &hashes : nullptr;
  SightTracker sight(*l.sim);
  const bool window = !o.headless && have_display();
  const KeepOffCpu off_tick_core(window ? choose_tick_cpu() : -1);
  std::unique_ptr<render::Renderer> view;
  int rc = kExitOk;
  if (window) view = open_session_window(off_tick_core.cpu(), false, rc, err);
  WindowDrive window_drive;
  if (rc == kExitOk)
    rc = drive(l, input, nullptr, view.get(), &window_drive, window, off_tick_core.cpu(), input.size(), hooks, sight,
               out, err);
  if (rec->truncated) {
    out << "hysim: the recording was cut off; replayed up to its last whole record";
    if (rec->tail_bytes > 0)
      out << " (then " << (rec->tail_endless ? "more than " : "") << rec->tail_bytes
          << " unreadable bytes, as a crash or power loss leaves)";
    out << "\n";
  }
  if (gap_at) out << "hysim: the recording lost records after tick " << *gap_at << "; replayed up to there\n";
  if (o.verify) {
    if (hooks.mismatch_tick) {
      err << "hysim replay: state differs at tick " << *hooks.mismatch_tick << " (recorded hash " << std::hex
          << hooks.mismatch_recorded << ", replayed " << hooks.mismatch_replayed << std::dec << ")\n";
      rc = kExitFailure;
    } else if (gap_at) {
      err << "hysim replay: cannot verify past the gap after tick " << *gap_at << "\n";
      rc = kExitFailure;
    } else if (hooks.verified != hashes.size()) {
      err << "hysim replay: verified " << hooks.verified << " of " << hashes.size() << " state hashes; "
          << hashes.size() - hooks.verified << " lie past the replayed ticks or between them and were not checked\n";
      rc = kExitFailure;
    } else {
      out << "hysim: verified " << hooks.verified << " of " << hashes.size() << " state hashes: all match\n";
    }
  }
  std::optional<ReferenceScore> reference;
  if (o.reference) reference = demonstration_reference(h.case_file, h.case_text, h.seed, sim_options.tick_s, out);
  return std::max(
      rc, finish(l, h.case_file, sight, o.report, o.screenshot, reference,
                 history_target(o.trainee, o.db, !o.report.empty() || !o.trainee.empty() || !o.db.empty()), out, err));
}

}  // namespace hysim::engine
