#include "engine/session_outputs.hpp"

#include "physics/step.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <filesystem>

#include "base/output_files.hpp"
#include "engine/history.hpp"
#include "engine/report.hpp"
#include "engine/score.hpp"
#include "engine/session_view.hpp"
#include "physics/step.hpp"
#include "render/image.hpp"
#include "render/renderer.hpp"

namespace hysim::engine {

namespace {

// An output that could not be written fails the session (exit 1), whatever the renderer's or the
// file system's error kind: the session itself ran.
constexpr int kExitFailure = 1;

int write_screenshot(const std::string& path, const Simulation& sim, const std::string& briefing, std::ostream& out,
                     std::ostream& err) {
  auto renderer = render::Renderer::create({.width = 640, .height = 480, .window = false});
  if (!renderer) {
    err << "--screenshot " << path << ": " << renderer.error().message << "\n";
    return kExitFailure;
  }
  const Snapshot s = sim.make_snapshot();
  SessionMeshView mesh(sim.scene());
  auto& r = *renderer.value();
  if (auto st = r.upload(mesh.view(s)); !st) {
    err << "--screenshot " << path << ": " << st.error().message << "\n";
    return kExitFailure;
  }
  r.style().blood = blood_of(s);
  if (auto st = r.draw(camera_of(s.pose, sim.scene().scope.oblique_deg), instrument_of(s),
                       hud_of(s, hud_context(sim, briefing)));
      !st) {
    err << "--screenshot " << path << ": " << st.error().message << "\n";
    return kExitFailure;
  }
  base::OutputSet png;
  if (auto st = render::save_png(r.read_pixels(), png.stage(path).string()); !st) {
    err << "--screenshot " << path << ": " << st.error().message << "\n";
    return kExitFailure;
  }
  if (const auto error = png.commit()) {
    err << "--screenshot: " << *error << "\n";
    return kExitFailure;
  }
  out << "hysim: screenshot " << path << "\n";
  return 0;
}

FluidReport fluid_report(const Simulation& sim) {
  const Distension& d = sim.distension();
  const FluidMonitor& m = sim.fluid_monitor();
  FluidReport f;
  f.medium = std::string(scenarios::to_string(m.spec().medium));
  f.deficit_m3 = d.totals().deficit_m3();
  f.absorbed_m3 = d.totals().absorbed_m3;
  f.absorbed_opened_m3 = d.totals().absorbed_opened_m3;
  f.leaked_m3 = d.totals().leaked_m3;
  f.warning_m3 = m.spec().warning_ml * 1e-6;
  f.stop_m3 = m.spec().stop_ml * 1e-6;
  f.mean_arterial_pressure_pa = d.config().mean_arterial_pressure_pa;
  f.peak_pressure_pa = m.peak_pressure_pa();
  f.mean_pressure_pa = m.mean_pressure_pa();
  f.above_map_fraction = m.above_map_fraction();
  f.warning_t_s = m.warned_t_s();
  f.stop_t_s = m.stopped_t_s();
  return f;
}

BleedingReport bleeding_report(const Simulation& sim) {
  const Bleeding& b = *sim.bleeding();
  BleedingReport r;
  r.opened = b.opened();
  r.stopped = b.stopped();
  r.left_flowing = b.flowing();
  r.bled_m3 = b.bled_m3();
  r.clouded_s = b.clouded_s();
  r.end_transmittance = b.view_transmittance(sim.scope_pose_now().tip_m, sim.scope_pose_now().view_dir);
  return r;
}

void print_groups(const std::optional<double> (&groups)[kScoreGroupCount], double total, std::ostream& out) {
  for (std::size_t g = 0; g < kScoreGroupCount; ++g)
    if (groups[g]) out << to_string(static_cast<ScoreGroup>(g)) << " " << std::lround(*groups[g]) << ", ";
  out << "total " << std::lround(total);
}

void print_score(const ProcedureScore& score, const std::optional<ReferenceScore>& reference, std::ostream& out) {
  out << "hysim: score: ";
  print_groups(score.groups, score.total, out);
  if (reference) {
    std::optional<double> groups[kScoreGroupCount];
    for (std::size_t g = 0; g < kScoreGroupCount; ++g)
      if (reference->has_group[g]) groups[g] = reference->groups[g];
    out << " (the demonstration on this patient: ";
    print_groups(groups, reference->total, out);
    out << ")";
  }
  out << "\n";
}

std::string now_utc() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// Appends the session to the history. When it cannot, the result is kept: in the session's report
// folder, or (none asked) in a folder of its own under pending/ (beside an SQLite file, in the
// default data directory for a server), to import later.
int record_history(const ReportInput& in, const std::string& report, const HistoryTarget& target, std::ostream& out,
                   std::ostream& err) {
  const std::string db = history_location(target.db);
  const std::string where = report.empty() ? "" : (std::filesystem::path(report) / "report.json").string();
  const auto appended = [&]() -> Expected<bool> {
    auto entry = history_entry(report_json(in), where);
    if (!entry) return entry.error();
    auto history = History::open(db);
    if (!history) return history.error();
    return history->append(*entry);
  }();
  if (appended) {
    out << "hysim: history: " << in.trainee << "'s session " << (*appended ? "added to " : "already in ")
        << history_display_name(db) << "\n";
    return 0;
  }
  std::string kept = report;
  if (kept.empty()) {
    const std::filesystem::path pending = history_pending_dir(db);
    std::error_code ec;
    std::filesystem::create_directories(pending, ec);  // a report folder's parent must exist
    kept = (pending / (std::to_string(in.seed) + "-" + in.date_utc)).string();
    if (!write_report(kept, in)) kept.clear();
  }
  err << "hysim: history: " << appended.error().message << "; "
      << (kept.empty() ? "the result could not be kept either"
                       : "the result is kept in " + kept + " (hysim history --import " + kept + ")")
      << "\n";
  return kExitFailure;
}

}  // namespace

ReportInput session_report_input(const LoadedSession& l, const std::string& case_name, const SightTracker& sight) {
  ReportInput in;
  in.case_name = case_name;
  in.briefing = l.session.briefing;
  in.seed = l.session.seed;
  in.hysim_version = build_version();
  in.pathology_summary = l.sim->scene().summary;
  in.metrics = l.sim->metrics().metrics();
  if (const Resection* r = l.sim->resection()) {
    in.resection.emplace();
    r->fill_report(*in.resection, in.complications, l.sim->time_s());
  }
  // The scope pushed through the wall (simulation.hpp, kPerforationDepthM): the same list as a cut's.
  for (const double t : l.sim->scope_perforations_t_s()) in.complications.push_back({"perforation", t});
  in.fluid = fluid_report(*l.sim);
  if (l.sim->bleeding()) in.bleeding = bleeding_report(*l.sim);
  if (const auto& t = l.sim->fluid_monitor().stopped_t_s()) in.complications.push_back({"fluid_overload", *t});
  sight.apply(in.metrics);
  in.trace = l.sim->metrics().trace();
  const auto& mesh = l.sim->scene().mesh;
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    if (!l.sim->scene().cavity_triangle[t]) continue;
    const auto& tri = mesh.triangles[t];
    in.surface_centroids_m.push_back((mesh.vertices_m[tri[0]] + mesh.vertices_m[tri[1]] + mesh.vertices_m[tri[2]]) /
                                     3.0);
    in.surface_seen.push_back(sight.map().seen()[t]);
  }
  in.safety_force_n = l.sim->options().metrics.safety_force_n;
  in.perforation_force_n = l.sim->options().metrics.perforation_force_n;
  return in;
}

