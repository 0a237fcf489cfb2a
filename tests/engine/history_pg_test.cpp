// The training centre's history on a real PostgreSQL server that the suite starts itself: a fresh
// cluster (initdb) in a temporary folder, listening only on a Unix socket there, trust
// authentication, stopped and removed afterwards, also when the test process dies (a watchdog
// process does it when the suite's end of a pipe closes). Run as root (CI), the server runs as the
// `postgres` system user, as PostgreSQL requires. Against it: the schema hysim creates (version 1,
// the SQLite file's tables and columns), sessions read back as the SQLite backend reads them (doubles
// bit for bit, NULLs), a report kept once, a newer schema refused with SQLite's message, concurrent
// first-time creation and writers losing no row; and the built hysim end to end: run --db
// postgresql://... appends, history lists, $HYSIM_HISTORY_DB, an unreachable server keeps the result
// to import later and is one line.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <libpq-fe.h>
#include <netinet/in.h>
#include <pwd.h>
#include <sqlite3.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cfloat>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <latch>
#include <numbers>
#include <string>
#include <thread>
#include <vector>

#include "base/json.hpp"
#include "engine/history.hpp"
#include "engine/report.hpp"
#include "engine/support/run_hysim.hpp"

namespace hysim::engine {
namespace {

namespace fs = std::filesystem;

// The newest /usr/lib/postgresql/N/bin holding initdb, postgres and pg_ctl; empty when none does.
fs::path server_bin_dir() {
  fs::path best;
  int best_version = -1;
  std::error_code ec;
  for (fs::directory_iterator it("/usr/lib/postgresql", ec), end; !ec && it != end; it.increment(ec)) {
    const fs::path bin = it->path() / "bin";
    const std::string name = it->path().filename().string();
    if (name.empty() || !std::all_of(name.begin(), name.end(), [](char c) { return c >= '0' && c <= '9'; })) continue;
    if (!fs::exists(bin / "initdb") || !fs::exists(bin / "postgres") || !fs::exists(bin / "pg_ctl")) continue;
    if (const int v = std::atoi(name.c_str()); v > best_version) {
      best_version = v;
      best = bin;
    }
  }
  return best;
}

// A TCP port nobody listens on now: the socket's name (.s.PGSQL.PORT), as a server on a port would.
int free_port() {
  const int s = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof a;
  int port = 54321;
  if (s >= 0 && ::bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
      ::getsockname(s, reinterpret_cast<sockaddr*>(&a), &len) == 0)
    port = ntohs(a.sin_port);
  if (s >= 0) ::close(s);
  return port;
}

// A temporary folder of its own (mkdtemp), short enough for a Unix socket's path.
fs::path make_temp_dir(const std::string& stem) {
  std::string pattern = "/tmp/" + stem + "-XXXXXX";
  if (!::mkdtemp(pattern.data())) return {};
  return pattern;
}

// A folder removed with everything in it when the test ends, passed or failed.
struct Removed {
  fs::path path;
  ~Removed() {
    std::error_code ec;
    if (!path.empty()) fs::remove_all(path, ec);
  }
};

// One statement on the server, its first value (empty when none); failures fail the test.
std::string sql(const std::string& uri, const std::string& statement) {
  PGconn* c = PQconnectdb(uri.c_str());
  std::string value;
  if (PQstatus(c) != CONNECTION_OK) {
    ADD_FAILURE() << uri << ": " << PQerrorMessage(c);
  } else {
    PGresult* r = PQexec(c, statement.c_str());
    const ExecStatusType s = PQresultStatus(r);
    if (s != PGRES_COMMAND_OK && s != PGRES_TUPLES_OK)
      ADD_FAILURE() << statement << ": " << PQresultErrorMessage(r);
    else if (s == PGRES_TUPLES_OK && PQntuples(r) > 0 && PQnfields(r) > 0)
      value = PQgetvalue(r, 0, 0);
    PQclear(r);
  }
  PQfinish(c);
  return value;
}

// The PostgreSQL server of the suite.
class Server {
 public:
  //! Starts it; an empty string, or why it could not.
  std::string start() {
    const fs::path bin = server_bin_dir();
    if (bin.empty())
      return "no PostgreSQL server in /usr/lib/postgresql/*/bin (initdb, postgres, pg_ctl): install the Debian "
             "package 'postgresql' (.ci/setup does)";
    // PostgreSQL refuses to run as root: then the server is the postgres system user's.
    const passwd* pw = ::geteuid() == 0 ? ::getpwnam("postgres") : nullptr;
    if (::geteuid() == 0 && !pw)
      return "running as root and there is no 'postgres' user to run the server as (package postgresql)";
    const std::string as = pw ? "runuser -u postgres -- " : "";
    dir_ = make_temp_dir("hysim-pg");
    if (dir_.empty()) return "cannot create a temporary folder in /tmp";
    port_ = free_port();
    const std::string data = (dir_ / "data").string();
    const std::string pg_ctl =
        as + testing::shell_quote((bin / "pg_ctl").string()) + " -D " + testing::shell_quote(data);
    // The watchdog: stops the server and removes the folder once the suite's end of the pipe closes,
    // whether the suite ends or dies.
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) return "cannot create a pipe";
    const std::string cleanup =
        "cat >/dev/null; " + pg_ctl + " -m fast -w stop >/dev/null 2>&1; rm -rf " + testing::shell_quote(dir_.string());
    watchdog_ = ::fork();
    if (watchdog_ == 0) {
      ::setpgid(0, 0);  // not stopped by a Ctrl-C meant for the tests before it has cleaned up
      ::dup2(fds[0], 0);
      ::execl("/bin/sh", "sh", "-c", cleanup.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
    ::close(fds[0]);
    pipe_ = fds[1];
    if (watchdog_ < 0) return "cannot fork the watchdog";
    if (pw && ::chown(dir_.c_str(), pw->pw_uid, pw->pw_gid) != 0)
      return "cannot give " + dir_.string() + " to postgres";
    const std::string initdb = as + testing::shell_quote((bin / "initdb").string()) + " -D " +
                               testing::shell_quote(data) +
                               " -U hysim -A trust -E UTF8 --no-locale --no-sync --no-instructions >" +
                               testing::shell_quote((dir_ / "initdb.log").string()) + " 2>&1";
    if (std::system(initdb.c_str()) != 0) return "initdb failed: " + testing::read_file(dir_ / "initdb.log");
    // Trust for everyone but `trainee`, who logs in with a password (a login that can fail).
    const fs::path hba = dir_ / "data" / "pg_hba.conf";
    const std::string rules = testing::read_file(hba);
    if (!(std::ofstream(hba, std::ios::trunc) << "local all trainee scram-sha-256\n" << rules))
      return "cannot write " + hba.string();
    const std::string options = "-k " + dir_.string() + " -c listen_addresses='' -p " + std::to_string(port_) +
                                " -c fsync=off -c synchronous_commit=off -c full_page_writes=off";
    const std::string start = pg_ctl + " -l " + testing::shell_quote((dir_ / "server.log").string()) + " -o " +
                              testing::shell_quote(options) + " -w -t 60 start >/dev/null 2>&1";
    if (std::system(start.c_str()) != 0)
      return "the PostgreSQL server did not start: " + testing::read_file(dir_ / "server.log");
    sql(uri("postgres"), "CREATE ROLE trainee LOGIN PASSWORD 'right'");
    return "";
  }

  //! Stops it and removes its folder (the watchdog does both and is waited for).
  void stop() {
    if (pipe_ >= 0) ::close(pipe_);
    pipe_ = -1;
    if (watchdog_ > 0) ::waitpid(watchdog_, nullptr, 0);
    watchdog_ = -1;
  }

  //! The URI of database `db` on this server.
  std::string uri(const std::string& db) const {
    return "postgresql:///" + db + "?host=" + dir_.string() + "&port=" + std::to_string(port_) + "&user=hysim";
  }
  int port() const { return port_; }
  const fs::path& socket_dir() const { return dir_; }

 private:
  fs::path dir_;
  int port_ = 0;
  pid_t watchdog_ = -1;
  int pipe_ = -1;
};

std::string sample_report(const std::string& trainee, std::uint64_t seed, const std::string& date) {
  ReportInput in;
  in.case_name = "resect-polyp-sessile.toml";
  in.trainee = trainee;
  in.date_utc = date;
  in.seed = seed;
  in.hysim_version = "hysim test";
  in.metrics.duration_s = 100.0 + static_cast<double>(seed);
  in.metrics.surface_seen_fraction = 0.5;
  in.complications.push_back({"perforation", 8.25});
  in.reference = ReferenceScore{{90, 95, 80, 70}, {true, true, true, true}, 84.0, 50.0};
  return report_json(in);
}

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

void expect_same(const HistoryEntry& a, const HistoryEntry& b, const std::string& what) {
  SCOPED_TRACE(what);
  EXPECT_EQ(a.trainee, b.trainee);
  EXPECT_EQ(a.case_name, b.case_name);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.build, b.build);
  EXPECT_EQ(a.date_utc, b.date_utc);
  EXPECT_EQ(bits(a.duration_s), bits(b.duration_s)) << a.duration_s << " vs " << b.duration_s;
  for (int g = 0; g < 4; ++g) {
    ASSERT_EQ(a.groups[g].has_value(), b.groups[g].has_value()) << "group " << g;
    if (a.groups[g]) {
      EXPECT_EQ(bits(*a.groups[g]), bits(*b.groups[g])) << *a.groups[g] << " vs " << *b.groups[g];
    }
  }
  EXPECT_EQ(bits(a.total), bits(b.total)) << a.total << " vs " << b.total;
  ASSERT_EQ(a.reference_total.has_value(), b.reference_total.has_value());
  if (a.reference_total) {
    EXPECT_EQ(bits(*a.reference_total), bits(*b.reference_total));
  }
  EXPECT_EQ(a.complications, b.complications);
  EXPECT_EQ(a.report_path, b.report_path);
  EXPECT_EQ(a.report_json, b.report_json);
}

class HistoryPostgres : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    server_ = new Server;
    problem_ = new std::string(server_->start());
  }
  static void TearDownTestSuite() {
    server_->stop();
    delete server_;
    delete problem_;
  }
  void SetUp() override {
    ASSERT_TRUE(problem_->empty()) << *problem_;
    // A database of its own for each test.
    static int tests = 0;
    db_ = "history" + std::to_string(++tests);
    sql(server_->uri("postgres"), "CREATE DATABASE " + db_);
  }
  std::string uri() const { return server_->uri(db_); }

