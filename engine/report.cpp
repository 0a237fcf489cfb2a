#include "engine/report.hpp"

#include <optional>
#include "base/output_files.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "base/json.hpp"
#include "engine/score.hpp"
#include "physics/step.hpp"

namespace hysim::engine {

namespace {

std::string html_escape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string num(double v, int digits = 3) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// A line plot of y(x) in a w x h box with axes, optional horizontal threshold lines.
std::string svg_line_plot(const std::vector<double>& x, const std::vector<double>& y, const std::string& xlabel,
                          const std::string& ylabel, const std::vector<std::pair<double, std::string>>& thresholds) {
  const double w = 640, h = 240, l = 56, r = 12, t = 12, b = 36;
  double x0 = 0, x1 = 1, y1 = 1e-9;
  if (!x.empty()) {
    x0 = x.front();
    x1 = std::max(x.back(), x0 + 1e-9);
  }
  for (const double v : y) y1 = std::max(y1, v);
  for (const auto& th : thresholds) y1 = std::max(y1, th.first * 1.1);
  y1 *= 1.05;
  auto px = [&](double v) { return l + (v - x0) / (x1 - x0) * (w - l - r); };
  auto py = [&](double v) { return h - b - v / y1 * (h - t - b); };
  std::ostringstream s;
  s << "<svg xmlns='http://www.w3.org/2000/svg' width='" << w << "' height='" << h << "' viewBox='0 0 " << w << ' ' << h
    << "'>";
  s << "<rect x='" << l << "' y='" << t << "' width='" << w - l - r << "' height='" << h - t - b
    << "' fill='#fafafa' stroke='#999'/>";
  for (const auto& [v, name] : thresholds)
    s << "<line x1='" << l << "' x2='" << w - r << "' y1='" << py(v) << "' y2='" << py(v)
      << "' stroke='#c33' stroke-dasharray='4 3'/><text x='" << w - r - 4 << "' y='" << py(v) - 3
      << "' font-size='11' text-anchor='end' fill='#c33'>" << html_escape(name) << "</text>";
  s << "<polyline fill='none' stroke='#2a6' stroke-width='1.2' points='";
  for (std::size_t i = 0; i < x.size() && i < y.size(); ++i) s << num(px(x[i]), 1) << ',' << num(py(y[i]), 1) << ' ';
  s << "'/>";
  s << "<text x='" << (l + w - r) / 2 << "' y='" << h - 6 << "' font-size='12' text-anchor='middle'>"
    << html_escape(xlabel) << " (0 – " << num(x1, 1) << ")</text>";
  s << "<text x='14' y='" << (t + h - b) / 2 << "' font-size='12' text-anchor='middle' transform='rotate(-90 14 "
    << (t + h - b) / 2 << ")'>" << html_escape(ylabel) << "</text>";
  s << "<text x='" << l - 4 << "' y='" << t + 10 << "' font-size='11' text-anchor='end'>" << num(y1, 2) << "</text>";
  s << "<text x='" << l - 4 << "' y='" << h - b << "' font-size='11' text-anchor='end'>0</text></svg>";
  return s.str();
}

// Scatter of 2D points (u, v) coloured by a flag, fitted to the box, equal aspect.
std::string svg_scatter(const std::vector<Eigen::Vector2d>& pts, const std::vector<std::uint8_t>& flag,
                        const std::string& title, bool polyline) {
  const double w = 320, h = 320, m = 16;
  Eigen::Vector2d lo(1e30, 1e30), hi(-1e30, -1e30);
  for (const auto& p : pts) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  if (pts.empty()) lo = hi = Eigen::Vector2d::Zero();
  const double span = std::max({hi.x() - lo.x(), hi.y() - lo.y(), 1e-9});
  auto px = [&](const Eigen::Vector2d& p) {
    return Eigen::Vector2d(m + (p.x() - lo.x()) / span * (w - 2 * m), h - m - (p.y() - lo.y()) / span * (h - 2 * m));
  };
  std::ostringstream s;
  s << "<svg xmlns='http://www.w3.org/2000/svg' width='" << w << "' height='" << h + 18 << "'>";
  s << "<rect x='0' y='0' width='" << w << "' height='" << h << "' fill='#fafafa' stroke='#999'/>";
  if (polyline) {
    s << "<polyline fill='none' stroke='#36c' stroke-width='1' points='";
    for (const auto& p : pts) {
      const auto q = px(p);
      s << num(q.x(), 1) << ',' << num(q.y(), 1) << ' ';
    }
    s << "'/>";
  } else {
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const auto q = px(pts[i]);
      s << "<circle cx='" << num(q.x(), 1) << "' cy='" << num(q.y(), 1) << "' r='1.6' fill='"
        << (i < flag.size() && flag[i] ? "#2a6" : "#ccc") << "'/>";
    }
  }
  s << "<text x='" << w / 2 << "' y='" << h + 14 << "' font-size='12' text-anchor='middle'>" << html_escape(title)
    << "</text></svg>";
  return s.str();
}

// Unrolls the cavity around its principal axis: (angle around the axis, position along it) [mm].
std::vector<Eigen::Vector2d> unroll_surface(const std::vector<Eigen::Vector3d>& c) {
  std::vector<Eigen::Vector2d> out;
  if (c.empty()) return out;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : c) mean += p;
  mean /= static_cast<double>(c.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : c) cov += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  const Eigen::Vector3d axis = eig.eigenvectors().col(2), e1 = eig.eigenvectors().col(1),
                        e2 = eig.eigenvectors().col(0);
  double mean_radius = 0.0;
  for (const auto& p : c) {
    const Eigen::Vector3d d = p - mean;
    mean_radius += std::hypot(d.dot(e1), d.dot(e2));
  }
  mean_radius /= static_cast<double>(c.size());
  for (const auto& p : c) {
    const Eigen::Vector3d d = p - mean;
    out.emplace_back(std::atan2(d.dot(e2), d.dot(e1)) * mean_radius * 1e3, d.dot(axis) * 1e3);
  }
  return out;
}

}  // namespace

