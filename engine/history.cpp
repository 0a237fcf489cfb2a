#include "engine/history.hpp"

#include <sqlite3.h>

#include <algorithm>
#include <cstdlib>
#include <span>
#include <sstream>

#include "base/checksum.hpp"
#include "base/json.hpp"
#include "engine/history_backend.hpp"

namespace hysim::engine {

namespace fs = std::filesystem;

namespace {

constexpr const char* kGroups[4] = {"economy", "resection", "safety", "visualisation"};

// The schema, version 1. `digest` (the report's hash) keeps a report appended twice once.
constexpr const char* kSchemaV1 = R"sql(
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS sessions (
  id INTEGER PRIMARY KEY AUTOINCREMENT,
  digest TEXT NOT NULL UNIQUE,
  trainee TEXT NOT NULL,
  case_name TEXT NOT NULL,
  seed TEXT NOT NULL,
  build TEXT NOT NULL,
  date_utc TEXT NOT NULL,
  duration_s REAL NOT NULL,
  economy REAL, resection REAL, safety REAL, visualisation REAL,
  total REAL NOT NULL,
  reference_total REAL,
  complications TEXT NOT NULL,
  report_path TEXT NOT NULL,
  report_json TEXT NOT NULL);
CREATE INDEX IF NOT EXISTS sessions_by_trainee ON sessions (trainee, case_name, date_utc);
)sql";

std::string hex(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

}  // namespace

fs::path default_history_path() {
  if (const char* xdg = std::getenv("XDG_DATA_HOME"); xdg && *xdg) return fs::path(xdg) / "hysim" / "history.sqlite";
  const char* home = std::getenv("HOME");
  return fs::path(home && *home ? home : ".") / ".local" / "share" / "hysim" / "history.sqlite";
}

Expected<HistoryEntry> history_entry(const std::string& file_text, const std::string& report_path) {
  // The report as written (report.json ends with a newline) and as a session hands it over are one.
  const std::string text = file_text.substr(0, file_text.find_last_not_of(" \t\r\n") + 1);
  const base::Json doc = base::Json::parse(text, nullptr, false);
  if (doc.is_discarded() || !doc.is_object()) return fail(report_path + ": not a session report (not JSON)");
  for (const char* key : {"case", "seed", "hysim", "metrics", "score"})
    if (!doc.contains(key)) return fail(report_path + ": not a session report (no '" + key + "')");
  const base::Json& score = doc["score"];
  if (!score.is_object() || !score.contains("total") || !score["total"].is_number())
    return fail(report_path + ": a report without a score (written by an older hysim)");
  HistoryEntry e;
  e.trainee = doc.value("trainee", std::string("anonymous"));
  e.case_name = doc["case"].is_string() ? doc["case"].get<std::string>() : "";
  e.seed = doc["seed"].is_number_unsigned() ? doc["seed"].get<std::uint64_t>() : 0;
  e.build = doc["hysim"].is_string() ? doc["hysim"].get<std::string>() : "";
  e.date_utc = doc.value("date_utc", std::string());
  e.duration_s = doc["metrics"].value("duration_s", 0.0);
  for (int g = 0; g < 4; ++g)
    if (score.contains(kGroups[g]) && score[kGroups[g]].is_number()) e.groups[g] = score[kGroups[g]].get<double>();
  e.total = score["total"].get<double>();
  if (score.contains("reference") && score["reference"].is_object() && score["reference"]["total"].is_number())
    e.reference_total = score["reference"]["total"].get<double>();
  if (doc.contains("complications") && doc["complications"].is_array())
    for (const base::Json& c : doc["complications"]) {
      if (!e.complications.empty()) e.complications += "; ";
      std::ostringstream s;
      s << c.value("kind", std::string("?")) << " at " << c.value("t_s", 0.0) << " s";
      e.complications += s.str();
    }
  e.report_path = report_path;
  e.report_json = text;
  return e;
}

namespace {

// The SQLite backend: one file, opened by each session that appends (several at once wait up to
// 10 s for each other's writes).
class SqliteHistory final : public HistoryBackend {
 public:
  explicit SqliteHistory(std::string name) : name_(std::move(name)) {}
  ~SqliteHistory() override {
    if (handle_) sqlite3_close(handle_);
  }
  SqliteHistory(const SqliteHistory&) = delete;
  SqliteHistory& operator=(const SqliteHistory&) = delete;

