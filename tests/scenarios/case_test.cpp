#include "scenarios/case.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "scenarios/suggest.hpp"

namespace hysim::scenarios {
namespace {

namespace fs = std::filesystem;
const fs::path kSource = HYSIM_SOURCE_DIR;
const fs::path kCases = kSource / "scenarios" / "cases";
const fs::path kInvalid = kSource / "tests" / "scenarios" / "data" / "invalid";

std::string read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) out.push_back(line);
  return out;
}

const char* kMinimal = "format = 1\ntitle = \"t\"\nbriefing = \"b\"\n[task]\nkind = \"inspect\"\n";

TEST(CaseLibrary, EveryLibraryCaseIsPresentAndValid) {
  for (const char* name :
       {"normal-cavity", "polyp-sessile", "polyp-pedunculated-fundal", "polyp-cornual", "polyps-multiple",
        "polyp-large-cervical", "myoma-figo0-pedunculated", "myoma-figo1", "myoma-figo2", "random", "TEMPLATE"}) {
    const auto path = kCases / (std::string(name) + ".toml");
    ASSERT_TRUE(fs::exists(path)) << path;
    const auto load = load_case_file(path);
    EXPECT_TRUE(load.ok()) << format_all(load.diagnostics);
    ASSERT_TRUE(load.spec);
    EXPECT_EQ(load.spec->text, read(path));
  }
}

TEST(CaseLibrary, CasesSayWhatTheirNamesPromise) {
  const auto spec = [](const char* name) { return *load_case_file(kCases / (std::string(name) + ".toml")).spec; };
  EXPECT_TRUE(spec("normal-cavity").pathologies.empty());
  EXPECT_EQ(spec("normal-cavity").task, TaskKind::inspect);
  EXPECT_EQ(spec("polyp-sessile").pathologies.at(0).base, PolypBase::sessile);
  const auto fundal = spec("polyp-pedunculated-fundal").pathologies.at(0);
  EXPECT_EQ(fundal.base, PolypBase::pedunculated);
  EXPECT_EQ(fundal.regions, std::vector<std::string>{"fundus"});
  EXPECT_EQ(spec("polyp-cornual").pathologies.at(0).regions, (std::vector<std::string>{"left-cornu", "right-cornu"}));
  EXPECT_GE(spec("polyps-multiple").pathologies.at(0).count.min, 2);
  EXPECT_EQ(spec("myoma-figo0-pedunculated").pathologies.at(0).figo_mask, 0b001u);
  EXPECT_EQ(spec("myoma-figo1").pathologies.at(0).figo_mask, 0b010u);
  EXPECT_EQ(spec("myoma-figo2").pathologies.at(0).figo_mask, 0b100u);
  EXPECT_FALSE(spec("random").pathologies.at(0).type.has_value());
  EXPECT_TRUE(spec("random").pathologies.at(0).count.clinical);
}

// Each file in data/invalid/ has a .expected file: every diagnostic, in order, without the file name.
TEST(CaseValidation, EveryInvalidFileGivesExactlyItsExpectedErrors) {
  int files = 0;
  for (const auto& entry : fs::directory_iterator(kInvalid)) {
    if (entry.path().extension() != ".toml") continue;
    ++files;
    auto expected_path = entry.path();
    expected_path.replace_extension(".expected");
    const auto expected = lines(read(expected_path));
    const auto load = load_case_file(entry.path());
    EXPECT_FALSE(load.ok()) << entry.path();
    EXPECT_FALSE(load.spec);
    ASSERT_EQ(load.diagnostics.size(), expected.size()) << entry.path() << "\n" << format_all(load.diagnostics);
    for (std::size_t i = 0; i < expected.size(); ++i) {
      const std::string got = load.diagnostics[i].format();
      const std::string prefix = entry.path().string() + ":";
      ASSERT_EQ(got.substr(0, prefix.size()), prefix);
      EXPECT_EQ(got.substr(prefix.size()), expected[i]) << entry.path();
    }
  }
  EXPECT_GE(files, 8);
}

TEST(CaseValidation, MinimalCaseIsValidAndDefaultsApply) {
  const auto load = parse_case(kMinimal, "min.toml");
  ASSERT_TRUE(load.ok()) << format_all(load.diagnostics);
  EXPECT_EQ(load.spec->time_limit_s, 600.0);
  EXPECT_FALSE(load.spec->seed);
  EXPECT_TRUE(load.spec->organ.empty());
}