  static Server* server_;
  static std::string* problem_;
  std::string db_;
};
Server* HistoryPostgres::server_ = nullptr;
std::string* HistoryPostgres::problem_ = nullptr;

std::vector<std::string> sqlite_columns(const fs::path& file, const std::string& table) {
  sqlite3* raw = nullptr;
  std::vector<std::string> out;
  sqlite3_open(file.c_str(), &raw);
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(raw, ("SELECT name FROM pragma_table_info('" + table + "') ORDER BY cid").c_str(), -1, &st,
                     nullptr);
  while (sqlite3_step(st) == SQLITE_ROW) out.emplace_back(reinterpret_cast<const char*>(sqlite3_column_text(st, 0)));
  sqlite3_finalize(st);
  sqlite3_close(raw);
  return out;
}

std::vector<std::string> pg_columns(const std::string& uri, const std::string& table) {
  const std::string list = sql(uri,
                               "SELECT string_agg(column_name::text, ',' ORDER BY ordinal_position) FROM "
                               "information_schema.columns WHERE table_schema = current_schema() AND table_name = '" +
                                   table + "'");
  std::vector<std::string> out;
  for (std::size_t i = 0; i <= list.size();) {
    const std::size_t comma = std::min(list.find(',', i), list.size());
    if (comma > i) out.push_back(list.substr(i, comma - i));
    i = comma + 1;
  }
  return out;
}