  Status open() {
    if (sqlite3_open_v2(name_.c_str(), &handle_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) != SQLITE_OK)
      return fail("history database " + name_ + ": cannot be opened (" + error() + ")");
    sqlite3_busy_timeout(handle_, 10000);  // several sessions may append at once
    std::string why;
    // Read the schema version first: a newer database is refused before anything is written to it.
    sqlite3_stmt* st = nullptr;
    int version = 0;
    if (sqlite3_prepare_v2(handle_, "SELECT value FROM meta WHERE key = 'schema_version'", -1, &st, nullptr) ==
        SQLITE_OK) {
      if (sqlite3_step(st) == SQLITE_ROW)
        version = std::atoi(reinterpret_cast<const char*>(sqlite3_column_text(st, 0)));
      sqlite3_finalize(st);
    } else {
      const std::string message = error();
      sqlite3_finalize(st);
      if (message.find("no such table") == std::string::npos)
        return fail("history database " + name_ + ": not a hysim history (" + message + ")");
    }
    if (version > kHistorySchemaVersion) return newer_schema_error(name_, version);
    if (version < kHistorySchemaVersion) {
      if (!exec("BEGIN IMMEDIATE", why) || !exec(kSchemaV1, why) ||
          !exec("INSERT OR REPLACE INTO meta (key, value) VALUES ('schema_version', '1')", why) || !exec("COMMIT", why))
        return fail("history database " + name_ + ": cannot be written (" + why + ")");
    }
    return Status::ok();
  }

  Expected<bool> append(const HistoryEntry& e, const std::string& digest) override {
    sqlite3_stmt* st = nullptr;
    const std::string sql = std::string("INSERT OR IGNORE INTO sessions (digest, ") + kSessionColumns +
                            ") VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16)";
    if (sqlite3_prepare_v2(handle_, sql.c_str(), -1, &st, nullptr) != SQLITE_OK)
      return fail("history database " + name_ + ": " + error());
    const auto text = [st](int i, const std::string& s) { sqlite3_bind_text(st, i, s.c_str(), -1, SQLITE_TRANSIENT); };
    const auto real = [st](int i, const std::optional<double>& v) {
      if (v)
        sqlite3_bind_double(st, i, *v);
      else
        sqlite3_bind_null(st, i);
    };
    bind_session_row(e, digest, std::to_string(e.seed), text, real);
    const int rc = sqlite3_step(st);
    sqlite3_finalize(st);
    if (rc != SQLITE_DONE) return fail("history database " + name_ + ": cannot append (" + error() + ")");
    return sqlite3_changes(handle_) > 0;
  }

  Expected<std::vector<HistoryEntry>> sessions(const std::string& trainee, const std::string& case_name) override {
    sqlite3_stmt* st = nullptr;
    const std::string sql = std::string("SELECT ") + kSessionColumns +
                            " FROM sessions WHERE (?1 = '' OR trainee = ?1) AND (?2 = '' OR case_name = ?2) ORDER BY "
                            "date_utc, id";
    if (sqlite3_prepare_v2(handle_, sql.c_str(), -1, &st, nullptr) != SQLITE_OK)
      return fail("history database " + name_ + ": " + error());
    sqlite3_bind_text(st, 1, trainee.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(st, 2, case_name.c_str(), -1, SQLITE_TRANSIENT);
    std::vector<HistoryEntry> out;
    const auto str = [st](int i) {
      const unsigned char* t = sqlite3_column_text(st, i);
      return t ? std::string(reinterpret_cast<const char*>(t)) : std::string();
    };
    const auto opt = [st](int i) -> std::optional<double> {
      if (sqlite3_column_type(st, i) == SQLITE_NULL) return std::nullopt;
      return sqlite3_column_double(st, i);
    };
    int rc = 0;
    while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
      out.push_back(read_session_row(str, opt));
    }
    sqlite3_finalize(st);
    if (rc != SQLITE_DONE) return fail("history database " + name_ + ": " + error());
    return out;
  }

 private:
  std::string error() const { return handle_ ? sqlite3_errmsg(handle_) : "out of memory"; }
  bool exec(const char* sql, std::string& why) {
    char* message = nullptr;
    if (sqlite3_exec(handle_, sql, nullptr, nullptr, &message) == SQLITE_OK) return true;
    why = message ? message : error();
    sqlite3_free(message);
    return false;
  }

