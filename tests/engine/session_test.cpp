#include "engine/session.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "scenarios/recording.hpp"

namespace hysim::engine {
namespace {

namespace fs = std::filesystem;

const std::string kCases = std::string(HYSIM_SOURCE_DIR) + "/scenarios/cases/";

fs::path temp(const std::string& name) {
  const auto dir = fs::temp_directory_path() / "hysim_session_test";
  fs::create_directories(dir);
  return dir / name;
}

struct Outcome {
  int rc;
  std::string out, err;
};

RunOptions opts(std::string case_path, std::optional<std::uint64_t> seed, std::uint64_t ticks, std::string input,
                std::string record = "", std::string report = "") {
  RunOptions o;
  o.case_path = std::move(case_path);
  o.seed = seed;
  o.ticks = ticks;
  o.input = std::move(input);
  o.record = std::move(record);
  o.report = std::move(report);
  return o;
}

Outcome run(RunOptions o) {
  std::ostringstream out, err;
  o.headless = true;
  const int rc = run_session(o, out, err);
  return {rc, out.str(), err.str()};
}

Outcome replay(const fs::path& file, bool verify) {
  std::ostringstream out, err;
  ReplayOptions o;
  o.file = file.string();
  o.verify = verify;
  const int rc = replay_session(o, out, err);
  return {rc, out.str(), err.str()};
}

std::vector<std::uint64_t> hashes_of(const fs::path& file) {
  const auto rec = scenarios::read_recording(file);
  EXPECT_TRUE(rec) << rec.error().message;
  std::vector<std::uint64_t> h;
  for (const auto& r : rec->records)
    if (const auto* s = std::get_if<scenarios::StateHashRecord>(&r)) h.push_back(s->hash);
  return h;
}

// Rewrites a recording with one change to the inputs of tick `tick`.
void rewrite_with_changed_input(const fs::path& in, const fs::path& out, std::uint64_t tick) {
  auto rec = scenarios::read_recording(in);
  ASSERT_TRUE(rec);
  std::vector<std::byte> bytes;
  scenarios::encode_prologue_and_header(rec->header, bytes);
  for (auto& r : rec->records) {
    if (auto* t = std::get_if<scenarios::TickRecord>(&r); t && t->tick == tick)
      t->samples[0].translation_rate[2] = t->samples[0].translation_rate[2] > 0 ? -1.0 : 1.0;
    scenarios::encode_record(r, bytes);
  }
  std::ofstream f(out, std::ios::binary);
  f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

TEST(Session, RecordThenReplayVerifiesEveryHash) {
  const auto file = temp("tour.hysimrec");
  const auto r = run(opts(kCases + "polyp-sessile.toml", 11, 300, "tour", file.string()));
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(hashes_of(file).size(), 3u);  // ticks 99, 199, 299
  const auto p = replay(file, true);
  EXPECT_EQ(p.rc, 0) << p.err;
  EXPECT_NE(p.out.find("verified 3 of 3 state hashes: all match"), std::string::npos) << p.out;
}

// A recording kept in the tree (tests/engine/data, myoma-figo1.toml seed 3, 600 ticks of the
// tour): every change that keeps behaviour must still verify it, on every build. A deliberate
// change of behaviour regenerates it, as a golden file is:
//   hysim run --headless --case scenarios/cases/myoma-figo1.toml --seed 3 --ticks 600
//     --record tests/engine/data/myoma-figo1-seed3.hysimrec
TEST(Session, TheRecordingKeptInTheTreeStillVerifies) {
  const auto p = replay(fs::path(HYSIM_SOURCE_DIR) / "tests/engine/data/myoma-figo1-seed3.hysimrec", true);
  EXPECT_EQ(p.rc, 0) << p.err;
  EXPECT_NE(p.out.find("verified 6 of 6 state hashes: all match"), std::string::npos) << p.out;
}

TEST(Session, SameSeedSameHashesOtherSeedOtherHashes) {
  const auto a = temp("a.hysimrec"), b = temp("b.hysimrec"), c = temp("c.hysimrec");
  for (const auto& [file, seed] : {std::pair{a, 5u}, std::pair{b, 5u}, std::pair{c, 6u}}) {
    const auto r = run(opts(kCases + "normal-cavity.toml", seed, 200, "tour", file.string()));
    ASSERT_EQ(r.rc, 0) << r.err;
  }
  EXPECT_EQ(hashes_of(a), hashes_of(b));
  EXPECT_NE(hashes_of(a), hashes_of(c));
}

TEST(Session, ChangedInputFailsAtTheFirstHashAfterIt) {
  const auto file = temp("orig.hysimrec"), changed = temp("changed.hysimrec");
  ASSERT_EQ(run(opts(kCases + "normal-cavity.toml", 3, 400, "tour", file.string())).rc, 0);
  rewrite_with_changed_input(file, changed, 150);
  const auto p = replay(changed, true);
  EXPECT_EQ(p.rc, 1);
  EXPECT_NE(p.err.find("state differs at tick 199"), std::string::npos) << p.err;
}

TEST(Session, TruncatedRecordingReplaysUpToItsEnd) {
  const auto file = temp("full.hysimrec"), cut = temp("cut.hysimrec");
  ASSERT_EQ(run(opts(kCases + "normal-cavity.toml", 4, 400, "tour", file.string())).rc, 0);
  const auto size = fs::file_size(file);
  fs::copy_file(file, cut, fs::copy_options::overwrite_existing);
  fs::resize_file(cut, size * 6 / 10);
  const auto p = replay(cut, true);
  EXPECT_EQ(p.rc, 0) << p.err;
  EXPECT_NE(p.out.find("cut off"), std::string::npos) << p.out;
  EXPECT_NE(p.out.find("all match"), std::string::npos) << p.out;
}

TEST(Session, BadInputIsExitTwoWithAMessage) {
  const auto bad_case = temp("bad.toml");
  std::ofstream(bad_case) << "format = 1\ntitle = 3\n";
  auto r = run(opts(bad_case.string(), std::nullopt, 10, "auto"));
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("bad.toml:2:"), std::string::npos) << r.err;
  r = run(opts(kCases + "normal-cavity.toml", std::nullopt, 10, "joystick"));
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("allowed: auto, tour"), std::string::npos) << r.err;
  r = run(opts(kCases + "normal-cavity.toml", std::nullopt, 10, "mock:/nonexistent.script"));
  EXPECT_EQ(r.rc, 2);
  const auto garbage = temp("garbage.hysimrec");
  std::ofstream(garbage) << "not a recording";
  const auto p = replay(garbage, true);
  EXPECT_EQ(p.rc, 2);
  EXPECT_FALSE(p.err.empty());
}

TEST(Session, ReportAndTickAccounting) {
  const auto dir = temp("report");
  fs::remove_all(dir);
  const auto r = run(opts(kCases + "polyp-pedunculated-fundal.toml", 9, 250, "tour", "", dir.string()));
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("250 ticks (0.25 s simulated)"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(dir / "report.html"));
  EXPECT_TRUE(fs::exists(dir / "report.json"));
}

}  // namespace
}  // namespace hysim::engine