TEST_F(HistoryPostgres, CreatesTheSchemaOfTheSqliteFileAtVersionOne) {
  auto h = History::open(uri());
  ASSERT_TRUE(h) << h.error().message;
  EXPECT_EQ(h->name(), uri());
  EXPECT_EQ(sql(uri(), "SELECT value FROM meta WHERE key = 'schema_version'"), "1");
  EXPECT_TRUE(h->sessions("", "")->empty());
  ASSERT_TRUE(History::open(uri())) << "opening it again changes nothing";
  EXPECT_EQ(sql(uri(), "SELECT count(*) FROM meta"), "1");
  const Removed temp{make_temp_dir("hysim-history-pg-schema")};
  const fs::path& dir = temp.path;
  ASSERT_TRUE(History::open((dir / "h.sqlite").string()));
  for (const char* table : {"meta", "sessions"}) {
    EXPECT_EQ(pg_columns(uri(), table), sqlite_columns(dir / "h.sqlite", table)) << table;
    EXPECT_FALSE(pg_columns(uri(), table).empty()) << table;
  }
}

TEST_F(HistoryPostgres, ReadsBackWhatTheSqliteFileReadsBackBitForBit) {
  const Removed temp{make_temp_dir("hysim-history-pg-same")};
  const fs::path& dir = temp.path;
  auto pg = History::open(uri());
  auto lite = History::open((dir / "h.sqlite").string());
  ASSERT_TRUE(pg) << pg.error().message;
  ASSERT_TRUE(lite) << lite.error().message;
  // Doubles that a short text form would not carry, NULL groups, dates out of insertion order and
  // equal dates (then the order of insertion), text beyond ASCII.
  const double values[] = {0.1 + 0.2, 1.0 / 3.0, 5e-324, DBL_MAX, std::numbers::pi * 1e100, -2.5, 123456789.12345679};
  const char* dates[] = {"2026-12-20T10:00:05Z", "2026-12-20T10:00:01Z", "2026-12-20T10:00:05Z",
                         "2026-11-30T23:59:59Z", "2026-12-20T10:00:01Z", "2026-12-21T00:00:00Z"};
  std::vector<HistoryEntry> in;
  for (std::uint64_t i = 0; i < 6; ++i) {
    const std::string trainee = i % 2 ? "Zoë Ångström" : "alice";
    auto e = history_entry(sample_report(trainee, i, dates[i]), "/reports/" + std::to_string(i) + "/report.json");
    ASSERT_TRUE(e) << e.error().message;
    e->seed = i == 5 ? 0xffffffffffffffffull : i;
    e->duration_s = values[i % 7];
    e->groups[0] = values[(i + 1) % 7];
    e->groups[1] = i % 3 ? std::optional<double>() : values[(i + 2) % 7];
    e->groups[2] = i % 2 ? std::optional<double>() : values[(i + 3) % 7];
    e->groups[3] = values[(i + 4) % 7];
    e->total = values[(i + 5) % 7];
    e->reference_total = i == 4 ? std::optional<double>() : values[(i + 6) % 7];
    if (i == 3) e->case_name = "inspect-normal.toml";
    if (i == 2) e->complications.clear();
    in.push_back(*e);
    ASSERT_TRUE(*pg->append(*e));
    ASSERT_TRUE(*lite->append(*e));
  }
  for (const auto& [trainee, case_name] : std::vector<std::pair<std::string, std::string>>{
           {"", ""}, {"alice", ""}, {"Zoë Ångström", ""}, {"", "inspect-normal.toml"}, {"nobody", ""}}) {
    auto a = pg->sessions(trainee, case_name);
    auto b = lite->sessions(trainee, case_name);
    ASSERT_TRUE(a) << a.error().message;
    ASSERT_TRUE(b) << b.error().message;
    ASSERT_EQ(a->size(), b->size()) << trainee << " " << case_name;
    for (std::size_t i = 0; i < a->size(); ++i) expect_same((*a)[i], (*b)[i], trainee + "/" + case_name);
  }
  // Oldest first; equal dates in the order they came; every value as it went in.
  const auto all = *pg->sessions("", "");
  const std::size_t order[] = {3, 1, 4, 0, 2, 5};
  for (std::size_t i = 0; i < 6; ++i) expect_same(all[i], in[order[i]], "row " + std::to_string(i));
  // What SQLite stores as an integer (-0.0) the server keeps as it is.
  auto signed_zero = history_entry(sample_report("zero", 9, "2027-01-01T00:00:00Z"), "");
  ASSERT_TRUE(signed_zero);
  signed_zero->total = -0.0;
  ASSERT_TRUE(pg->append(*signed_zero));
  EXPECT_EQ(bits(pg->sessions("zero", "")->at(0).total), bits(-0.0));
}