  std::string name_;
  sqlite3* handle_ = nullptr;
};

}  // namespace

Expected<std::unique_ptr<HistoryBackend>> open_sqlite_history(const fs::path& file) {
  const std::string name = file.string();
  std::error_code ec;
  if (file.has_parent_path() && !fs::exists(file.parent_path(), ec)) {
    fs::create_directories(file.parent_path(), ec);
    if (ec) return fail("history database " + name + ": cannot create its folder (" + ec.message() + ")");
  }
  if (fs::is_directory(file, ec)) return fail("history database " + name + ": is a folder, not a file");
  auto db = std::make_unique<SqliteHistory>(name);
  if (const Status st = db->open(); !st) return st.error();
  return std::unique_ptr<HistoryBackend>(std::move(db));
}

std::string history_location(const std::string& db_flag) {
  if (!db_flag.empty()) return db_flag;
  if (const char* env = std::getenv(kHistoryDbVariable); env && *env) return env;
  return default_history_path().string();
}

bool is_postgres_uri(std::string_view db) { return db.starts_with("postgresql://") || db.starts_with("postgres://"); }

namespace {

constexpr std::string_view kMask = "****";

// Where a URI's passwords are (offset, length): user:PASSWORD@host, and ?password=PASSWORD.
std::vector<std::pair<std::size_t, std::size_t>> uri_passwords(const std::string& db) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  if (!is_postgres_uri(db)) return out;
  const std::size_t begin = db.find("://") + 3;
  const std::size_t end = std::min(db.find_first_of("/?", begin), db.size());
  // The password is everything between the first ':' and the last '@' of user:password@host.
  const std::size_t at = db.rfind('@', end == 0 ? 0 : end - 1);
  const std::size_t colon = db.find(':', begin);
  if (at != std::string::npos && at >= begin && at < end && colon < at) out.emplace_back(colon + 1, at - colon - 1);
  if (const std::size_t query = db.find('?', end); query != std::string::npos)
    for (std::size_t i = query + 1; i <= db.size();) {
      const std::size_t amp = std::min(db.find('&', i), db.size());
      if (db.compare(i, 9, "password=") == 0 && i + 9 <= amp) out.emplace_back(i + 9, amp - i - 9);
      i = amp + 1;
    }
  return out;
}

}  // namespace

std::string history_display_name(const std::string& db) {
  std::string out = db;
  const auto secrets = uri_passwords(db);
  for (auto it = secrets.rbegin(); it != secrets.rend(); ++it) out.replace(it->first, it->second, kMask);
  return out;
}

std::string without_passwords(std::string text, const std::string& db) {
  const auto replace_all = [&text](const std::string& what, std::string_view with) {
    if (what.empty()) return;
    for (std::size_t i = text.find(what); i != std::string::npos; i = text.find(what, i + with.size()))
      text.replace(i, what.size(), with);
  };
  replace_all(db, history_display_name(db));
  for (const auto& [at, length] : uri_passwords(db)) replace_all(db.substr(at, length), kMask);
  return text;
}

fs::path history_pending_dir(const std::string& db) {
  return (is_postgres_uri(db) ? default_history_path() : fs::path(db)).parent_path() / "pending";
}

History::History(std::unique_ptr<HistoryBackend> db, std::string name) : db_(std::move(db)), name_(std::move(name)) {}
History::History(History&&) noexcept = default;
History& History::operator=(History&&) noexcept = default;
History::~History() = default;

Expected<History> History::open(const std::string& db) {
  const std::string name = history_display_name(db);
  auto backend = is_postgres_uri(db) ? open_postgres_history(db, name) : open_sqlite_history(db);
  if (!backend) return backend.error();
  return History(std::move(*backend), name);
}

Expected<bool> History::append(const HistoryEntry& e) {
  return db_->append(e, hex(base::state_hash(std::as_bytes(std::span(e.report_json.data(), e.report_json.size())))));
}

Expected<std::vector<HistoryEntry>> History::sessions(const std::string& trainee, const std::string& case_name) const {
  return db_->sessions(trainee, case_name);
}

Proficiency proficiency(const std::vector<HistoryEntry>& sessions) {
  Proficiency p;
  for (auto it = sessions.rbegin(); it != sessions.rend(); ++it) {
    if (!it->reference_total) continue;  // no reference: says nothing either way
    if (it->total + kProficientMargin < *it->reference_total) break;
    ++p.in_a_row;
  }
  p.proficient = p.in_a_row >= kProficientRun;
  return p;
}

}  // namespace hysim::engine
