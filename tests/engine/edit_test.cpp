// `hysim edit`, the physician's editor (docs/editor.md): --set applies a change as a control would,
// the saved case validates and rebuilds the very mesh the editor built (through `hysim edit
// --case` and through a session's own scene setup), bad keys and values and unbuildable changes
// are exit 2 with nothing written, and the screenshot is the endoscope view.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "engine/edit_case.hpp"
#include "engine/scene_setup.hpp"
#include "render/image.hpp"
#include "scenarios/case.hpp"
#include "support/run_hysim.hpp"

namespace hysim::engine {
namespace {

namespace fs = std::filesystem;
using testing::read_file;
using testing::run_hysim;

fs::path temp_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("hysim_edit_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

bool have_display() {
  const char* d = std::getenv("DISPLAY");
  return d && *d;
}

// Every file in `dir` but the runner's own output captures.
std::vector<std::string> files_in(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  return out;
}

TEST(EditCase, SetAppliesNumbersChoicesLocationsAndSeedAsAControlWould) {
  EditCase c = default_edit_case();
  ASSERT_EQ(c.pathologies.size(), 1u);
  ASSERT_TRUE(set_field(c, "pathology.1.diameter_mm", "11.5"));
  EXPECT_EQ(c.pathologies[0].diameter_mm, 11.5);
  ASSERT_TRUE(set_field(c, "pathology.1.location", "posterior"));
  EXPECT_EQ(c.pathologies[0].region, "posterior");
  ASSERT_TRUE(set_field(c, "seed", "0x10"));
  EXPECT_EQ(c.seed, 16u);
  ASSERT_TRUE(set_field(c, "session.seed", "7"));
  EXPECT_EQ(c.seed, 7u);
  ASSERT_TRUE(set_field(c, "organ.ap_depth_mm", "12"));
  EXPECT_EQ(c.organ.at("ap_depth"), 12.0);
  // FIGO 0 drops the fraction and grows a stalk; FIGO 2 moves the fraction into its band.
  ASSERT_TRUE(set_field(c, "pathology.1.figo", "0"));
  EXPECT_EQ(c.pathologies[0].intramural_fraction, 0.0);
  EXPECT_GT(c.pathologies[0].stalk_width_mm, 0.0);
  EXPECT_LT(c.pathologies[0].stalk_width_mm, c.pathologies[0].diameter_mm);
  ASSERT_TRUE(set_field(c, "pathology.1.figo", "2"));
  EXPECT_GE(c.pathologies[0].intramural_fraction, 0.5);
  EXPECT_EQ(c.pathologies[0].stalk_width_mm, 0.0);
  // A type change fills the new shape's sizes; its keys are then the polyp's.
  ASSERT_TRUE(set_field(c, "pathology.1.type", "polyp"));
  EXPECT_EQ(c.pathologies[0].type, scenarios::PathologyType::polyp);
  EXPECT_GT(c.pathologies[0].length_mm, 0.0);
  ASSERT_TRUE(set_field(c, "pathology.1.widths_mm", "6,4"));
  EXPECT_EQ(c.pathologies[0].width1_mm, 6.0);
  EXPECT_EQ(c.pathologies[0].width2_mm, 4.0);
  ASSERT_TRUE(set_field(c, "pathology.1.base", "pedunculated"));
  EXPECT_GT(c.pathologies[0].stalk_length_mm, 0.0);
  EXPECT_EQ(field_value(c, "pathology.1.base"), "pedunculated");
  // Energy and medium: an energy the medium cannot carry switches it, with the guideline's limits.
  ASSERT_TRUE(set_field(c, "task.energy", "monopolar"));
  EXPECT_EQ(c.fluid.medium, scenarios::Medium::glycine_1_5);
  EXPECT_EQ(c.fluid.stop_ml, 1000.0);
  // Add a second pathology, then remove it.
  ASSERT_TRUE(set_field(c, "pathology.2.type", "myoma"));
  ASSERT_EQ(c.pathologies.size(), 2u);
  ASSERT_TRUE(set_field(c, "pathology.2.type", "none"));
  EXPECT_EQ(c.pathologies.size(), 1u);
  // Every field the editor lists reads back and takes its own value again.
  for (const auto& f : edit_fields(c)) {
    const auto v = field_value(c, f.key);
    ASSERT_TRUE(v) << f.key;
    if (f.key.find(".type") == std::string::npos) {
      EXPECT_TRUE(set_field(c, f.key, *v)) << f.key << "=" << *v;
    }
  }
}

TEST(EditCase, BadKeysAndValuesNameTheKey) {
  EditCase c = default_edit_case();
  auto s = set_field(c, "pathology.1.diametr_mm", "25");
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("did you mean 'pathology.1.diameter_mm'?"), std::string::npos) << s.error().message;
  s = set_field(c, "pathology.1.length_mm", "10");  // a myoma has no length
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("myoma"), std::string::npos) << s.error().message;
  s = set_field(c, "pathology.1.diameter_mm", "1e");
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("'1e' is not a number (allowed: 2 to 100 mm)"), std::string::npos)
      << s.error().message;
  s = set_field(c, "task.energy", "bipolr");
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("did you mean \"bipolar\"?"), std::string::npos) << s.error().message;
  EXPECT_EQ(edit_key_of("pathology[0].widths_mm[1]"), "pathology.1.widths_mm");
  EXPECT_EQ(edit_key_of("organ.ap_depth_mm"), "organ.ap_depth_mm");
  EXPECT_EQ(edit_key_of("pathology[1].perturbation[0].amplitude"), "pathology.2.perturbation.1.amplitude");
  s = set_field(c, "pathology.1.perturbation", "0.1;0.2");
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("not a list of octaves"), std::string::npos) << s.error().message;
  // An octave out of the designer's range is validation's located diagnostic.
  ASSERT_TRUE(set_field(c, "pathology.1.perturbation.1.amplitude", "0.3"));
  const EditBuild b = build_edit(c, "x.toml");
  ASSERT_FALSE(b.ok());
  ASSERT_FALSE(b.diagnostics.empty());
  EXPECT_EQ(b.error_key, "pathology.1.perturbation.1.amplitude") << b.error->message;
  EXPECT_NE(b.error->message.find("x.toml:"), std::string::npos) << b.error->message;
}