TEST_F(HistoryPostgres, TheSameReportTwiceIsKeptOnce) {
  auto a = History::open(uri());
  auto b = History::open(uri());
  ASSERT_TRUE(a && b);
  auto e = history_entry(sample_report("alice", 1, "2026-12-20T10:00:00Z"), "/x/report.json");
  ASSERT_TRUE(e);
  EXPECT_TRUE(*a->append(*e));
  EXPECT_FALSE(*a->append(*e));
  EXPECT_FALSE(*b->append(*e)) << "from another connection too";
  EXPECT_EQ(sql(uri(), "SELECT count(*) FROM sessions"), "1");
}

TEST_F(HistoryPostgres, ANewerSchemaIsRefusedAsTheSqliteFileRefusesIt) {
  ASSERT_TRUE(History::open(uri()));
  sql(uri(), "UPDATE meta SET value = '7' WHERE key = 'schema_version'");
  auto newer = History::open(uri());
  ASSERT_FALSE(newer);
  EXPECT_EQ(newer.error().kind, ErrorKind::bad_input);
  const Removed temp{make_temp_dir("hysim-history-pg-newer")};
  const fs::path& dir = temp.path;
  const std::string file = (dir / "h.sqlite").string();
  ASSERT_TRUE(History::open(file));
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(file.c_str(), &raw), SQLITE_OK);
  sqlite3_exec(raw, "UPDATE meta SET value = '7' WHERE key = 'schema_version'", nullptr, nullptr, nullptr);
  sqlite3_close(raw);
  auto lite = History::open(file);
  ASSERT_FALSE(lite);
  std::string expected = lite.error().message;
  expected.replace(expected.find(file), file.size(), uri());
  EXPECT_EQ(newer.error().message, expected);
  EXPECT_EQ(sql(uri(), "SELECT value FROM meta WHERE key = 'schema_version'"), "7") << "left as it was";
}

