#include "engine/report.hpp"

#include "base/json.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace hysim::engine {
namespace {

ReportInput sample() {
  ReportInput in;
  in.case_name = "polyp-sessile.toml";
  in.briefing = "Inspect the cavity <carefully> & find the polyp.";
  in.seed = 42;
  MetricsRecorder rec({.tick_s = 0.001}, {"left-ostium", "right-ostium"});
  for (int i = 0; i < 3000; ++i)
    rec.observe({.scope_tip_m = {0.0, 0.0, i * 1e-5}, .contact_force_n = i > 2000 ? 3.0 : 0.0, .wall_contact = true});
  rec.target_in_view(0);
  rec.set_surface_seen_fraction(0.4);
  in.metrics = rec.metrics();
  in.trace = rec.trace();
  for (int i = 0; i < 100; ++i) {
    in.surface_centroids_m.emplace_back(0.01 * std::cos(i * 0.3), 0.01 * std::sin(i * 0.3), i * 3e-4);
    in.surface_seen.push_back(static_cast<std::uint8_t>(i % 2));
  }
  return in;
}

TEST(Report, JsonCarriesEveryMetricInUserUnits) {
  const std::string json = report_json(sample());
  // 30 mm straight at 10 mm/s, low-passed (the end lags 0.5 mm) and counted in chords of at least
  // 0.5 mm (the dead band): 29 to 30 mm.
  EXPECT_NEAR(base::Json::parse(json)["metrics"]["scope_path_length_mm"].get<double>(), 29.5, 0.5) << json;
  EXPECT_NE(json.find("\"perforation_risk_contacts\":1"), std::string::npos);
  EXPECT_NE(json.find("\"surface_seen_fraction\":0.4"), std::string::npos);
  EXPECT_NE(json.find("{\"name\":\"right-ostium\",\"seen\":false,\"first_seen_s\":null}"), std::string::npos);
}

TEST(Report, JsonCarriesTheFluidInMillilitresAndMmHg) {
  ReportInput in = sample();
  in.fluid.medium = "sorbitol-3";
  in.fluid.deficit_m3 = 812.5e-6;
  in.fluid.absorbed_m3 = 800e-6;
  in.fluid.warning_m3 = 750e-6;
  in.fluid.stop_m3 = 1000e-6;
  in.fluid.warning_t_s = 600.0;
  in.fluid.mean_arterial_pressure_pa = 90.0 * 133.322387415;
  const std::string json = report_json(in);
  for (const char* key :
       {"\"fluid\":{\"medium\":\"sorbitol-3\"", "\"deficit_ml\":812.5", "\"absorbed_ml\":800.0", "\"warning_ml\":750.0",
        "\"stop_ml\":1000.0", "\"warning_t_s\":600.0", "\"stop_t_s\":null", "\"mean_arterial_pressure_mmhg\":90.0"})
    EXPECT_NE(json.find(key), std::string::npos) << key << "\n" << json;
}

TEST(Report, HtmlIsSelfContainedAndEscaped) {
  const std::string html = report_html(sample());
  EXPECT_NE(html.find("<svg"), std::string::npos);
  EXPECT_EQ(html.find("<script src"), std::string::npos);
  EXPECT_EQ(html.find("http://cdn"), std::string::npos);
  EXPECT_NE(html.find("&lt;carefully&gt; &amp; find"), std::string::npos);
  EXPECT_EQ(html.find("<carefully>"), std::string::npos);
  EXPECT_GE(std::count(html.begin(), html.end(), '<'), 100);
}

TEST(Report, WritesBothFilesAndNamesBadPath) {
  const auto dir = std::filesystem::temp_directory_path() / "hysim_report_test";
  std::filesystem::remove_all(dir);
  ASSERT_TRUE(write_report(dir, sample()));
  EXPECT_TRUE(std::filesystem::exists(dir / "report.json"));
  EXPECT_TRUE(std::filesystem::exists(dir / "report.html"));
  EXPECT_FALSE(std::filesystem::exists(dir / "report.json.tmp"));
  const auto bad = write_report("/proc/hysim/nope", sample());
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("/proc/hysim/nope"), std::string::npos);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace hysim::engine
