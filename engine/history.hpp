// The trainee's history: every session's result (who, which case and seed, which build, when, how
// long, every score group, the complications, where its report is, and the whole report.json) kept
// in a database, to follow a trainee's progress. Embedded SQLite, in the user's data directory by
// default ($XDG_DATA_HOME/hysim/history.sqlite), or a training centre's PostgreSQL server shared by
// several simulators (postgresql://...); either created and migrated by hysim with a schema
// version. docs/history.md.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "base/expected.hpp"

namespace hysim::engine {

//! One session as the history keeps it (read from its report.json).
struct HistoryEntry {
  std::string trainee;
  std::string case_name;
  std::uint64_t seed = 0;
  std::string build;     //!< "hysim 0.x (git ...)"
  std::string date_utc;  //!< ISO 8601, e.g. "2026-12-20T11:50:02Z"
  double duration_s = 0.0;
  std::optional<double> groups[4];  //!< economy, resection, safety, visualisation
  double total = 0.0;
  std::optional<double> reference_total;  //!< the demonstration on the same patient (--reference)
  std::string complications;              //!< "perforation at 8.2 s; chips_left at 45.0 s", or empty
  std::string report_path;                //!< where its report.json was written (empty: nowhere)
  std::string report_json;                //!< the whole report
};

//! The schema this build writes (and the newest it reads).
inline constexpr int kHistorySchemaVersion = 1;

//! The default database: $XDG_DATA_HOME/hysim/history.sqlite, else ~/.local/share/hysim/.
std::filesystem::path default_history_path();

//! The environment variable naming the database when no --db is given (a training centre's server).
inline constexpr const char* kHistoryDbVariable = "HYSIM_HISTORY_DB";

//! The database to use: `db_flag` (--db) when given, else $HYSIM_HISTORY_DB when set, else
//! default_history_path(). A PostgreSQL URI or an SQLite file.
std::string history_location(const std::string& db_flag);

//! Whether `db` names a PostgreSQL database (postgresql://... or postgres://...) rather than a file.
bool is_postgres_uri(std::string_view db);

//! `db` as messages name it: a URI with its password (user:PASSWORD@, password=PASSWORD) masked.
std::string history_display_name(const std::string& db);

//! Where a result the database could not take is kept when the session wrote no report: pending/
//! beside an SQLite file, in the default data directory for a server.
std::filesystem::path history_pending_dir(const std::string& db);

//! A session's entry from its report.json text (`hysim history --import`, and every run). An error
//! (bad_input) names what the text lacks.
Expected<HistoryEntry> history_entry(const std::string& report_json, const std::string& report_path);

//! How a History keeps its sessions: an SQLite file or a PostgreSQL server (engine/history_backend.hpp).
class HistoryBackend;

class History {
 public:
  //! Opens and migrates the database `db`: a PostgreSQL URI (is_postgres_uri) or an SQLite file,
  //! created with its folder when missing. Errors (bad_input) name the database (its password
  //! masked): not a database, a newer schema, cannot be created or written; a server that cannot
  //! be reached, refuses the login, or a URI that is not one, with libpq's reason.
  static Expected<History> open(const std::string& db);
  History(History&&) noexcept;
  History& operator=(History&&) noexcept;
  ~History();

  //! Appends one session; the same report appended twice is kept once. Returns whether it was new.
  Expected<bool> append(const HistoryEntry& entry);
  //! The sessions, oldest first, of one trainee and/or case (empty: all).
  Expected<std::vector<HistoryEntry>> sessions(const std::string& trainee, const std::string& case_name) const;
  //! The database as messages name it (history_display_name).
  const std::string& name() const { return name_; }

 private:
  History(std::unique_ptr<HistoryBackend> db, std::string name);
  std::unique_ptr<HistoryBackend> db_;
  std::string name_;
};

//! Proficiency on a case (docs/history.md): the last kProficientRun sessions with a reference each
//! scored a total within kProficientMargin points of the demonstration on the same patient.
inline constexpr int kProficientRun = 3;
inline constexpr double kProficientMargin = 10.0;
struct Proficiency {
  int in_a_row = 0;  //!< the latest sessions in a row within the margin
  bool proficient = false;
};
Proficiency proficiency(const std::vector<HistoryEntry>& sessions_of_one_case);

}  // namespace hysim::engine