// The medium follows the energy when the case names none, the limits follow the medium (the
// AAGL 2013 levels: 1000 mL for electrolyte-free media, 2500 mL for saline; the warning at the
// level for the elderly or with comorbidity), and a lowered stop level warns at three quarters.
TEST(CaseValidation, FluidDefaultsFollowTheEnergyAndTheMedium) {
  const auto fluid_of = [](const std::string& task, const std::string& fluid) {
    const std::string text = "format = 1\ntitle = \"t\"\nbriefing = \"b\"\n[task]\n" + task + "\n" + fluid +
                             "\n[[pathology]]\ntype = \"polyp\"\n";
    auto load = parse_case(text, "f.toml");
    EXPECT_TRUE(load.ok()) << (load.ok() ? "" : load.diagnostics[0].message);
    return load.ok() ? *load.spec : CaseSpec{};
  };
  CaseSpec c = fluid_of("kind = \"resect\"", "");
  EXPECT_EQ(c.energy, Energy::monopolar);
  EXPECT_EQ(c.fluid.medium, Medium::glycine_1_5);
  EXPECT_EQ(c.fluid.mean_arterial_pressure_mmhg, 93.0);
  EXPECT_EQ(c.fluid.warning_ml, 750.0);
  EXPECT_EQ(c.fluid.stop_ml, 1000.0);
  c = fluid_of("kind = \"inspect\"", "");
  EXPECT_EQ(c.energy, Energy::cold);
  EXPECT_EQ(c.fluid.medium, Medium::saline);
  EXPECT_EQ(c.fluid.stop_ml, 2500.0);
  EXPECT_EQ(c.fluid.warning_ml, 1500.0);
  c = fluid_of("kind = \"resect\"\nenergy = \"bipolar\"", "[fluid]\nmean_arterial_pressure_mmhg = 70");
  EXPECT_EQ(c.fluid.medium, Medium::saline);
  EXPECT_EQ(c.fluid.mean_arterial_pressure_mmhg, 70.0);
  c = fluid_of("kind = \"resect\"", "[fluid]\nmedium = \"mannitol-5\"\ndeficit_stop_ml = 600");
  EXPECT_EQ(c.fluid.medium, Medium::mannitol_5);
  EXPECT_EQ(c.fluid.stop_ml, 600.0);
  EXPECT_EQ(c.fluid.warning_ml, 450.0);
  c = fluid_of("kind = \"resect\"\nenergy = \"cold\"", "[fluid]\nmedium = \"sorbitol-3\"");
  EXPECT_EQ(c.fluid.medium, Medium::sorbitol_3);
}

TEST(CaseValidation, SeedsAsIntegerOrString) {
  const auto with_seed = [](const std::string& seed) {
    return parse_case(std::string(kMinimal) + "seed = " + seed + "\n", "s.toml");
  };
  // The seed has to come before [task] to be a root key.
  const auto root = [](const std::string& line) {
    return parse_case("format = 1\n" + line + "\ntitle = \"t\"\nbriefing = \"b\"\n[task]\nkind = \"inspect\"\n",
                      "s.toml");
  };
  EXPECT_FALSE(with_seed("5").ok());  // task.seed is an unknown key
  EXPECT_EQ(*root("seed = 42").spec->seed, 42u);
  EXPECT_EQ(*root("seed = \"0xFFFFFFFFFFFFFFFF\"").spec->seed, 18446744073709551615u);
  EXPECT_FALSE(root("seed = \"0xZZ\"").ok());
  EXPECT_FALSE(root("seed = 1.5").ok());
}

TEST(CaseValidation, WrongFormatVersionIsNamed) {
  const auto load = parse_case("format = 2\ntitle = \"t\"\nbriefing = \"b\"\n[task]\nkind = \"inspect\"\n", "v.toml");
  ASSERT_EQ(load.diagnostics.size(), 1u);
  EXPECT_EQ(load.diagnostics[0].format(), "v.toml:1:10: format: case format 2 is not read by this build (allowed: 1)");
}

TEST(CaseValidation, BinaryGarbageAndEmptyInputAreDiagnosedNotCrashed) {
  const std::string garbage("\x00\xff\xfe\x01[[[\"\n\x7f", 10);
  const auto load = parse_case(garbage, "g.toml");
  ASSERT_FALSE(load.ok());
  EXPECT_EQ(load.diagnostics[0].key_path, "<toml>");
  const auto empty = parse_case("", "e.toml");
  ASSERT_EQ(empty.diagnostics.size(), 4u);  // format, title, briefing, task
  const auto missing = load_case_file(kInvalid / "no-such-file.toml");
  ASSERT_EQ(missing.diagnostics.size(), 1u);
  EXPECT_NE(missing.diagnostics[0].format().find("no-such-file.toml:1:1: <file>: does not exist"), std::string::npos);
}