int finish(LoadedSession& l, const std::string& case_name, const SightTracker& sight, const std::string& report,
           const std::string& screenshot, const std::optional<ReferenceScore>& reference, const HistoryTarget& history,
           std::ostream& out, std::ostream& err) {
  int rc = 0;
  auto in = session_report_input(l, case_name, sight);
  in.reference = reference;
  in.trainee = history.trainee;
  in.date_utc = now_utc();
  const auto& m = in.metrics;
  out << "hysim: " << l.sim->ticks() << " ticks (" << l.sim->time_s() << " s simulated); path "
      << m.scope_path_length_m * 1e3 << " mm; max force " << m.max_force_n << " N; cavity seen "
      << 100.0 * m.surface_seen_fraction << " %; physics restores " << l.sim->state().blowups << ", asleep "
      << (l.sim->ticks()
              ? 100.0 * static_cast<double>(l.sim->state().asleep_ticks) / static_cast<double>(l.sim->ticks())
              : 0.0)
      << " % of ticks\n";
  if (in.resection) {
    const ResectionReport& r = *in.resection;
    for (const auto& p : r.pathologies)
      out << "hysim: resection: " << p.name << ": removed " << 100.0 * p.removed_fraction << " % (target "
          << 100.0 * p.target_fraction << " %), residual base " << p.residual_base_m3 * 1e9 << " mm3"
          << (p.peduncle_cut ? (p.taken_out ? ", cut off and taken out" : ", cut off, still in the cavity") : "")
          << "\n";
    out << "hysim: resection: " << r.cuts << " cuts, healthy tissue removed " << r.healthy_removed_m3 * 1e9
        << " mm3, chips out " << r.chips_out << ", left " << r.chips_left << ", perforations " << r.perforations
        << ", complete ";
    if (r.time_to_complete_s)
      out << "at " << *r.time_to_complete_s << " s\n";
    else
      out << "no\n";
  }
  const FluidReport& f = in.fluid;
  if (in.resection || f.stop_t_s)
    out << "hysim: fluid: " << f.medium << ", deficit " << f.deficit_m3 * 1e6 << " mL (absorbed " << f.absorbed_m3 * 1e6
        << " mL, through a perforation " << f.leaked_m3 * 1e6 << " mL), warning at " << f.warning_m3 * 1e6
        << " mL, stop at " << f.stop_m3 * 1e6 << " mL; pressure peak " << f.peak_pressure_pa / physics::kPaPerMmHg
        << " mmHg, mean " << f.mean_pressure_pa / physics::kPaPerMmHg << " mmHg, above the mean arterial pressure ("
        << f.mean_arterial_pressure_pa / physics::kPaPerMmHg << " mmHg) " << 100.0 * f.above_map_fraction
        << " % of the time\n";
  if (f.stop_t_s)
    out << "hysim: stopped: the fluid deficit passed the stop level (" << f.stop_m3 * 1e6 << " mL of " << f.medium
        << ") at " << *f.stop_t_s << " s\n";
  if (l.sim->perforation_stop())
    out << "hysim: stopped: a perforation at " << l.sim->perforation_t_s()
        << " s ended the procedure ([task] on_perforation = \"end\")\n";
  if (in.bleeding)
    out << "hysim: bleeding: " << in.bleeding->opened << " bleeders opened, " << in.bleeding->stopped << " coagulated, "
        << in.bleeding->left_flowing << " still bleeding, " << in.bleeding->bled_m3 * 1e6
        << " mL of blood; view clouded " << in.bleeding->clouded_s << " s\n";
  for (const auto& c : in.complications) out << "hysim: complication: " << c.kind << " at " << c.t_s << " s\n";
  print_score(score_session(in), in.reference, out);
  std::string written;  // the report folder, once written
  if (!report.empty()) {
    if (const auto st = write_report(report, in); !st) {
      err << st.error().message << "\n";
      rc = kExitFailure;
    } else {
      out << "hysim: report " << (std::filesystem::path(report) / "report.html").string() << "\n";
      written = report;
    }
  }
  if (!screenshot.empty()) rc = std::max(rc, write_screenshot(screenshot, *l.sim, l.session.briefing, out, err));
  if (history.enabled) rc = std::max(rc, record_history(in, written, history, out, err));
  return rc;
}

}  // namespace hysim::engine
