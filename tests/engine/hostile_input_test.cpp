// Hostile but realistic input, from the outside: the built `hysim` executable, one test per class
// of input (outputs in the way, streams that never end, crash tails, empty values, stored counts,
// limits, exit codes by kind, units, interrupted sessions). Each asserts the exit code, the one
// line on stderr, and that nothing was left half-written.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "scenarios/recording.hpp"

namespace hysim::engine {
namespace {

namespace fs = std::filesystem;

struct Result {
  int rc = -1;
  std::string out, err;
};

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}

std::size_t line_count(const std::string& s) { return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n')); }

std::set<std::string> listing(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::recursive_directory_iterator(dir)) names.insert(fs::relative(e.path(), dir).string());
  return names;
}

class HostileInput : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("hysim-hostile-" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    // One recording for the recording classes: 1500 ticks of the tour, 15 state hashes.
    const Result r = run_in(root_, "run --headless --seed 42 --ticks 1500 --record r.hysimrec");
    ASSERT_EQ(r.rc, 0) << r.err;
    recording_ = slurp(root_ / "r.hysimrec");
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }

  void SetUp() override {
    dir_ = root_ / ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::create_directories(dir_);
  }

  static Result run_in(const fs::path& dir, const std::string& args) {
    const fs::path out = dir / ".stdout", err = dir / ".stderr";
    const std::string cmd = "cd " + quote(dir.string()) + " && " +
                            quote(std::string(HYSIM_BINARY_DIR) + "/engine/hysim") + " " + args + " >" +
                            quote(out.string()) + " 2>" + quote(err.string()) + " </dev/null";
    const int status = std::system(cmd.c_str());
    Result r;
    r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(out);
    r.err = slurp(err);
    fs::remove(out);
    fs::remove(err);
    return r;
  }
  Result run(const std::string& args) const { return run_in(dir_, args); }
  void write(const std::string& name, const std::string& bytes) const {
    std::ofstream(dir_ / name, std::ios::binary) << bytes;
  }

  static fs::path root_;
  static std::string recording_;
  fs::path dir_;
};

fs::path HostileInput::root_;
std::string HostileInput::recording_;

// Bad input: exit 2, exactly one line on stderr, nothing on it twice ("Run with --help").
void expect_bad_input(const Result& r, const std::string& must_contain) {
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_EQ(line_count(r.err), 1u) << r.err;
  EXPECT_NE(r.err.find(must_contain), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("Run with --help"), std::string::npos) << r.err;
}

// --- outputs: checked before any work, written atomically, nothing left after a failure ---------

TEST_F(HostileInput, AnOutputBesideWhichAFolderStandsIsRefusedBeforeWork) {
  fs::create_directories(dir_ / "d" / "s.labels.json");
  expect_bad_input(run("scene --seed 2 --out d/s.ply"), "s.labels.json' is a folder");
  EXPECT_EQ(listing(dir_), (std::set<std::string>{"d", "d/s.labels.json"}));
}

TEST_F(HostileInput, AnOutputInAMissingFolderIsBadInputForEveryCommand) {
  expect_bad_input(run("scene --out nodir/s.ply"), "does not exist");
  expect_bad_input(run("generate --type myoma --out nodir/m.ply"), "does not exist");
  expect_bad_input(run("run --headless --ticks 10 --record nodir/r.hysimrec"), "does not exist");
  EXPECT_TRUE(listing(dir_).empty());
}

TEST_F(HostileInput, AReportFolderWithAFileInTheWayLeavesNothing) {
  fs::create_directories(dir_ / "rep" / "report.json");
  expect_bad_input(run("run --headless --seed 1 --ticks 10 --report rep"), "report.json");
  fs::remove_all(dir_ / "rep");
  fs::create_directories(dir_ / "rep" / "report.html");
  expect_bad_input(run("run --headless --seed 1 --ticks 10 --report rep"), "report.html");
  EXPECT_EQ(listing(dir_), (std::set<std::string>{"rep", "rep/report.html"}));
}

TEST_F(HostileInput, AStagesFolderInTheWayLeavesNoScene) {
  write("stages", "a file");
  expect_bad_input(run("scene --seed 2 --out s.ply --stages stages"), "is a file, not a folder");
  EXPECT_EQ(listing(dir_), (std::set<std::string>{"stages"}));
}

TEST_F(HostileInput, ARecordingOverTheCaseFileIsRefusedAndTheCaseKept) {
  const std::string text = slurp(fs::path(HYSIM_SOURCE_DIR) / "scenarios/cases/normal-cavity.toml");
  write("case.toml", text);
  expect_bad_input(run("run --headless --ticks 10 --case case.toml --record ./case.toml"), "is the input file");
  EXPECT_EQ(slurp(dir_ / "case.toml"), text);
}

// --- streams that never end, and crash tails ----------------------------------------------------