DerivedFigures derived_figures(const ReportInput& in) {
  DerivedFigures d;
  const auto& m = in.metrics;
  std::size_t seen = 0;
  for (const auto& t : m.targets) seen += t.seen ? 1 : 0;
  d.targets_seen_fraction = m.targets.empty() ? 1.0 : static_cast<double>(seen) / static_cast<double>(m.targets.size());
  if (in.bleeding && m.duration_s > 0.0) d.clouded_fraction = in.bleeding->clouded_s / m.duration_s;
  if (in.resection) {
    double weighted = 0.0;
    for (const auto& p : in.resection->pathologies) {
      d.pathology_volume_m3 += p.volume_m3;
      weighted += p.volume_m3 * (p.target_fraction > 0.0 ? std::min(1.0, p.removed_fraction / p.target_fraction) : 1.0);
      if (!p.myoma) d.max_polyp_stalk_m = std::max(d.max_polyp_stalk_m.value_or(0.0), p.residual_height_m);
      if (p.myoma && p.peduncle_cut) ++d.myomas_detached;
    }
    d.removed_of_target = d.pathology_volume_m3 > 0.0 ? weighted / d.pathology_volume_m3 : 1.0;
  }
  return d;
}

namespace {

base::Json score_json(const ProcedureScore& score, const std::optional<ReferenceScore>& reference) {
  const auto group = [](const std::optional<double>& g) { return g ? base::Json(*g) : base::Json(nullptr); };
  base::Json terms = base::Json::array();
  for (const ScoreTerm& t : score.terms)
    terms.push_back({{"group", to_string(t.group)},
                     {"name", t.name},
                     {"metric", t.metric},
                     {"value", t.value},
                     {"good", t.good},
                     {"bad", t.bad},
                     {"weight", t.weight},
                     {"points", t.points}});
  base::Json out = base::Json::object();
  for (std::size_t g = 0; g < kScoreGroupCount; ++g)
    out[to_string(static_cast<ScoreGroup>(g))] = group(score.groups[g]);
  out["total"] = score.total;
  out["terms"] = std::move(terms);
  if (reference) {
    base::Json ref = base::Json::object();
    for (std::size_t g = 0; g < kScoreGroupCount; ++g)
      ref[to_string(static_cast<ScoreGroup>(g))] =
          reference->has_group[g] ? base::Json(reference->groups[g]) : base::Json(nullptr);
    ref["total"] = reference->total;
    ref["duration_s"] = reference->duration_s;
    out["reference"] = std::move(ref);
  } else {
    out["reference"] = nullptr;
  }
  return out;
}

}  // namespace

