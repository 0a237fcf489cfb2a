// The trainee's screens' content: the start screen lists a random patient first, then every valid
// case of the library by file name with its title and briefing (not the template, not random.toml,
// not an invalid file); the debrief gives the score, the figures and where report.json was written.
#include "engine/trainee_ui.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "engine/session.hpp"
#include "engine/session_input.hpp"
#include "scenarios/case.hpp"

namespace hysim::engine {
namespace {

TEST(TraineeUi, TheStartScreenListsARandomPatientThenTheLibrary) {
  const auto cases = case_library(std::string(HYSIM_SOURCE_DIR) + "/scenarios/cases");
  ASSERT_GT(cases.size(), 5u);
  EXPECT_EQ(cases[0].title, "Random patient");
  EXPECT_TRUE(cases[0].path.empty());
  for (std::size_t i = 1; i < cases.size(); ++i) {
    const std::string name = std::filesystem::path(cases[i].path).filename().string();
    EXPECT_NE(name, "TEMPLATE.toml");
    EXPECT_NE(name, "random.toml");
    EXPECT_FALSE(cases[i].title.empty()) << name;
    EXPECT_FALSE(cases[i].briefing.empty()) << name;
    if (i > 1) {
      EXPECT_LT(cases[i - 1].path, cases[i].path) << "by file name";
    }
  }
  const auto figo1 = std::find_if(cases.begin(), cases.end(),
                                  [](const LibraryCase& c) { return c.path.ends_with("/myoma-figo1.toml"); });
  ASSERT_NE(figo1, cases.end());
  EXPECT_EQ(figo1->title, scenarios::load_case_file(figo1->path).spec->title);
}

TEST(TraineeUi, AnInvalidCaseIsLeftOffTheList) {
  const auto dir = std::filesystem::temp_directory_path() / ("hysim_library_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(std::string(HYSIM_SOURCE_DIR) + "/scenarios/cases/normal-cavity.toml", dir / "a.toml",
                             std::filesystem::copy_options::overwrite_existing);
  std::ofstream(dir / "b.toml") << "format = 1\ntitel = \"typo\"\n";
  std::ofstream(dir / "notes.txt") << "not a case\n";
  const auto cases = case_library(dir);
  ASSERT_EQ(cases.size(), 2u);
  EXPECT_EQ(cases[1].path, (dir / "a.toml").string());
  EXPECT_TRUE(case_library(dir / "missing").size() == 1u) << "no folder: the random patient only";
  std::filesystem::remove_all(dir);
}

TEST(TraineeUi, TheDebriefGivesTheScoreTheFiguresAndTheReportsPath) {
  ReportInput in;
  in.metrics.duration_s = 125.0;
  in.metrics.scope_path_length_m = 0.4321;
  in.metrics.max_force_n = 2.71;
  in.metrics.surface_seen_fraction = 0.8767;
  in.metrics.targets = {{"left-ostium", true, 12.0}, {"right-ostium", false, -1.0}};
  in.complications = {{"perforation", 65.0}};
  in.fluid.medium = "saline";
  in.fluid.deficit_m3 = 420e-6;
  ProcedureScore score;
  score.groups[static_cast<std::size_t>(ScoreGroup::safety)] = 40.0;
  score.total = 55.4;
  const auto rows = debrief_rows(in, score, "out/session");
  const auto value = [&](const std::string& label) {
    for (const DebriefRow& r : rows)
      if (r.label == label) return r.value;
    return std::string("(missing)");
  };
  EXPECT_EQ(value("Score: total"), "55 / 100");
  EXPECT_EQ(value(std::string("Score: ") + to_string(ScoreGroup::safety)), "40 / 100");
  EXPECT_EQ(value(std::string("Score: ") + to_string(ScoreGroup::resection)), "(missing)") << "no such group";
  EXPECT_EQ(value("Time"), "02:05");
  EXPECT_EQ(value("Scope path"), "432 mm");
  EXPECT_EQ(value("Max force"), "2.71 N");
  EXPECT_EQ(value("Cavity seen"), "87.7 %");
  EXPECT_EQ(value("Targets seen"), "1 of 2");
  EXPECT_EQ(value("  left-ostium"), "seen at 00:12");
  EXPECT_EQ(value("Complications"), "perforation at 01:05");
  EXPECT_EQ(value("Fluid deficit").rfind("420 mL of saline", 0), 0u) << value("Fluid deficit");
  EXPECT_EQ(value("Report"), "out/session/report.json");
  EXPECT_EQ(value("Cuts"), "(missing)") << "not a resection";
  EXPECT_NE(debrief_rows(in, score, "").back().value.find("not written"), std::string::npos);
}

// The start screen in a real window (Xvfb, xdotool): a run with neither --case nor --seed shows
// the library; Down and Enter start its first case; the session runs to its tick bound, the
// report is written, the debrief shows and Enter ends the program.
TEST(TraineeUi, TheStartScreenStartsTheChosenCaseAndEnterClosesTheDebrief) {
  if (!have_display()) GTEST_SKIP() << "no display";
  if (std::system("command -v xdotool > /dev/null 2>&1") != 0) GTEST_SKIP() << "xdotool not installed";
  const auto dir = std::filesystem::temp_directory_path() / ("hysim_start_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(std::string(HYSIM_SOURCE_DIR) + "/scenarios/cases/normal-cavity.toml", dir / "a.toml",
                             std::filesystem::copy_options::overwrite_existing);
  ::setenv("HYSIM_CASE_DIR", dir.c_str(), 1);
  // Down, Enter on the start screen; then Enter every second until the window is gone (the
  // debrief shows once the ticks ran and the report is written; Enter during the session is unbound).
  const std::string keys =
      "( xdotool search --sync --onlyvisible --name '^hysim' windowfocus --sync && sleep 1 && xdotool key Down && "
      "sleep 0.5 && xdotool key Return && for i in $(seq 60); do sleep 1; xdotool search --name '^hysim' > /dev/null "
      "|| break; xdotool key Return; done ) > /dev/null 2>&1 &";
  ASSERT_EQ(std::system(keys.c_str()), 0);
  RunOptions o;
  o.input = "keyboard";
  o.ticks = 300;
  o.no_history = true;
  o.report = (dir / "report").string();
  std::ostringstream out, err;
  EXPECT_EQ(run_session(o, out, err), 0) << err.str();
  ::unsetenv("HYSIM_CASE_DIR");
  EXPECT_NE(out.str().find("hysim: case " + (dir / "a.toml").string()), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("window closed after 300 ticks"), std::string::npos) << out.str();
  EXPECT_TRUE(std::filesystem::exists(dir / "report" / "report.json"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace hysim::engine