// The header record's end: prologue, frame header, then the payload size the frame declares.
std::size_t header_end(const std::string& recording) {
  std::uint32_t size = 0;
  for (int i = 0; i < 4; ++i)
    size |= static_cast<std::uint32_t>(static_cast<unsigned char>(recording[scenarios::kPrologueBytes + i])) << (8 * i);
  return scenarios::kPrologueBytes + scenarios::kFrameHeaderBytes + size;
}

TEST_F(HostileInput, AStreamOfZerosThatNeverEndsIsGivenUp) {
  // Zeros from inside the header: nothing to replay, a clear error. Zeros after some records: the
  // records before them replay. The writer is killed by SIGPIPE once hysim stops reading.
  for (const std::size_t keep : {std::size_t{664}, header_end(recording_) + 700}) {
    const fs::path fifo = dir_ / ("f" + std::to_string(keep) + ".rec");
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    const std::string feed = "(head -c " + std::to_string(keep) + " " + quote((root_ / "r.hysimrec").string()) +
                             "; cat /dev/zero) > " + quote(fifo.string()) + " 2>/dev/null &";
    ASSERT_EQ(std::system(feed.c_str()), 0);
    const Result r = run("replay " + fifo.filename().string() + " --verify");
    if (keep < header_end(recording_)) {
      expect_bad_input(r, "truncated recording: the header record is cut off by zeros");
    } else {
      EXPECT_EQ(r.rc, 0) << r.err;
      EXPECT_NE(r.out.find("cut off"), std::string::npos) << r.out;
      EXPECT_NE(r.out.find("then more than"), std::string::npos) << r.out;
    }
  }
}

TEST_F(HostileInput, ZerosFromAPageBoundaryEndTheReplayAsTruncated) {
  ASSERT_GT(recording_.size(), 8192u);
  const std::size_t page = (recording_.size() / 2) / 4096 * 4096;
  write("z.hysimrec", recording_.substr(0, page) + std::string(recording_.size() - page, '\0'));
  const Result r = run("replay z.hysimrec --verify");
  EXPECT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("cut off"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("all match"), std::string::npos) << r.out;
}

// --- counts stored in files are checked against what is read ------------------------------------