std::string report_json(const ReportInput& in) {
  const auto& m = in.metrics;
  const DerivedFigures derived = derived_figures(in);
  base::Json metrics = {{"duration_s", m.duration_s},
                        {"scope_path_length_mm", m.scope_path_length_m * 1e3},
                        {"camera_steadiness_deg_per_s", m.camera_steadiness_rad_per_s * 180.0 / M_PI},
                        {"camera_misalignment_deg", m.camera_misalignment_rad * 180.0 / M_PI},
                        {"max_force_n", m.max_force_n},
                        {"mean_contact_force_n", m.mean_contact_force_n},
                        {"time_above_safety_s", m.time_above_safety_s},
                        {"safety_force_n", in.safety_force_n},
                        {"perforation_risk_contacts", m.perforation_risk_contacts},
                        {"perforation_force_n", in.perforation_force_n},
                        {"surface_seen_fraction", m.surface_seen_fraction},
                        {"fluid_used_ml", m.fluid_used_m3 * 1e6}};
  base::Json targets = base::Json::array();
  for (const auto& t : m.targets)
    targets.push_back(
        {{"name", t.name}, {"seen", t.seen}, {"first_seen_s", t.seen ? base::Json(t.first_seen_s) : nullptr}});
  metrics["targets"] = std::move(targets);
  metrics["targets_seen_fraction"] = derived.targets_seen_fraction;
  const base::Json report = {{"case", in.case_name},
                             {"trainee", in.trainee},
                             {"date_utc", in.date_utc},
                             {"seed", in.seed},
                             {"hysim", in.hysim_version},
                             {"briefing", in.briefing},
                             {"pathologies", in.pathology_summary},
                             {"metrics", std::move(metrics)}};
  base::Json report_with = report;
  if (in.resection) {
    const ResectionReport& r = *in.resection;
    base::Json pathologies = base::Json::array();
    for (const auto& p : r.pathologies)
      pathologies.push_back({{"name", p.name},
                             {"volume_mm3", p.volume_m3 * 1e9},
                             {"removed_fraction", p.removed_fraction},
                             {"target_fraction", p.target_fraction},
                             {"residual_base_mm3", p.residual_base_m3 * 1e9},
                             {"residual_stalk_mm", p.residual_height_m * 1e3},
                             {"peduncle_cut", p.peduncle_cut},
                             {"taken_out", p.taken_out}});
    report_with["resection"] = {
        {"pathologies", std::move(pathologies)},
        {"removed_of_target", derived.removed_of_target},
        {"max_polyp_stalk_mm",
         derived.max_polyp_stalk_m ? base::Json(*derived.max_polyp_stalk_m * 1e3) : base::Json(nullptr)},
        {"myomas_detached", derived.myomas_detached},
        {"healthy_removed_mm3", r.healthy_removed_m3 * 1e9},
        {"cuts", r.cuts},
        {"chips_left", r.chips_left},
        {"chips_out", r.chips_out},
        {"perforations", r.perforations},
        {"time_to_complete_s", r.time_to_complete_s ? base::Json(*r.time_to_complete_s) : nullptr}};
  }
  const FluidReport& f = in.fluid;
  const auto optional_s = [](const std::optional<double>& t) { return t ? base::Json(*t) : base::Json(nullptr); };
  report_with["fluid"] = {{"medium", f.medium},
                          {"deficit_ml", f.deficit_m3 * 1e6},
                          {"absorbed_ml", f.absorbed_m3 * 1e6},
                          {"absorbed_opened_ml", f.absorbed_opened_m3 * 1e6},
                          {"leaked_ml", f.leaked_m3 * 1e6},
                          {"warning_ml", f.warning_m3 * 1e6},
                          {"stop_ml", f.stop_m3 * 1e6},
                          {"warning_t_s", optional_s(f.warning_t_s)},
                          {"stop_t_s", optional_s(f.stop_t_s)},
                          {"mean_arterial_pressure_mmhg", f.mean_arterial_pressure_pa / physics::kPaPerMmHg},
                          {"peak_pressure_mmhg", f.peak_pressure_pa / physics::kPaPerMmHg},
                          {"mean_pressure_mmhg", f.mean_pressure_pa / physics::kPaPerMmHg},
                          {"above_map_fraction", f.above_map_fraction}};
  if (in.bleeding) {
    const BleedingReport& b = *in.bleeding;
    report_with["bleeding"] = {{"bleeders_opened", b.opened},
                               {"bleeders_stopped", b.stopped},
                               {"left_flowing", b.left_flowing},
                               {"blood_ml", b.bled_m3 * 1e6},
                               {"clouded_s", b.clouded_s},
                               {"clouded_fraction", derived.clouded_fraction},
                               {"end_transmittance", b.end_transmittance}};
  }
  base::Json complications = base::Json::array();
  for (const auto& c : in.complications) complications.push_back({{"kind", c.kind}, {"t_s", c.t_s}});
  report_with["complications"] = std::move(complications);
  report_with["score"] = score_json(score_session(in), in.reference);
  return base::json_text(report_with);
}