TEST_F(HistoryPostgres, ConcurrentWritersOnAFreshDatabaseLoseNoRow) {
  // Four simulators, each with its own connection, open the fresh database at the same moment (one
  // of them creates the schema) and append 20 sessions each.
  constexpr int kWriters = 4, kSessions = 20;
  std::latch start(kWriters);
  std::atomic<int> failures{0};
  std::vector<std::string> problems(kWriters);
  std::vector<std::thread> writers;
  for (int w = 0; w < kWriters; ++w)
    writers.emplace_back([&, w] {
      start.arrive_and_wait();
      auto h = History::open(uri());
      if (!h) {
        problems[static_cast<std::size_t>(w)] = h.error().message;
        ++failures;
        return;
      }
      for (int i = 0; i < kSessions; ++i) {
        auto e = history_entry(
            sample_report("t" + std::to_string(w), static_cast<std::uint64_t>(100 * w + i), "2026-12-20T10:00:00Z"),
            "");
        auto appended = e ? h->append(*e) : Expected<bool>(e.error());
        if (!appended || !*appended) {
          problems[static_cast<std::size_t>(w)] = appended ? "kept once" : appended.error().message;
          ++failures;
        }
      }
    });
  for (auto& t : writers) t.join();
  EXPECT_EQ(failures.load(), 0) << problems[0] << problems[1] << problems[2] << problems[3];
  EXPECT_EQ(History::open(uri())->sessions("", "")->size(), static_cast<std::size_t>(kWriters * kSessions));
  EXPECT_EQ(sql(uri(), "SELECT count(*) FROM meta"), "1");
}