TEST_F(HostileInput, AnExtraStateHashRecordIsDamageNotASilentMismatch) {
  auto rec = scenarios::read_recording_bytes(recording_);
  ASSERT_TRUE(rec) << rec.error().message;
  std::vector<std::byte> bytes;
  scenarios::encode_prologue_and_header(rec->header, bytes);
  std::uint64_t last_hash = 0;
  for (const auto& record : rec->records) {
    if (const auto* h = std::get_if<scenarios::StateHashRecord>(&record)) last_hash = h->tick;
    if (std::holds_alternative<scenarios::EndRecord>(record))
      scenarios::encode_record(scenarios::StateHashRecord{last_hash + 100, 0x1234}, bytes);
    scenarios::encode_record(record, bytes);
  }
  write("extra.hysimrec", std::string(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
  expect_bad_input(run("replay extra.hysimrec --verify"), "does not follow its tick record");
}

// --- empty values, numbers read one way, limits -------------------------------------------------

TEST_F(HostileInput, AnEmptyValueIsNeverADefault) {
  expect_bad_input(run("generate --type myoma --diameter-mm '' --out m.ply"), "--diameter-mm: '' is empty");
  expect_bad_input(run("generate --type myoma --seed '' --out m.ply"), "--seed: '' is empty");
  expect_bad_input(run("generate --type polyp --base '' --out m.ply"), "--base: '' is empty");
  expect_bad_input(run("scene --location '' --out s.ply"), "--location: '' is empty");
  expect_bad_input(run("run --headless --seed '' --ticks 10"), "--seed: '' is empty");
  EXPECT_TRUE(listing(dir_).empty());
}

TEST_F(HostileInput, NumbersAreReadOneWayOnEveryFlag) {
  expect_bad_input(run("run --headless --ticks 1e3"), "--ticks: '1e3' is not an integer");
  expect_bad_input(run("run --headless --ticks 010x"), "--ticks: '010x' is not a number");
  expect_bad_input(run("run --headless --tick-ms inf"), "--tick-ms: 'inf' is not a finite number");
  expect_bad_input(run("render --default-organ --fov 0x40 --out v.png"), "--fov: '0x40' is not a number");
  expect_bad_input(run("generate --type myoma --diameter-mm 1e999 --out m.ply"), "is not a finite number");
  // Seeds are decimal or 0x hex everywhere, as in case files: the same scene either way.
  ASSERT_EQ(run("scene --seed 0x10 --out a.ply").rc, 0);
  ASSERT_EQ(run("scene --seed 16 --out b.ply").rc, 0);
  EXPECT_EQ(slurp(dir_ / "a.ply"), slurp(dir_ / "b.ply"));
}

TEST_F(HostileInput, MoreThanEightPathologiesAreRefused) {
  std::string args = "scene --out s.ply";
  for (int k = 0; k < 9; ++k) args += " --type polyp";
  expect_bad_input(run(args), "9 pathologies given");
  expect_bad_input(run("scene --pathologies 9 --out s.ply"), "--pathologies: '9' is out of range");
}

// --- messages that help -------------------------------------------------------------------------

TEST_F(HostileInput, AnOrganInMetresIsNamedAsSuch) {
  // A tetrahedron the size of a uterus, written in metres.
  std::ostringstream off;
  off << "OFF\n4 4 0\n0 0 0\n0.08 0 0\n0 0.05 0\n0 0 0.05\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  write("metres.off", off.str());
  expect_bad_input(run("scene --organ metres.off --out s.ply"), "1000x too small for a uterus: is the file in metres?");
}

TEST_F(HostileInput, ObjFaceIndicesAreCheckedWithTheirLine) {
  const std::string vertices = "v 0 0 0\nv 80 0 0\nv 0 50 0\nv 0 0 50\n";
  write("zero.obj", vertices + "f 1 3 2\nf 0 2 4\n");
  expect_bad_input(run("scene --organ zero.obj --out s.ply"), "zero.obj':6: face index '0' is 0");
  write("past.obj", vertices + "f 1 3 9\n");
  expect_bad_input(run("scene --organ past.obj --out s.ply"), "past.obj':5: face index '9' is past the last vertex");
  write("negative.obj", vertices + "f -1 -2 -3\n");
  expect_bad_input(run("scene --organ negative.obj --out s.ply"), "is relative (negative)");
}

TEST_F(HostileInput, MeshCountsAreCheckedAgainstWhatIsRead) {
  write("short.off", "OFF\n4 4 0\n0 0 0\n80 0 0\n0 50 0\n0 0 50\n3 0 2 1\n");
  expect_bad_input(run("scene --organ short.off --out s.ply"), "the header counts 4 vertices and 4 faces");
  write("short.ply",
        "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
        "element face 4\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n80 0 0\n0 50 0\n0 0 50\n"
        "3 0 2 1\n");
  expect_bad_input(run("scene --organ short.ply --out s.ply"), "the header counts 8 vertex and face lines");
  std::string stl(84 + 50 * 3, '\0');  // says 4 triangles, holds 3
  stl[80] = 4;
  write("short.stl", stl);
  expect_bad_input(run("scene --organ short.stl --out s.ply"), "the binary STL header counts 4 triangles");
}

TEST_F(HostileInput, AFolderGivenAsAFileIsNamedAsAFolder) {
  fs::create_directories(dir_ / "prof");
  const Result r = run("devices --decode prof/ 00");
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find("is a folder"), std::string::npos) << r.err;
  expect_bad_input(run("run --headless --ticks 10 --input mock:prof"), "is a folder");
}

TEST_F(HostileInput, ACaseTitleWithControlCharactersIsRefused) {
  std::string text = slurp(fs::path(HYSIM_SOURCE_DIR) / "scenarios/cases/normal-cavity.toml");
  const auto at = text.find("title = \"");
  ASSERT_NE(at, std::string::npos);
  text.insert(at + 9, "\\u001b[31m");
  write("escape.toml", text);
  const Result r = run("validate escape.toml");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("control character 0x1b"), std::string::npos) << r.err;
}

// --- interrupted sessions -----------------------------------------------------------------------

TEST_F(HostileInput, CtrlCClosesTheRecordingAndPrintsTheSummary) {
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::chdir(dir_.c_str());
    std::freopen(".stdout", "w", stdout);
    std::freopen(".stderr", "w", stderr);
    const std::string bin = std::string(HYSIM_BINARY_DIR) + "/engine/hysim";
    ::execl(bin.c_str(), bin.c_str(), "run", "--headless", "--seed", "5", "--ticks", "100000000", "--record",
            "i.hysimrec", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Interrupt once the session has recorded past its header (the scene is built and ticking).
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::minutes(5);
  std::error_code ec;
  const auto recorded = [&] {
    const auto size = fs::file_size(dir_ / "i.hysimrec", ec);
    return ec ? 0 : size;
  };
  while (recorded() < 64 * 1024 && std::chrono::steady_clock::now() < give_up)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ::kill(pid, SIGINT);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  const std::string out = slurp(dir_ / ".stdout");
  EXPECT_NE(out.find("interrupted (signal 2)"), std::string::npos) << out;
  EXPECT_NE(out.find("hysim: recording i.hysimrec"), std::string::npos) << out;
  const auto rec = scenarios::read_recording(dir_ / "i.hysimrec");
  ASSERT_TRUE(rec) << rec.error().message;
  EXPECT_TRUE(rec->complete);
  EXPECT_FALSE(rec->truncated);
  const Result replay = run("replay i.hysimrec --verify");
  EXPECT_EQ(replay.rc, 0) << replay.err;
}

}  // namespace
}  // namespace hysim::engine