std::string report_html(const ReportInput& in) {
  const auto& m = in.metrics;
  std::vector<double> t, f, p;
  std::vector<Eigen::Vector2d> path;
  for (const auto& s : in.trace) {
    t.push_back(s.t_s);
    f.push_back(s.force_n);
    p.push_back(s.pressure_pa / 133.322);
    path.emplace_back(s.tip_m.x() * 1e3, s.tip_m.z() * 1e3);
  }
  std::ostringstream h;
  h << "<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'><title>hysim session report</title>"
       "<style>body{font-family:sans-serif;max-width:1000px;margin:2em auto;color:#222}"
       "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:4px 10px;text-align:left}"
       ".bad{color:#b22}.good{color:#282}figure{display:inline-block;margin:8px}</style></head><body>";
  h << "<h1>hysim session report</h1><p>Case <b>" << html_escape(in.case_name) << "</b>, seed <code>" << in.seed
    << "</code>, " << html_escape(in.hysim_version) << "</p>";
  if (!in.briefing.empty()) h << "<h2>Briefing</h2><p>" << html_escape(in.briefing) << "</p>";
  if (!in.pathology_summary.empty()) h << "<h2>Case</h2><pre>" << html_escape(in.pathology_summary) << "</pre>";
  h << "<h2>Metrics</h2><table><tr><th>metric</th><th>value</th></tr>";
  auto row = [&](const std::string& name, const std::string& value, bool bad = false) {
    h << "<tr><td>" << name << "</td><td" << (bad ? " class='bad'" : "") << ">" << value << "</td></tr>";
  };
  row("Duration", num(m.duration_s, 1) + " s");
  row("Scope path length", num(m.scope_path_length_m * 1e3, 1) + " mm");
  row("Camera steadiness (RMS angular speed)", num(m.camera_steadiness_rad_per_s * 180 / M_PI, 1) + " °/s");
  row("Max contact force", num(m.max_force_n, 2) + " N", m.max_force_n > in.perforation_force_n);
  row("Mean contact force", num(m.mean_contact_force_n, 2) + " N");
  row("Time above " + num(in.safety_force_n, 1) + " N", num(m.time_above_safety_s, 2) + " s",
      m.time_above_safety_s > 0);
  row("Wall contacts above " + num(in.perforation_force_n, 1) + " N (perforation risk)",
      std::to_string(m.perforation_risk_contacts), m.perforation_risk_contacts > 0);
  row("Cavity surface inspected", num(100 * m.surface_seen_fraction, 1) + " %");
  row("Fluid used", num(m.fluid_used_m3 * 1e6, 1) + " mL");
  for (const auto& tg : m.targets)
    row("Seen: " + html_escape(tg.name), tg.seen ? "yes, at " + num(tg.first_seen_s, 1) + " s" : "no", !tg.seen);
  if (in.resection) {
    const ResectionReport& r = *in.resection;
    h << "</table><h2>Resection</h2><table><tr><th>pathology</th><th>removed</th><th>residual base</th><th>stalk "
         "left</th><th>cut off its base</th></tr>";
    for (const auto& rp : r.pathologies)
      h << "<tr><td>" << html_escape(rp.name) << "</td><td"
        << (rp.removed_fraction < rp.target_fraction ? " class='bad'" : "") << ">" << num(100 * rp.removed_fraction, 1)
        << " % (target " << num(100 * rp.target_fraction, 0) << " %)</td><td>" << num(rp.residual_base_m3 * 1e9, 1)
        << " mm³</td><td>" << num(rp.residual_height_m * 1e3, 1) << " mm</td><td>"
        << (rp.peduncle_cut ? (rp.taken_out ? "yes, taken out" : "yes, still in the cavity") : "no") << "</td></tr>";
    h << "</table><table><tr><th>metric</th><th>value</th></tr>";
    row("Healthy tissue removed", num(r.healthy_removed_m3 * 1e9, 1) + " mm³", r.healthy_removed_m3 > 0);
    row("Cuts", std::to_string(r.cuts));
    row("Chips taken out", std::to_string(r.chips_out));
    row("Chips left in the cavity", std::to_string(r.chips_left), r.chips_left > 0);
    row("Perforations", std::to_string(r.perforations), r.perforations > 0);
    row("Time to complete", r.time_to_complete_s ? num(*r.time_to_complete_s, 1) + " s" : "not completed",
        !r.time_to_complete_s);
  }
  if (in.bleeding) {
    const BleedingReport& b = *in.bleeding;
    h << "</table><h2>Bleeding</h2><table><tr><th>metric</th><th>value</th></tr>";
    row("Bleeders opened", std::to_string(b.opened));
    row("Bleeders stopped (coagulated)", std::to_string(b.stopped));
    row("Bleeders still bleeding at the end", std::to_string(b.left_flowing), b.left_flowing > 0);
    row("Blood into the cavity", num(b.bled_m3 * 1e6, 2) + " mL");
    row("Time with a clouded view", num(b.clouded_s, 1) + " s", b.clouded_s > 0.1 * std::max(1.0, m.duration_s));
  }
  {
    const FluidReport& fl = in.fluid;
    h << "</table><h2>Fluid</h2><table><tr><th>metric</th><th>value</th></tr>";
    row("Medium", html_escape(fl.medium));
    row("Deficit (inflow − outflow)",
        num(fl.deficit_m3 * 1e6, 1) + " mL (warning " + num(fl.warning_m3 * 1e6, 0) + ", stop " +
            num(fl.stop_m3 * 1e6, 0) + ")",
        fl.deficit_m3 >= fl.warning_m3);
    row("Absorbed", num(fl.absorbed_m3 * 1e6, 1) + " mL, of which through opened vessels " +
                        num(fl.absorbed_opened_m3 * 1e6, 1) + " mL");
    row("Lost through a perforation", num(fl.leaked_m3 * 1e6, 1) + " mL", fl.leaked_m3 > 0);
    row("Pressure peak / mean", num(fl.peak_pressure_pa / physics::kPaPerMmHg, 0) + " / " +
                                    num(fl.mean_pressure_pa / physics::kPaPerMmHg, 0) + " mmHg (mean arterial " +
                                    num(fl.mean_arterial_pressure_pa / physics::kPaPerMmHg, 0) + ")");
    row("Time above the mean arterial pressure", num(100 * fl.above_map_fraction, 1) + " %",
        fl.above_map_fraction > 0.1);
  }
  {
    const ProcedureScore score = score_session(in);
    h << "</table><h2>Score</h2><table><tr><th>group</th><th>points</th><th>demonstration (expert "
         "reference)</th></tr>";
    for (std::size_t g = 0; g < kScoreGroupCount; ++g) {
      if (!score.groups[g]) continue;
      const bool ref = in.reference && in.reference->has_group[g];
      h << "<tr><td>" << to_string(static_cast<ScoreGroup>(g)) << "</td><td>" << num(*score.groups[g], 0) << "</td><td>"
        << (ref ? num(in.reference->groups[g], 0) : "-") << "</td></tr>";
    }
    h << "<tr><th>total</th><th>" << num(score.total, 0) << "</th><th>"
      << (in.reference ? num(in.reference->total, 0) : "-") << "</th></tr></table>";
    h << "<table><tr><th>group</th><th>term</th><th>report.json field</th><th>value</th><th>100 at</th><th>0 "
         "at</th><th>points</th></tr>";
    for (const ScoreTerm& term : score.terms)
      h << "<tr><td>" << to_string(term.group) << "</td><td>" << html_escape(term.name) << "</td><td><code>"
        << html_escape(term.metric) << "</code></td><td>" << num(term.value, 2) << "</td><td>" << num(term.good, 2)
        << "</td><td>" << num(term.bad, 2) << "</td><td" << (term.points < 50 ? " class='bad'" : "") << ">"
        << num(term.points, 0) << "</td></tr>";
  }
  if (!in.complications.empty()) {
    h << "</table><h2>Complications</h2><table><tr><th>complication</th><th>at</th></tr>";
    for (const auto& c : in.complications)
      h << "<tr><td class='bad'>" << html_escape(c.kind) << "</td><td>" << num(c.t_s, 1) << " s</td></tr>";
  }
  h << "</table><h2>Plots</h2><figure>"
    << svg_line_plot(t, f, "time [s]", "contact force [N]",
                     {{in.safety_force_n, "safety"}, {in.perforation_force_n, "perforation risk"}})
    << "</figure><figure>" << svg_line_plot(t, p, "time [s]", "cavity pressure [mmHg]", {}) << "</figure><br><figure>"
    << svg_scatter(path, {}, "scope path, side view (x–z) [mm]", true) << "</figure><figure>"
    << svg_scatter(unroll_surface(in.surface_centroids_m), in.surface_seen,
                   "cavity surface unrolled: green = inspected", false)
    << "</figure>";
  if (in.resection) {
    std::vector<double> removed;
    for (const auto& sample : in.trace) removed.push_back(sample.removed_m3 * 1e9);
    h << "<figure>" << svg_line_plot(t, removed, "time [s]", "pathology removed [mm³]", {}) << "</figure>";
    std::vector<double> deficit;
    for (const auto& sample : in.trace) deficit.push_back(sample.deficit_m3 * 1e6);
    h << "<figure>"
      << svg_line_plot(t, deficit, "time [s]", "fluid deficit [mL]",
                       {{in.fluid.warning_m3 * 1e6, "warning"}, {in.fluid.stop_m3 * 1e6, "stop"}})
      << "</figure>";
  }
  h << "<h2>Data</h2><pre id='report-json'>" << html_escape(report_json(in)) << "</pre></body></html>\n";
  return h.str();
}

