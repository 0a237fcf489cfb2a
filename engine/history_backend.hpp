// The history's storage behind one interface (engine/history.hpp): an embedded SQLite file
// (history.cpp) or a training centre's PostgreSQL server (history_postgres.cpp). Both hold the same
// schema, version kHistorySchemaVersion: tables `meta` (key, value; schema_version) and `sessions`
// (one row per session, `digest` unique), and read back the same sessions in the same order.
// Internal to engine/history.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "base/expected.hpp"
#include "engine/history.hpp"

namespace hysim::engine {

class HistoryBackend {
 public:
  virtual ~HistoryBackend() = default;
  //! Appends one session under its report's `digest`; false when a row of that digest was there.
  virtual Expected<bool> append(const HistoryEntry& entry, const std::string& digest) = 0;
  //! The sessions of one trainee and/or case (empty: all), by date_utc (bytewise), then by insertion.
  virtual Expected<std::vector<HistoryEntry>> sessions(const std::string& trainee, const std::string& case_name) = 0;
};

//! Opens (creating) and migrates an SQLite history file; messages name `file`.
Expected<std::unique_ptr<HistoryBackend>> open_sqlite_history(const std::filesystem::path& file);
//! Connects to a PostgreSQL history by its URI and migrates it; messages name `name` (masked).
Expected<std::unique_ptr<HistoryBackend>> open_postgres_history(const std::string& uri, const std::string& name);

//! `text` (libpq's reason, which may quote the URI) with the passwords of URI `db` masked.
std::string without_passwords(std::string text, const std::string& db);

//! The session row's columns after `digest`, in the order both backends write (parameters 2..16)
//! and read (columns 0..14) them.
inline constexpr const char* kSessionColumns =
    "trainee, case_name, seed, build, date_utc, duration_s, economy, resection, safety, visualisation, total, "
    "reference_total, complications, report_path, report_json";

//! Binds one session as parameters 1..16 (digest, then kSessionColumns): text(i, string) and
//! real(i, optional<double>) bind parameter i.
template <class Text, class Real>
void bind_session_row(const HistoryEntry& e, const std::string& digest, const std::string& seed, Text&& text,
                      Real&& real) {
  text(1, digest);
  text(2, e.trainee);
  text(3, e.case_name);
  text(4, seed);
  text(5, e.build);
  text(6, e.date_utc);
  real(7, std::optional<double>(e.duration_s));
  for (int g = 0; g < 4; ++g) real(8 + g, e.groups[g]);
  real(12, std::optional<double>(e.total));
  real(13, e.reference_total);
  text(14, e.complications);
  text(15, e.report_path);
  text(16, e.report_json);
}

//! One session from a row of kSessionColumns: str(c) and opt(c) read column c as text and as an
//! optional double.
template <class Str, class Opt>
HistoryEntry read_session_row(Str&& str, Opt&& opt) {
  HistoryEntry e;
  e.trainee = str(0);
  e.case_name = str(1);
  e.seed = std::strtoull(str(2).c_str(), nullptr, 10);
  e.build = str(3);
  e.date_utc = str(4);
  e.duration_s = opt(5).value_or(0.0);
  for (int g = 0; g < 4; ++g) e.groups[g] = opt(6 + g);
  e.total = opt(10).value_or(0.0);
  e.reference_total = opt(11);
  e.complications = str(12);
  e.report_path = str(13);
  e.report_json = str(14);
  return e;
}

//! The refusal of a database written by a newer hysim, the same for every backend.
inline Error newer_schema_error(const std::string& name, int version) {
  return fail("history database " + name + ": schema version " + std::to_string(version) +
              " is newer than this hysim's (" + std::to_string(kHistorySchemaVersion) +
              "): use the hysim that wrote it, or another --db");
}

}  // namespace hysim::engine