TEST_F(HistoryPostgres, AServerItCannotUseIsOneLineNamingTheDatabaseWithoutItsPassword) {
  const Removed temp{make_temp_dir("hysim-history-pg-none")};
  const fs::path& nothing = temp.path;  // a socket folder with no server
  const std::string unreachable =
      "postgresql://hysim:s3cret@/history?host=" + nothing.string() + "&port=" + std::to_string(server_->port());
  const std::string masked =
      "postgresql://hysim:****@/history?host=" + nothing.string() + "&port=" + std::to_string(server_->port());
  EXPECT_EQ(history_display_name(unreachable), masked);
  EXPECT_EQ(history_display_name("postgres://u:p@h:5432/d?sslmode=require&password=x&user=u"),
            "postgres://u:****@h:5432/d?sslmode=require&password=****&user=u");
  EXPECT_EQ(history_display_name("postgresql://u@h/d"), "postgresql://u@h/d");
  EXPECT_EQ(history_display_name("/a:b@c/h.sqlite"), "/a:b@c/h.sqlite") << "a file is named as it is";
  const auto refused = [](const std::string& db, const std::string& name, const std::string& reason) {
    auto h = History::open(db);
    ASSERT_FALSE(h) << db;
    EXPECT_EQ(h.error().kind, ErrorKind::bad_input);
    const std::string& m = h.error().message;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    EXPECT_EQ(m.find("s3cret"), std::string::npos) << m;
    EXPECT_EQ(m.rfind("history database " + name + ": ", 0), 0u) << m;
    EXPECT_NE(m.find(reason), std::string::npos) << m;
  };
  refused(unreachable, masked, "cannot connect (connection to server on socket");
  refused(uri() + "&nosuchoption=1", uri() + "&nosuchoption=1", "not a PostgreSQL connection URI (invalid URI query");
  // A URI libpq cannot parse, it quotes: without its password.
  refused("postgres://u:s3cret@[::1/db", "postgres://u:****@[::1/db",
          "not a PostgreSQL connection URI (end of string reached when looking for matching \"]\" in IPv6 host "
          "address in URI: \"postgres://u:****@[::1/db\")");
  refused(uri() + "&password=s3cret=x", uri() + "&password=****",
          "not a PostgreSQL connection URI (extra key/value separator");
  refused(server_->uri("nosuchdb"), server_->uri("nosuchdb"), "database \"nosuchdb\" does not exist");
  // A login the server refuses, and the same one with the right password (its name masked too).
  sql(server_->uri("postgres"), "CREATE DATABASE " + db_ + "_owned OWNER trainee");
  const std::string login = "postgresql://trainee:s3cret@/" + db_ + "_owned?host=" + server_->socket_dir().string() +
                            "&port=" + std::to_string(server_->port());
  const std::string login_masked = "postgresql://trainee:****@/" + db_ +
                                   "_owned?host=" + server_->socket_dir().string() +
                                   "&port=" + std::to_string(server_->port());
  refused(login, login_masked, "password authentication failed for user \"trainee\"");
  std::string right = login;
  right.replace(right.find("s3cret"), 6, "right");
  auto h = History::open(right);
  ASSERT_TRUE(h) << h.error().message;
  EXPECT_EQ(h->name(), login_masked);
}

TEST_F(HistoryPostgres, HysimRunAppendsToTheServerAndHistoryListsIt) {
  const Removed temp{make_temp_dir("hysim-history-pg-run")};
  const fs::path& dir = temp.path;
  const std::string normal = std::string(HYSIM_SOURCE_DIR) + "/scenarios/cases/normal-cavity.toml";
  const testing::RunResult r =
      testing::run_hysim({"run", "--case", normal, "--seed", "1", "--headless", "--ticks", "300", "--trainee", "alice",
                          "--db", uri(), "--report", (dir / "r1").string()},
                         dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("hysim: history: alice's session added to " + uri()), std::string::npos) << r.out;
  const testing::RunResult json = testing::run_hysim({"history", "--db", uri(), "--json"}, dir);
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const base::Json doc = base::Json::parse(json.out);
  ASSERT_EQ(doc["sessions"].size(), 1u) << json.out;
  EXPECT_EQ(doc["sessions"][0]["seed"], 1);
  EXPECT_EQ(doc["sessions"][0]["trainee"], "alice");
  EXPECT_EQ(doc["sessions"][0]["report"], (dir / "r1" / "report.json").string());
  // $HYSIM_HISTORY_DB names the database when no --db is given; --db comes first.
  ASSERT_EQ(::setenv(kHistoryDbVariable, uri().c_str(), 1), 0);
  const testing::RunResult by_env = testing::run_hysim({"history", "--json"}, dir);
  const testing::RunResult by_flag = testing::run_hysim({"history", "--db", (dir / "none.sqlite").string()}, dir);
  ::unsetenv(kHistoryDbVariable);
  ASSERT_EQ(by_env.exit_code, 0) << by_env.err;
  EXPECT_EQ(base::Json::parse(by_env.out)["sessions"].size(), 1u);
  EXPECT_EQ(by_flag.exit_code, 2);
  EXPECT_NE(by_flag.err.find("no history yet at " + (dir / "none.sqlite").string()), std::string::npos) << by_flag.err;
}