std::optional<std::string> report_problem(const std::filesystem::path& dir) {
  std::error_code ec;
  if (std::filesystem::exists(dir, ec) && !std::filesystem::is_directory(dir, ec)) return "is a file, not a folder";
  if (!std::filesystem::is_directory(dir, ec)) {
    const auto parent = dir.has_parent_path() ? dir.parent_path() : std::filesystem::path(".");
    if (!std::filesystem::is_directory(parent, ec))
      return "is in a folder that does not exist ('" + parent.string() + "')";
    return std::nullopt;
  }
  for (const char* name : {"report.json", "report.html"})
    if (const auto problem = base::output_problem(dir / name))
      return "holds '" + std::string(name) + "', which " + *problem;
  return std::nullopt;
}

Status write_report(const std::filesystem::path& dir, const ReportInput& in) {
  if (const auto problem = report_problem(dir)) return fail("--report '" + dir.string() + "' " + *problem);
  std::error_code ec;
  const bool made = !std::filesystem::exists(dir, ec);
  std::filesystem::create_directories(dir, ec);
  if (ec) return fail("--report " + dir.string() + ": cannot create directory (" + ec.message() + ")");
  const Status written = [&]() -> Status {
    base::OutputSet outputs;  // both files or neither
    for (const auto& [name, text] :
         {std::pair{"report.json", report_json(in) + "\n"}, std::pair{"report.html", report_html(in)}}) {
      std::ofstream out(outputs.stage(dir / name), std::ios::binary);
      out << text;
      out.close();
      if (!out) return fail((dir / name).string() + ": cannot write");
    }
    if (const auto error = outputs.commit()) return fail("--report: " + *error);
    return Status::ok();
  }();
  if (!written && made) std::filesystem::remove(dir, ec);
  if (!written) return written;
  return Status::ok();
}

}  // namespace hysim::engine
