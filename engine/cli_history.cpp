// `hysim history`: the trainee's sessions from the history database (docs/history.md): a table,
// --json for other tools, --csv for spreadsheets, --html with learning curves per score group and
// proficiency against the demonstration, --import DIR for results kept when the database could
// not take them.
#include <algorithm>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "base/json.hpp"
#include "base/output_files.hpp"
#include "base/text_file.hpp"
#include "engine/commands.hpp"
#include "engine/history.hpp"

namespace hysim::engine {

namespace fs = std::filesystem;

namespace {

constexpr const char* kGroupNames[4] = {"economy", "resection", "safety", "visualisation"};
constexpr std::size_t kMaxReportBytes = 64u << 20;

struct HistoryOptions {
  std::string db, trainee, case_name, csv, html, import_dir;
  bool json = false;
};

std::string fixed(double v, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}
std::string points(const std::optional<double>& v) { return v ? fixed(*v, 0) : "-"; }

std::string escape_html(const std::string& s) {
  std::string out;
  for (const char c : s) out += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : std::string(1, c);
  return out;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (const char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

// Sessions grouped by (trainee, case), oldest first within each.
std::map<std::pair<std::string, std::string>, std::vector<HistoryEntry>> by_trainee_and_case(
    const std::vector<HistoryEntry>& all) {
  std::map<std::pair<std::string, std::string>, std::vector<HistoryEntry>> out;
  for (const auto& e : all) out[{e.trainee, e.case_name}].push_back(e);
  return out;
}

int import_reports(History& history, const std::string& dir, std::ostream& out, std::ostream& err) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    err << "hysim history: --import '" << dir << "': not a folder\n";
    return exit_code(ErrorKind::bad_input);
  }
  int added = 0, known = 0, bad = 0;
  std::vector<fs::path> reports;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (it->is_regular_file(ec) && it->path().filename() == "report.json") reports.push_back(it->path());
  std::sort(reports.begin(), reports.end());
  for (const fs::path& p : reports) {
    const base::TextFile f = base::read_text_file(p, kMaxReportBytes);
    if (f.problem) {
      err << "hysim history: " << p.string() << ": " << *f.problem << "\n";
      ++bad;
      continue;
    }
    auto entry = history_entry(f.text, p.string());
    if (!entry) {
      err << "hysim history: " << entry.error().message << "\n";
      ++bad;
      continue;
    }
    auto appended = history.append(*entry);
    if (!appended) {
      err << "hysim history: " << appended.error().message << "\n";
      return exit_code(appended.error().kind);
    }
    (*appended ? added : known) += 1;
  }
  out << "hysim history: imported " << added << " session" << (added == 1 ? "" : "s") << " from " << dir << " ("
      << known << " already in " << history.name() << ", " << bad << " unreadable)\n";
  return bad > 0 ? exit_code(ErrorKind::bad_input) : 0;
}

void print_table(const std::vector<HistoryEntry>& all, std::ostream& out) {
  out << "date                  trainee          case                                seed        time   econ  res "
         "safe  vis  total  demo\n";
  for (const auto& e : all) {
    char line[512];
    std::snprintf(
        line, sizeof line, "%-21s %-16s %-35s %-10llu %5.0f s  %4s %4s %4s %4s  %5.0f  %4s\n", e.date_utc.c_str(),
        e.trainee.substr(0, 16).c_str(), fs::path(e.case_name).filename().string().substr(0, 35).c_str(),
        static_cast<unsigned long long>(e.seed), e.duration_s, points(e.groups[0]).c_str(), points(e.groups[1]).c_str(),
        points(e.groups[2]).c_str(), points(e.groups[3]).c_str(), e.total, points(e.reference_total).c_str());
    out << line;
  }
  for (const auto& [key, sessions] : by_trainee_and_case(all)) {
    const Proficiency p = proficiency(sessions);
    out << "hysim history: " << key.first << " on " << fs::path(key.second).filename().string() << ": "
        << sessions.size() << " session" << (sessions.size() == 1 ? "" : "s") << ", "
        << (p.proficient ? "proficient" : "not yet proficient") << " (" << p.in_a_row << " of " << kProficientRun
        << " in a row within " << kProficientMargin << " points of the demonstration)\n";
  }
}

base::Json json_of(const std::vector<HistoryEntry>& all) {
  base::Json sessions = base::Json::array();
  for (const auto& e : all) {
    base::Json s = {{"date_utc", e.date_utc}, {"trainee", e.trainee}, {"case", e.case_name},
                    {"seed", e.seed},         {"build", e.build},     {"duration_s", e.duration_s}};
    base::Json score = base::Json::object();
    for (int g = 0; g < 4; ++g) score[kGroupNames[g]] = e.groups[g] ? base::Json(*e.groups[g]) : base::Json(nullptr);
    score["total"] = e.total;
    score["reference_total"] = e.reference_total ? base::Json(*e.reference_total) : base::Json(nullptr);
    s["score"] = std::move(score);
    s["complications"] = e.complications;
    s["report"] = e.report_path;
    sessions.push_back(std::move(s));
  }
  base::Json proficiencies = base::Json::array();
  for (const auto& [key, list] : by_trainee_and_case(all)) {
    const Proficiency p = proficiency(list);
    proficiencies.push_back({{"trainee", key.first},
                             {"case", key.second},
                             {"sessions", list.size()},
                             {"in_a_row", p.in_a_row},
                             {"proficient", p.proficient}});
  }
  return {{"sessions", std::move(sessions)},
          {"proficiency", std::move(proficiencies)},
          {"rule", {{"sessions_in_a_row", kProficientRun}, {"margin_points", kProficientMargin}}}};
}

std::string csv_of(const std::vector<HistoryEntry>& all) {
  std::ostringstream s;
  s << "date_utc,trainee,case,seed,build,duration_s,economy,resection,safety,visualisation,total,reference_total,"
       "complications,report\n";
  const auto opt = [](const std::optional<double>& v) { return v ? fixed(*v, 2) : std::string(); };
  for (const auto& e : all)
    s << csv_field(e.date_utc) << ',' << csv_field(e.trainee) << ',' << csv_field(e.case_name) << ',' << e.seed << ','
      << csv_field(e.build) << ',' << fixed(e.duration_s, 3) << ',' << opt(e.groups[0]) << ',' << opt(e.groups[1])
      << ',' << opt(e.groups[2]) << ',' << opt(e.groups[3]) << ',' << fixed(e.total, 2) << ',' << opt(e.reference_total)
      << ',' << csv_field(e.complications) << ',' << csv_field(e.report_path) << '\n';
  return s.str();
}

// One learning curve: points per session (0..100) of each group and the total, with the
// demonstration's total as a dashed line where sessions have it.
std::string svg_curves(const std::vector<HistoryEntry>& sessions) {
  const double w = 560, h = 220, l = 40, r = 110, t = 10, b = 30;
  const std::size_t n = sessions.size();
  const auto px = [&](std::size_t i) {
    return l + (n > 1 ? static_cast<double>(i) / static_cast<double>(n - 1) : 0.5) * (w - l - r);
  };
  const auto py = [&](double v) { return t + (100.0 - std::clamp(v, 0.0, 100.0)) / 100.0 * (h - t - b); };
  const char* colours[6] = {"#2a6", "#36c", "#c33", "#c80", "#000", "#888"};
  std::ostringstream s;
  s << "<svg xmlns='http://www.w3.org/2000/svg' width='" << w << "' height='" << h << "'><rect x='" << l << "' y='" << t
    << "' width='" << w - l - r << "' height='" << h - t - b << "' fill='#fafafa' stroke='#999'/>";
  for (int v = 0; v <= 100; v += 50)
    s << "<text x='" << l - 4 << "' y='" << py(v) + 4 << "' font-size='11' text-anchor='end'>" << v << "</text>";
  for (int g = 0; g < 6; ++g) {
    std::ostringstream line;
    bool any = false;
    for (std::size_t i = 0; i < n; ++i) {
      const std::optional<double> v = g < 4    ? sessions[i].groups[g]
                                      : g == 4 ? std::optional<double>(sessions[i].total)
                                               : sessions[i].reference_total;
      if (!v) continue;
      line << fixed(px(i), 1) << ',' << fixed(py(*v), 1) << ' ';
      any = true;
    }
    if (!any) continue;
    s << "<polyline fill='none' stroke='" << colours[g] << "' stroke-width='" << (g == 4 ? 2.5 : 1.2) << "'"
      << (g == 5 ? " stroke-dasharray='5 3'" : "") << " points='" << line.str() << "'/>";
    s << "<text x='" << w - r + 6 << "' y='" << t + 14 * (g + 1) << "' font-size='11' fill='" << colours[g] << "'>"
      << (g < 4    ? kGroupNames[g]
          : g == 4 ? "total"
                   : "demonstration")
      << "</text>";
  }
  s << "<text x='" << (l + w - r) / 2 << "' y='" << h - 8 << "' font-size='12' text-anchor='middle'>session (1 – " << n
    << ")</text></svg>";
  return s.str();
}

std::string html_of(const std::vector<HistoryEntry>& all) {
  std::ostringstream h;
  h << "<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'><title>hysim training history</title><style>"
       "body{font-family:sans-serif;max-width:1100px;margin:2em auto;color:#222}table{border-collapse:collapse}"
       "td,th{border:1px solid #ccc;padding:3px 8px;text-align:left}.good{color:#282}.bad{color:#b22}</style></head>"
       "<body><h1>hysim training history</h1>";
  h << "<p>Proficiency on a case: the last " << kProficientRun << " sessions scored with a reference "
    << "(<code>--reference</code>) each within " << fixed(kProficientMargin, 0)
    << " points of the demonstration's total on the same patient (docs/history.md).</p>";
  for (const auto& [key, sessions] : by_trainee_and_case(all)) {
    const Proficiency p = proficiency(sessions);
    h << "<h2>" << escape_html(key.first) << " — " << escape_html(fs::path(key.second).filename().string())
      << "</h2><p class='" << (p.proficient ? "good" : "bad") << "'>"
      << (p.proficient ? "Proficient" : "Not yet proficient") << ": " << p.in_a_row << " of " << kProficientRun
      << " in a row.</p><figure>" << svg_curves(sessions) << "</figure>";
    h << "<table><tr><th>#</th><th>date</th><th>seed</th><th>time</th><th>economy</th><th>resection</th>"
         "<th>safety</th><th>visualisation</th><th>total</th><th>demonstration</th><th>complications</th></tr>";
    for (std::size_t i = 0; i < sessions.size(); ++i) {
      const auto& e = sessions[i];
      h << "<tr><td>" << i + 1 << "</td><td>" << escape_html(e.date_utc) << "</td><td>" << e.seed << "</td><td>"
        << fixed(e.duration_s, 0) << " s</td>";
      for (int g = 0; g < 4; ++g) h << "<td>" << points(e.groups[g]) << "</td>";
      h << "<td><b>" << fixed(e.total, 0) << "</b></td><td>" << points(e.reference_total) << "</td><td>"
        << escape_html(e.complications) << "</td></tr>";
    }
    h << "</table>";
  }
  if (all.empty()) h << "<p>No sessions.</p>";
  h << "</body></html>\n";
  return h.str();
}

// Writes the files together (both or neither), each checked first.
int write_outputs(const std::vector<std::pair<fs::path, std::string>>& files, std::ostream& out, std::ostream& err) {
  base::OutputSet set;
  for (const auto& [path, text] : files) {
    std::ofstream f(set.stage(path), std::ios::binary);
    f << text;
    f.close();
    if (!f) {
      err << "hysim history: " << path.string() << ": cannot write\n";
      return 1;
    }
  }
  if (const auto error = set.commit()) {
    err << "hysim history: " << *error << "\n";
    return 1;
  }
  for (const auto& [path, text] : files) out << "hysim history: wrote " << path.string() << "\n";
  return 0;
}

int run_history(const HistoryOptions& o, std::ostream& out, std::ostream& err) {
  // Outputs are checked before the database is touched.
  if (!o.csv.empty())
    if (const auto problem = base::output_problem(o.csv)) {
      err << "hysim history: --csv '" << o.csv << "' " << *problem << "\n";
      return exit_code(ErrorKind::bad_input);
    }
  if (!o.html.empty()) {
    std::error_code ec;
    if (fs::exists(o.html, ec) && !fs::is_directory(o.html, ec)) {
      err << "hysim history: --html '" << o.html << "' is a file, not a folder\n";
      return exit_code(ErrorKind::bad_input);
    }
    const fs::path parent = fs::path(o.html).has_parent_path() ? fs::path(o.html).parent_path() : fs::path(".");
    const auto problem =
        fs::is_directory(o.html, ec) ? base::output_problem(fs::path(o.html) / "history.html")
        : fs::is_directory(parent, ec)
            ? std::nullopt
            : std::optional<std::string>("is in a folder that does not exist ('" + parent.string() + "')");
    if (problem) {
      err << "hysim history: --html '" << o.html << "': " << *problem << "\n";
      return exit_code(ErrorKind::bad_input);
    }
  }
  const std::string db = history_location(o.db);
  if (o.import_dir.empty() && !is_postgres_uri(db) && !fs::exists(db)) {
    err << "hysim history: no history yet at " << db << " (a session adds to it; --db FILE for another)\n";
    return exit_code(ErrorKind::bad_input);
  }
  auto history = History::open(db);
  if (!history) {
    err << "hysim history: " << history.error().message << "\n";
    return exit_code(history.error().kind);
  }
  if (!o.import_dir.empty()) return import_reports(*history, o.import_dir, out, err);
  auto sessions = history->sessions(o.trainee, o.case_name);
  if (!sessions) {
    err << "hysim history: " << sessions.error().message << "\n";
    return exit_code(sessions.error().kind);
  }
  std::vector<std::pair<fs::path, std::string>> files;
  if (!o.csv.empty()) files.emplace_back(o.csv, csv_of(*sessions));
  if (!o.html.empty()) {
    std::error_code ec;
    fs::create_directories(o.html, ec);
    if (ec) {
      err << "hysim history: --html '" << o.html << "': cannot create it (" << ec.message() << ")\n";
      return 1;
    }
    files.emplace_back(fs::path(o.html) / "history.html", html_of(*sessions));
  }
  if (o.json)
    out << base::json_text(json_of(*sessions)) << "\n";
  else if (files.empty())
    print_table(*sessions, out);
  return files.empty() ? 0 : write_outputs(files, o.json ? err : out, err);
}

}  // namespace

void add_history_command(CLI::App& root, Commands& commands) {
  auto o = std::make_shared<HistoryOptions>();
  auto* app = root.add_subcommand("history", "The trainee's sessions, learning curves and proficiency");
  app->add_option("--db", o->db,
                  "History database: an SQLite FILE or postgresql://... (default: $HYSIM_HISTORY_DB, else "
                  "$XDG_DATA_HOME/hysim/history.sqlite)");
  app->add_option("--trainee", o->trainee, "Only this trainee's sessions");
  app->add_option("--case", o->case_name, "Only the sessions of this case (as the report names it)");
  app->add_flag("--json", o->json, "The sessions and proficiency as JSON on stdout");
  app->add_option("--csv", o->csv, "Also write the sessions as CSV (for spreadsheets) to FILE");
  app->add_option("--html", o->html, "Write DIR/history.html: learning curves per score group, proficiency");
  app->add_option("--import", o->import_dir,
                  "Append every report.json under DIR (results kept when the "
                  "database could not take them)");
  commands.push_back({app, [o] { return run_history(*o, std::cout, std::cerr); }});
}

}  // namespace hysim::engine
