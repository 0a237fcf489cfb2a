// The procedure score against known answers: the linear term law, the group and total means, a
// perfect resection scoring 100 in every group, every term traced to the report.json field it
// names (the value there is the value scored), and the demonstration on a library case outscoring
// the careless script (tests/engine/data/careless-resection.script) in every group, run through
// the built `hysim` as a user would.
#include "engine/score.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "base/json.hpp"
#include "engine/support/run_hysim.hpp"

namespace hysim::engine {
namespace {

namespace fs = std::filesystem;

TEST(Score, ATermIsLinearBetweenItsAnchorsAndClamped) {
  EXPECT_DOUBLE_EQ(term_points(10.0, 10.0, 30.0), 100.0);
  EXPECT_DOUBLE_EQ(term_points(20.0, 10.0, 30.0), 50.0);
  EXPECT_DOUBLE_EQ(term_points(35.0, 10.0, 30.0), 0.0);
  EXPECT_DOUBLE_EQ(term_points(5.0, 10.0, 30.0), 100.0);
  // Higher is better when good > bad.
  EXPECT_DOUBLE_EQ(term_points(0.65, 0.8, 0.2), 75.0);
  EXPECT_DOUBLE_EQ(term_points(NAN, 0.0, 1.0), 0.0);
}

// A resection done as well as the anchors allow: every term at its good anchor.
ReportInput perfect_resection() {
  ReportInput in;
  in.metrics.duration_s = 60.0;
  in.metrics.scope_path_length_m = 0.2;
  in.metrics.max_force_n = 0.5;
  in.metrics.surface_seen_fraction = 0.9;
  in.metrics.targets = {{"left-ostium", true, 3.0}, {"polyp 1", true, 5.0}};
  ResectionReport r;
  r.pathologies = {{.name = "polyp 1", .volume_m3 = 0.1e-6, .removed_fraction = 0.97, .target_fraction = 0.95}};
  in.resection = r;
  in.fluid.warning_m3 = 750e-6;
  in.fluid.stop_m3 = 1000e-6;
  in.bleeding = BleedingReport{};
  return in;
}

TEST(Score, APerfectResectionScoresFullMarksInEveryGroup) {
  const ProcedureScore s = score_session(perfect_resection());
  for (std::size_t g = 0; g < kScoreGroupCount; ++g) {
    ASSERT_TRUE(s.groups[g].has_value()) << to_string(static_cast<ScoreGroup>(g));
    EXPECT_DOUBLE_EQ(*s.groups[g], 100.0) << to_string(static_cast<ScoreGroup>(g));
  }
  EXPECT_DOUBLE_EQ(s.total, 100.0);
}

TEST(Score, GroupsAreWeightedMeansOfTheirTermsAndTheTotalTheirMean) {
  ReportInput in = perfect_resection();
  in.resection->perforations = 1;  // safety: the perforation term (weight 2) at 0
  in.bleeding->clouded_s = 60.0;   // visualisation: clouded all along (weight 2) at 0
  const ProcedureScore s = score_session(in);
  double safety_weight = 0, safety_sum = 0, vis_weight = 0, vis_sum = 0;
  for (const ScoreTerm& t : s.terms) {
    if (t.group == ScoreGroup::safety) safety_weight += t.weight, safety_sum += t.weight * t.points;
    if (t.group == ScoreGroup::visualisation) vis_weight += t.weight, vis_sum += t.weight * t.points;
  }
  EXPECT_DOUBLE_EQ(*s.group(ScoreGroup::safety), safety_sum / safety_weight);
  EXPECT_DOUBLE_EQ(*s.group(ScoreGroup::safety), 100.0 * (safety_weight - 2.0) / safety_weight);
  EXPECT_DOUBLE_EQ(*s.group(ScoreGroup::visualisation), 100.0 * (vis_weight - 2.0) / vis_weight);
  EXPECT_DOUBLE_EQ(s.total, (100.0 + 100.0 + *s.group(ScoreGroup::safety) + *s.group(ScoreGroup::visualisation)) / 4);
}

TEST(Score, AnInspectionHasNoResectionGroup) {
  ReportInput in = perfect_resection();
  in.resection.reset();
  in.bleeding.reset();
  const ProcedureScore s = score_session(in);
  EXPECT_FALSE(s.group(ScoreGroup::resection).has_value());
  EXPECT_DOUBLE_EQ(s.total, 100.0);
}

TEST(Score, TheResectionGroupFallsWithWhatIsLeftAndWhatIsTakenWrongly) {
  ReportInput in = perfect_resection();
  in.resection->pathologies[0].removed_fraction = 0.95 * 0.75;  // three quarters of the target: 50 points
  const double half = *score_session(in).group(ScoreGroup::resection);
  in.resection->healthy_removed_m3 = 1e-6;  // a millilitre of healthy wall: 0 points
  in.resection->chips_left = 12;
  const double worse = *score_session(in).group(ScoreGroup::resection);
  EXPECT_LT(half, 100.0);
  EXPECT_LT(worse, half);
}

// Reads the report.json field a term names ("a.b", or "a.b" on an array of objects: not used).
const base::Json* field(const base::Json& doc, const std::string& path) {
  const base::Json* at = &doc;
  std::stringstream parts(path);
  std::string key;
  while (std::getline(parts, key, '.')) {
    if (!at->is_object() || !at->contains(key)) return nullptr;
    at = &(*at)[key];
  }
  return at;
}

TEST(Score, EveryTermIsTracedToTheReportFieldItNames) {
  ReportInput in = perfect_resection();
  in.metrics.duration_s = 250.0;
  in.metrics.camera_misalignment_rad = 0.3;
  in.resection->healthy_removed_m3 = 120e-9;
  in.bleeding->clouded_s = 20.0;
  in.fluid.deficit_m3 = 400e-6;
  const base::Json doc = base::Json::parse(report_json(in));
  ASSERT_TRUE(doc.contains("score"));
  const base::Json& score = doc["score"];
  for (const char* g : {"economy", "resection", "safety", "visualisation", "total"})
    EXPECT_TRUE(score[g].is_number()) << g;
  ASSERT_FALSE(score["terms"].empty());
  for (const base::Json& t : score["terms"]) {
    const std::string metric = t["metric"];
    const base::Json* raw = field(doc, metric);
    ASSERT_NE(raw, nullptr) << metric << " is not in report.json";
    EXPECT_NEAR(raw->get<double>(), t["value"].get<double>(), 1e-9 * std::max(1.0, std::abs(raw->get<double>())))
        << metric;
    EXPECT_NEAR(t["points"].get<double>(), term_points(t["value"], t["good"], t["bad"]), 1e-9) << metric;
  }
}

// --reference on a case the demonstration cannot resect says so and gives none; without the flag
// score.reference is null (the demonstration against a session: ScoreMeaning below).
TEST(ScoreReference, AnInspectionHasNoReferenceAndSaysSo) {
  const fs::path dir = fs::temp_directory_path() / ("hysim-reference-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string normal = (fs::path(HYSIM_SOURCE_DIR) / "scenarios/cases/normal-cavity.toml").string();
  const testing::RunResult with = testing::run_hysim({"run", "--case", normal, "--seed", "2", "--headless", "--ticks",
                                                      "300", "--report", (dir / "p").string(), "--reference"},
                                                     dir);
  ASSERT_EQ(with.exit_code, 0) << with.err;
  EXPECT_NE(with.out.find("hysim: no reference score: the demonstration resects"), std::string::npos) << with.out;
  EXPECT_TRUE(base::Json::parse(testing::read_file(dir / "p" / "report.json"))["score"]["reference"].is_null());
  const testing::RunResult without = testing::run_hysim(
      {"run", "--case", normal, "--seed", "2", "--headless", "--ticks", "300", "--report", (dir / "q").string()}, dir);
  ASSERT_EQ(without.exit_code, 0) << without.err;
  EXPECT_TRUE(base::Json::parse(testing::read_file(dir / "q" / "report.json"))["score"]["reference"].is_null());
  fs::remove_all(dir);
}

// The careless script (tests/engine/data/careless-resection.script) on a resect case of the
// library, through the built hysim with --reference: the demonstration on the same patient is
// scored beside it (report.json score.reference, the end line), and outscores it in every group.
// One case by default (the dev build is slow); HYSIM_SCORE_ALL=1 runs every resect case of the
// library (docs/score.md has the table).
TEST(ScoreMeaning, TheDemonstrationOutscoresTheCarelessSessionInEveryGroup) {
  std::vector<std::string> cases = {"resect-polyp-pedunculated.toml"};
  if (const char* all = std::getenv("HYSIM_SCORE_ALL"); all && std::string(all) == "1")
    cases = {"resect-polyp-sessile.toml", "resect-polyp-pedunculated.toml", "resect-myoma-figo0.toml",
             "resect-myoma-figo1.toml", "resect-myoma-figo2.toml"};
  const fs::path dir = fs::temp_directory_path() / ("hysim-score-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path script = fs::path(HYSIM_SOURCE_DIR) / "tests/engine/data/careless-resection.script";
  for (const std::string& c : cases) {
    const fs::path case_file = fs::path(HYSIM_SOURCE_DIR) / "scenarios/cases" / c;
    const fs::path report = dir / c;
    const testing::RunResult r =
        testing::run_hysim({"run", "--case", case_file.string(), "--seed", "1", "--headless", "--input",
                            "mock:" + script.string(), "--ticks", "45000", "--report", report.string(), "--reference"},
                           dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("(the demonstration on this patient: economy "), std::string::npos) << r.out;
    const base::Json careless = base::Json::parse(testing::read_file(report / "report.json"))["score"];
    const base::Json& demo = careless["reference"];
    ASSERT_TRUE(demo.is_object()) << careless.dump();
    EXPECT_GT(demo["duration_s"].get<double>(), 0.0);
    for (const char* g : {"economy", "resection", "safety", "visualisation", "total"})
      EXPECT_GT(demo[g].get<double>(), careless[g].get<double>())
          << c << ": " << g << ": demonstration " << demo[g] << ", careless " << careless[g];
    std::printf("%s: demonstration %s\n%s: careless      %s\n", c.c_str(), base::json_text(demo).c_str(), c.c_str(),
                base::json_text(careless).substr(0, 160).c_str());
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace hysim::engine
