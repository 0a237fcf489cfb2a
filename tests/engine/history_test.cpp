// The trainee's history against known answers: a report goes in and comes out with every field, the
// same report twice is kept once, concurrent writers lose no row, a newer schema or a file that is
// not a database is refused with its name, the proficiency rule; and end to end through the built
// hysim: run --trainee appends, history lists, --json/--csv/--html, and a result the database
// could not take is kept and imported later.
#include "engine/history.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "base/json.hpp"
#include "engine/report.hpp"
#include "engine/support/run_hysim.hpp"

namespace hysim::engine {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("hysim-history-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string sample_report(const std::string& trainee, std::uint64_t seed, double total_hint) {
  ReportInput in;
  in.case_name = "resect-polyp-sessile.toml";
  in.trainee = trainee;
  in.date_utc = "2026-12-20T10:00:0" + std::to_string(seed % 10) + "Z";
  in.seed = seed;
  in.hysim_version = "hysim test";
  in.metrics.duration_s = 100.0 + total_hint;
  in.metrics.surface_seen_fraction = 0.5;
  in.complications.push_back({"perforation", 8.25});
  in.reference = ReferenceScore{{90, 95, 80, 70}, {true, true, true, true}, 84.0, 50.0};
  return report_json(in);
}

TEST(History, AReportGoesInAndComesOutWithEveryFieldOnce) {
  const fs::path dir = temp_dir("roundtrip");
  auto h = History::open(dir / "sub" / "h.sqlite");
  ASSERT_TRUE(h) << h.error().message;
  const std::string text = sample_report("alice", 3, 0);
  auto e = history_entry(text, "/x/report.json");
  ASSERT_TRUE(e) << e.error().message;
  ASSERT_TRUE(h->append(*e));
  EXPECT_TRUE(*h->append(*e) == false) << "the same report is kept once";
  auto all = h->sessions("", "");
  ASSERT_TRUE(all);
  ASSERT_EQ(all->size(), 1u);
  const HistoryEntry& got = (*all)[0];
  const base::Json doc = base::Json::parse(text);
  EXPECT_EQ(got.trainee, "alice");
  EXPECT_EQ(got.case_name, "resect-polyp-sessile.toml");
  EXPECT_EQ(got.seed, 3u);
  EXPECT_EQ(got.build, "hysim test");
  EXPECT_EQ(got.date_utc, "2026-12-20T10:00:03Z");
  EXPECT_DOUBLE_EQ(got.duration_s, 100.0);
  EXPECT_DOUBLE_EQ(got.total, doc["score"]["total"].get<double>());
  ASSERT_TRUE(got.groups[0]);
  EXPECT_DOUBLE_EQ(*got.groups[0], doc["score"]["economy"].get<double>());
  EXPECT_FALSE(got.groups[1]) << "an inspection has no resection group";
  ASSERT_TRUE(got.reference_total);
  EXPECT_DOUBLE_EQ(*got.reference_total, 84.0);
  EXPECT_EQ(got.complications, "perforation at 8.25 s");
  EXPECT_EQ(got.report_path, "/x/report.json");
  EXPECT_EQ(got.report_json, text);
  EXPECT_TRUE(h->sessions("bob", "")->empty());
  EXPECT_EQ(h->sessions("alice", "resect-polyp-sessile.toml")->size(), 1u);
  fs::remove_all(dir);
}

TEST(History, ConcurrentWritersLoseNoRow) {
  const fs::path dir = temp_dir("concurrent");
  const fs::path db = dir / "h.sqlite";
  ASSERT_TRUE(History::open(db));
  std::vector<std::thread> writers;
  std::atomic<int> failures{0};
  for (int w = 0; w < 4; ++w)
    writers.emplace_back([&, w] {
      auto h = History::open(db);  // each its own connection, as several simulators would
      if (!h) {
        ++failures;
        return;
      }
      for (int i = 0; i < 20; ++i) {
        auto e = history_entry(sample_report("t" + std::to_string(w), static_cast<std::uint64_t>(100 * w + i), 0), "");
        if (!e || !h->append(*e)) ++failures;
      }
    });
  for (auto& t : writers) t.join();
  EXPECT_EQ(failures.load(), 0);
  EXPECT_EQ(History::open(db)->sessions("", "")->size(), 80u);
  fs::remove_all(dir);
}

TEST(History, ANewerSchemaOrAFileThatIsNoDatabaseIsRefusedByName) {
  const fs::path dir = temp_dir("refused");
  const fs::path db = dir / "h.sqlite";
  ASSERT_TRUE(History::open(db));
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &raw), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(raw, "UPDATE meta SET value = '7' WHERE key = 'schema_version'", nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(raw);
  auto newer = History::open(db);
  ASSERT_FALSE(newer);
  EXPECT_NE(newer.error().message.find(db.string()), std::string::npos);
  EXPECT_NE(newer.error().message.find("schema version 7 is newer than this hysim's (1)"), std::string::npos)
      << newer.error().message;
  std::ofstream(dir / "junk.sqlite") << "this is not a database, it is a note about one, long enough to be read";
  auto junk = History::open(dir / "junk.sqlite");
  ASSERT_FALSE(junk);
  EXPECT_NE(junk.error().message.find("not a hysim history"), std::string::npos) << junk.error().message;
  EXPECT_FALSE(History::open(dir)) << "a folder";
  EXPECT_FALSE(history_entry("{}", "r.json"));
  EXPECT_FALSE(history_entry("not json", "r.json"));
  fs::remove_all(dir);
}

TEST(History, ProficiencyIsThreeInARowWithinTheMarginOfTheDemonstration) {
  const auto session = [](double total, std::optional<double> ref) {
    HistoryEntry e;
    e.total = total;
    e.reference_total = ref;
    return e;
  };
  EXPECT_FALSE(proficiency({}).proficient);
  EXPECT_TRUE(proficiency({session(50, 90), session(85, 90), session(81, 90), session(95, 90)}).proficient);
  EXPECT_EQ(proficiency({session(85, 90), session(79, 90), session(85, 90), session(90, 90)}).in_a_row, 2);
  // A session without a reference says nothing either way.
  EXPECT_TRUE(proficiency({session(85, 90), session(20, std::nullopt), session(85, 90), session(90, 90)}).proficient);
}

TEST(HistoryCommand, RunsAppendTheHistoryListsExportsAndKeepsWhatItCannotTake) {
  const fs::path dir = temp_dir("command");
  const std::string db = (dir / "h.sqlite").string();
  const std::string normal = std::string(HYSIM_SOURCE_DIR) + "/scenarios/cases/normal-cavity.toml";
  for (const char* seed : {"1", "2"}) {
    const testing::RunResult r =
        testing::run_hysim({"run", "--case", normal, "--seed", seed, "--headless", "--ticks", "300", "--trainee",
                            "alice", "--db", db, "--report", (dir / (std::string("r") + seed)).string()},
                           dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("hysim: history: alice's session added to " + db), std::string::npos) << r.out;
  }
  const testing::RunResult table = testing::run_hysim({"history", "--db", db}, dir);
  ASSERT_EQ(table.exit_code, 0) << table.err;
  EXPECT_NE(table.out.find("alice on normal-cavity.toml: 2 sessions, not yet proficient"), std::string::npos)
      << table.out;
  const testing::RunResult json = testing::run_hysim({"history", "--db", db, "--trainee", "alice", "--json", "--csv",
                                                      (dir / "h.csv").string(), "--html", (dir / "html").string()},
                                                     dir);
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const base::Json doc = base::Json::parse(json.out);
  ASSERT_EQ(doc["sessions"].size(), 2u);
  EXPECT_EQ(doc["sessions"][0]["seed"], 1);
  EXPECT_EQ(doc["sessions"][1]["seed"], 2);
  EXPECT_EQ(doc["sessions"][0]["report"], (dir / "r1" / "report.json").string());
  EXPECT_TRUE(doc["sessions"][0]["score"]["total"].is_number());
  const std::string csv = testing::read_file(dir / "h.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3) << csv;
  EXPECT_NE(testing::read_file(dir / "html" / "history.html").find("<polyline"), std::string::npos);

  // A database it cannot write to (a newer schema here): the session still runs, its report is
  // written, the error says where the result is kept, and --import adds it once the database is fine.
  const std::string newer = (dir / "newer.sqlite").string();
  ASSERT_TRUE(History::open(newer));
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(newer.c_str(), &raw), SQLITE_OK);
  sqlite3_exec(raw, "UPDATE meta SET value = '2' WHERE key = 'schema_version'", nullptr, nullptr, nullptr);
  sqlite3_close(raw);
  const testing::RunResult kept =
      testing::run_hysim({"run", "--case", normal, "--seed", "3", "--headless", "--ticks", "300", "--trainee", "alice",
                          "--db", newer, "--report", (dir / "r3").string()},
                         dir);
  EXPECT_EQ(kept.exit_code, 1);
  EXPECT_TRUE(fs::exists(dir / "r3" / "report.json"));
  EXPECT_NE(kept.err.find("is newer than this hysim's"), std::string::npos) << kept.err;
  EXPECT_NE(kept.err.find("hysim history --import " + (dir / "r3").string()), std::string::npos) << kept.err;
  const testing::RunResult imported =
      testing::run_hysim({"history", "--db", db, "--import", (dir / "r3").string()}, dir);
  ASSERT_EQ(imported.exit_code, 0) << imported.err;
  EXPECT_NE(imported.out.find("imported 1 session"), std::string::npos) << imported.out;
  const testing::RunResult again = testing::run_hysim({"history", "--db", db, "--import", dir.string()}, dir);
  EXPECT_NE(again.out.find("imported 0 sessions"), std::string::npos) << again.out;
  EXPECT_EQ(History::open(db)->sessions("alice", "")->size(), 3u);

  // Bad input: no database yet, an import folder that is not one.
  const testing::RunResult none = testing::run_hysim({"history", "--db", (dir / "none.sqlite").string()}, dir);
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("no history yet at"), std::string::npos) << none.err;
  const testing::RunResult notdir =
      testing::run_hysim({"history", "--db", db, "--import", (dir / "nope").string()}, dir);
  EXPECT_EQ(notdir.exit_code, 2);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace hysim::engine