TEST_F(HistoryPostgres, AnUnreachableServerKeepsTheResultToImportLater) {
  const Removed temp{make_temp_dir("hysim-history-pg-kept")};
  const fs::path& dir = temp.path;
  const fs::path nothing = dir / "no-server";  // a socket folder with no server
  fs::create_directories(nothing);
  const std::string unreachable =
      "postgresql://hysim:s3cret@/history?host=" + nothing.string() + "&port=" + std::to_string(server_->port());
  const std::string masked = history_display_name(unreachable);
  const std::string normal = std::string(HYSIM_SOURCE_DIR) + "/scenarios/cases/normal-cavity.toml";
  const auto kept_in = [](const std::string& err) {
    const std::string from = "the result is kept in ";
    const std::size_t a = err.find(from), b = err.find(" (hysim history --import");
    return a == std::string::npos || b == std::string::npos ? std::string()
                                                            : err.substr(a + from.size(), b - a - from.size());
  };
  // With a report: the report is written and is what is kept.
  const testing::RunResult with_report =
      testing::run_hysim({"run", "--case", normal, "--seed", "1", "--headless", "--ticks", "300", "--trainee", "alice",
                          "--db", unreachable, "--report", (dir / "r1").string()},
                         dir);
  EXPECT_EQ(with_report.exit_code, 1) << with_report.err;
  EXPECT_TRUE(fs::exists(dir / "r1" / "report.json"));
  EXPECT_EQ(kept_in(with_report.err), (dir / "r1").string()) << with_report.err;
  EXPECT_EQ(with_report.err.find("s3cret"), std::string::npos) << with_report.err;
  EXPECT_NE(with_report.err.find("hysim: history: history database " + masked + ": cannot connect ("),
            std::string::npos)
      << with_report.err;
  EXPECT_EQ(std::count(with_report.err.begin(), with_report.err.end(), '\n'), 1) << with_report.err;
  // Without one: the result goes to pending/ in the default data directory (no file to put it beside).
  const testing::RunResult pending = testing::run_hysim({"run", "--case", normal, "--seed", "2", "--headless",
                                                         "--ticks", "300", "--trainee", "alice", "--db", unreachable},
                                                        dir);
  EXPECT_EQ(pending.exit_code, 1) << pending.err;
  const std::string kept = kept_in(pending.err);
  const Removed kept_folder{kept};
  ASSERT_FALSE(kept.empty()) << pending.err;
  EXPECT_EQ(fs::path(kept).parent_path(), default_history_path().parent_path() / "pending") << kept;
  EXPECT_TRUE(fs::exists(fs::path(kept) / "report.json")) << kept;
  // Imported into the live server afterwards, both of them, once.
  for (const std::string& from : {(dir / "r1").string(), kept}) {
    const testing::RunResult imported = testing::run_hysim({"history", "--db", uri(), "--import", from}, dir);
    EXPECT_EQ(imported.exit_code, 0) << imported.err;
    EXPECT_NE(imported.out.find("imported 1 session from " + from + " (0 already in " + uri()), std::string::npos)
        << imported.out;
  }
  EXPECT_EQ(History::open(uri())->sessions("alice", "")->size(), 2u);
  // `hysim history` on the unreachable server: one line naming it, exit 2.
  const testing::RunResult listed = testing::run_hysim({"history", "--db", unreachable}, dir);
  EXPECT_EQ(listed.exit_code, 2);
  EXPECT_EQ(std::count(listed.err.begin(), listed.err.end(), '\n'), 1) << listed.err;
  EXPECT_EQ(listed.err.rfind("hysim history: history database " + masked + ": cannot connect (", 0), 0u) << listed.err;
}

}  // namespace
}  // namespace hysim::engine