// The saved case is a valid case file whose session scene is the editor's scene, to the bit.
TEST(EditCase, TheSavedTextIsAValidCaseAndASessionBuildsTheSameMesh) {
  EditCase c = default_edit_case();
  ASSERT_TRUE(set_field(c, "pathology.1.diameter_mm", "11"));
  ASSERT_TRUE(set_field(c, "seed", "5"));
  ASSERT_TRUE(set_field(c, "task.on_perforation", "continue"));
  EXPECT_FALSE(set_field(c, "task.on_perforation", "pause"));
  // The surface perturbation, octave by octave (the type's default octaves until one is set).
  EXPECT_EQ(field_value(c, "pathology.1.perturbation"), "default");
  ASSERT_TRUE(set_field(c, "pathology.1.perturbation.1.amplitude", "0.08"));
  ASSERT_TRUE(set_field(c, "pathology.1.perturbation.2.length", "0.12"));
  EXPECT_EQ(field_value(c, "pathology.1.perturbation"), "0.08:0.25,0.015:0.12");
  const EditBuild b = build_edit(c, "edited.toml");
  ASSERT_TRUE(b.ok()) << b.error->message;
  EXPECT_NE(b.text.find("# Sphere diameter"), std::string::npos) << "the template's comments";
  EXPECT_NE(b.text.find("perturbation = [{ amplitude = 0.08, length = 0.25 }, { amplitude = 0.015, length = 0.12 }]"),
            std::string::npos)
      << b.text;
  const scenarios::CaseLoad load = scenarios::parse_case(b.text, "edited.toml");
  ASSERT_TRUE(load.ok()) << scenarios::format_all(load.diagnostics);
  ASSERT_TRUE(load.spec->seed);
  EXPECT_EQ(*load.spec->seed, 5u);
  EXPECT_EQ(load.spec->on_perforation, scenarios::OnPerforation::continue_procedure) << "saved and read back";
  const DrawnScene drawn = draw_session_scene(*load.spec, *load.spec->seed, SimulationOptions{});
  ASSERT_TRUE(drawn.setup.scene) << drawn.setup.error->message;
  EXPECT_EQ(drawn.redraws, 0);
  const auto& mesh = drawn.setup.scene->mesh;
  ASSERT_EQ(mesh.vertex_count(), b.scene->mesh.vertex_count());
  EXPECT_TRUE(mesh.vertices_m == b.scene->mesh.vertices_m);
  EXPECT_TRUE(mesh.triangles == b.scene->mesh.triangles);
  // Loading the saved case back into the editor gives the same document.
  const EditCase again = edit_case_from(*load.spec, drawn.session);
  EXPECT_EQ(case_text(again), b.text);
}