TEST(CaseValidation, OversizedInputIsRejectedBeforeParsing) {
  const std::string big(kMaxCaseBytes + 1, '#');
  const auto load = parse_case(big, "big.toml");
  ASSERT_EQ(load.diagnostics.size(), 1u);
  EXPECT_EQ(load.diagnostics[0].key_path, "<file>");
}

TEST(CaseValidation, AllErrorsAreReportedAndTheOutputIsCapped) {
  std::string text = kMinimal;
  for (int i = 0; i < 120; ++i) text += "unknown_" + std::to_string(i) + " = 1\n";
  const auto load = parse_case(text, "many.toml");
  EXPECT_EQ(load.diagnostics.size(), 120u);
  const auto out = lines(format_all(load.diagnostics));
  ASSERT_EQ(out.size(), kMaxDiagnosticsPerFile + 1);
  EXPECT_EQ(out.back(), "many.toml: 70 more errors not shown");
}

TEST(CaseValidation, ResectNeedsAPathology) {
  const auto load = parse_case("format = 1\ntitle = \"t\"\nbriefing = \"b\"\n[task]\nkind = \"resect\"\n", "r.toml");
  ASSERT_EQ(load.diagnostics.size(), 1u);
  EXPECT_NE(load.diagnostics[0].message.find("needs something to resect"), std::string::npos);
}

TEST(CaseValidation, PolypLongerThanCavityAndCanalIsRejected) {
  const auto load =
      parse_case(std::string(kMinimal) +
                     "[organ]\ncavity_length_mm = 30\ncervical_canal_length_mm = 20\n"
                     "[[pathology]]\ntype = \"polyp\"\nlength_mm = 55\nwidth_mm = 5\nbase = \"pedunculated\"\n",
                 "long.toml");
  ASSERT_EQ(load.diagnostics.size(), 1u) << format_all(load.diagnostics);
  EXPECT_NE(load.diagnostics[0].message.find("can reach 55 mm into the cavity"), std::string::npos);
}

TEST(CaseValidation, TooManyPathologiesInAll) {
  std::string text = kMinimal;
  for (int i = 0; i < 4; ++i)
    text += "[[pathology]]\ntype = \"polyp\"\ncount = 3\nlength_mm = 3\nwidth_mm = 1\nbase = \"pedunculated\"\n";
  const auto load = parse_case(text, "n.toml");
  ASSERT_FALSE(load.ok());
  EXPECT_EQ(load.diagnostics.back().message, "up to 12 pathologies");
}

TEST(Suggest, EditDistanceAndDidYouMean) {
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(edit_distance("ab", "ba"), 1u);  // a transposition
  EXPECT_EQ(edit_distance("Fundus", "fundus"), 0u);
  const std::string_view keys[] = {"diameter_mm", "figo", "location"};
  EXPECT_EQ(did_you_mean("diamter_mm", keys).value_or(""), "diameter_mm");
  EXPECT_EQ(did_you_mean("FIGO", keys).value_or(""), "figo");
  EXPECT_FALSE(did_you_mean("colour", keys));
}

TEST(CaseTemplate, DocumentsEveryKey) {
  const std::string text = read(kCases / "TEMPLATE.toml");
  for (const char* key : {"format",
                          "title",
                          "briefing",
                          "seed",
                          "[task]",
                          "kind",
                          "time_limit_s",
                          "[organ]",
                          "cavity_length_mm",
                          "fundal_width_mm",
                          "cornual_depth_mm",
                          "ap_depth_mm",
                          "cervical_canal_length_mm",
                          "cervical_canal_diameter_mm",
                          "wall_thickness_mm",
                          "version_angle_deg",
                          "[[pathology]]",
                          "type",
                          "count",
                          "location",
                          "length_mm",
                          "width_mm",
                          "widths_mm",
                          "base",
                          "split_tip",
                          "diameter_mm",
                          "figo",
                          "intramural_fraction",
                          "stalk_width_mm",
                          "stalk_length_mm",
                          "perturbation"})
    EXPECT_NE(text.find(std::string(key) + (key[0] == '[' ? "" : " =")), std::string::npos) << key;
}

}  // namespace
}  // namespace hysim::scenarios
