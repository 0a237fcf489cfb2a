// The history's storage behind one interface (engine/history.hpp): an embedded SQLite file
// (history.cpp) or a training centre's PostgreSQL server (history_postgres.cpp). Both hold the same
// schema, version kHistorySchemaVersion: tables `meta` (key, value; schema_version) and `sessions`
// (one row per session, `digest` unique), and read back the same sessions in the same order.
// Internal to engine/history.
#pragma once

#include <filesystem>
#include <memory>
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

//! The refusal of a database written by a newer hysim, the same for every backend.
inline Error newer_schema_error(const std::string& name, int version) {
  return fail("history database " + name + ": schema version " + std::to_string(version) +
              " is newer than this hysim's (" + std::to_string(kHistorySchemaVersion) +
              "): use the hysim that wrote it, or another --db");
}

}  // namespace hysim::engine