TEST(Edit, RoundTripSaveValidateRebuildGivesTheSameMeshBytes) {
  const fs::path dir = temp_dir("round");
  auto r = run_hysim(
      {"edit", "--headless", "--set", "pathology.1.diameter_mm=11", "--set", "pathology.1.intramural_fraction=0.35",
       "--set", "session.seed=7", "--save", "case.toml", "--export", "edited.ply"},
      dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("designer"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("fusion"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(dir / "edited.labels.json"));
  r = run_hysim({"validate", "case.toml"}, dir);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  r = run_hysim({"edit", "--headless", "--case", "case.toml", "--export", "rebuilt.ply"}, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string a = read_file(dir / "edited.ply"), b = read_file(dir / "rebuilt.ply");
  ASSERT_FALSE(a.empty());
  EXPECT_TRUE(a == b) << "the saved case rebuilds other mesh bytes";
  EXPECT_EQ(read_file(dir / "edited.labels.json"), read_file(dir / "rebuilt.labels.json"));
  fs::remove_all(dir);
}

TEST(Edit, AChoiceAndATypeChangeFromACaseFileAreBuilt) {
  const fs::path dir = temp_dir("choice");
  const auto r = run_hysim(
      {"edit", "--headless", "--case", std::string(HYSIM_SOURCE_DIR) + "/scenarios/cases/polyp-sessile.toml", "--seed",
       "3", "--set", "pathology.1.base=pedunculated", "--set", "pathology.1.location=fundus", "--save", "p.toml"},
      dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string text = read_file(dir / "p.toml");
  EXPECT_NE(text.find("base = \"pedunculated\""), std::string::npos) << text;
  EXPECT_NE(text.find("location = \"fundus\""), std::string::npos) << text;
  EXPECT_NE(text.find("stalk_width_mm = "), std::string::npos) << text;
  fs::remove_all(dir);
}

TEST(Edit, ABadKeySuggestsTheNearestAndWritesNothing) {
  const fs::path dir = temp_dir("badkey");
  const auto r = run_hysim({"edit", "--headless", "--set", "pathology.1.diametr_mm=25", "--save", "x.toml"}, dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("did you mean 'pathology.1.diameter_mm'?"), std::string::npos) << r.err;
  EXPECT_TRUE(files_in(dir).empty());
  fs::remove_all(dir);
}

TEST(Edit, AnOutOfRangeValueIsTheLocatedDiagnosticOfValidate) {
  const fs::path dir = temp_dir("range");
  const auto r = run_hysim(
      {"edit", "--headless", "--set", "pathology.1.diameter_mm=250", "--save", "x.toml", "--export", "x.ply"}, dir);
  EXPECT_EQ(r.exit_code, 2);
  // FILE:LINE:COL: key: what (allowed: ...), as `hysim validate x.toml` would print it.
  EXPECT_NE(r.err.find("--set pathology.1.diameter_mm=250: x.toml:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(": pathology[0].diameter_mm: 250 mm is out of range (allowed: 2 to 100 mm)"), std::string::npos)
      << r.err;
  EXPECT_TRUE(files_in(dir).empty());
  fs::remove_all(dir);
}

TEST(Edit, AChangeThatCannotBeBuiltSaysWhyAndWritesNothing) {
  const fs::path dir = temp_dir("unbuildable");
  // A 20 mm myoma at the isthmus needs room that would move the external os.
  const auto r = run_hysim({"edit", "--headless", "--set", "pathology.1.location=isthmus", "--set",
                            "pathology.1.diameter_mm=20", "--save", "x.toml", "--export", "x.ply"},
                           dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("cannot be built"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_TRUE(files_in(dir).empty());
  fs::remove_all(dir);
}

TEST(Edit, ScreenshotIsTheEndoscopeViewAtTheSizeAsked) {
  if (!have_display()) GTEST_SKIP() << "no display";
  const fs::path dir = temp_dir("shot");
  const auto r =
      run_hysim({"edit", "--headless", "--screenshot", "view.png", "--width", "320", "--height", "240"}, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto image = render::load_png((dir / "view.png").string());
  ASSERT_TRUE(image) << image.error().message;
  EXPECT_EQ(image->width, 320);
  EXPECT_EQ(image->height, 240);
  std::size_t lit = 0;
  for (std::size_t i = 0; i < image->rgb.size(); i += 3)
    lit += (image->rgb[i] > 20 || image->rgb[i + 1] > 20 || image->rgb[i + 2] > 20) ? 1 : 0;
  EXPECT_GT(lit, image->rgb.size() / 3 / 10) << "at least a tenth of the pixels lit";
  fs::remove_all(dir);
}

// The window opens, builds and draws the scene off its UI thread, and closes on Escape (real key
// events through xdotool). Needs a display (xvfb-run) and xdotool, else skipped.
TEST(Edit, TheWindowOpensDrawsAndClosesOnEscape) {
  if (!have_display()) GTEST_SKIP() << "no display";
  if (std::system("command -v xdotool > /dev/null 2>&1") != 0) GTEST_SKIP() << "xdotool not installed";
  const fs::path dir = temp_dir("window");
  const std::string name = "window_" + std::to_string(::getpid()) + ".toml";
  // timeout: a window that never closes still ends, and the test with it.
  const std::string cmd = "cd " + testing::shell_quote(dir.string()) + " && (timeout 300 " +
                          testing::shell_quote(std::string(HYSIM_BINARY_DIR) + "/engine/hysim") + " edit --save " +
                          name + " > out.txt 2> err.txt < /dev/null; echo $? > rc.txt) &";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  // The first build finishes on the worker while the window draws (bounded wait).
  bool built = false;
  for (int i = 0; i < 1200 && !built; ++i) {
    built = read_file(dir / "out.txt").find("regenerated in") != std::string::npos;
    if (!built) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  EXPECT_TRUE(built) << read_file(dir / "err.txt");
  const std::string focus = "timeout 60 xdotool search --sync --name '" + name + "' windowfocus --sync key Escape";
  EXPECT_EQ(std::system(focus.c_str()), 0);
  bool ended = false;
  for (int i = 0; i < 600 && !ended; ++i) {
    ended = !read_file(dir / "rc.txt").empty();
    if (!ended) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_TRUE(ended) << "the window did not close on Escape";
  EXPECT_EQ(read_file(dir / "rc.txt"), "0\n") << read_file(dir / "err.txt");
  const std::string out = read_file(dir / "out.txt");
  const auto at = out.find("window closed after ");
  ASSERT_NE(at, std::string::npos) << out;
  EXPECT_GT(std::stoull(out.substr(at + 20)), 0u) << out;
  EXPECT_FALSE(fs::exists(dir / name)) << "nothing saved without the Save button";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace hysim::engine
