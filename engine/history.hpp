// The trainee's history: every session's result (who, which case and seed, which build, when, how
// long, every score group, the complications, where its report is, and the whole report.json) kept
// in a database, to follow a trainee's progress. Embedded SQLite, in the user's data directory by
// default ($XDG_DATA_HOME/hysim/history.sqlite), created and migrated by hysim with a schema
// version. docs/history.md.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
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

//! A session's entry from its report.json text (`hysim history --import`, and every run). An error
//! (bad_input) names what the text lacks.
Expected<HistoryEntry> history_entry(const std::string& report_json, const std::string& report_path);

class History {
 public:
  //! Opens (creating the file and its folder when missing) and migrates the database. Errors
  //! (bad_input) name the file: not a database, a newer schema, cannot be created or written.
  static Expected<History> open(const std::filesystem::path& file);
  History(History&&) noexcept;
  History& operator=(History&&) noexcept;
  ~History();

  //! Appends one session; the same report appended twice is kept once. Returns whether it was new.
  Expected<bool> append(const HistoryEntry& entry);
  //! The sessions, oldest first, of one trainee and/or case (empty: all).
  Expected<std::vector<HistoryEntry>> sessions(const std::string& trainee, const std::string& case_name) const;
  const std::filesystem::path& file() const { return file_; }

 private:
  struct Db;
  History(std::unique_ptr<Db> db, std::filesystem::path file);
  std::unique_ptr<Db> db_;
  std::filesystem::path file_;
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
