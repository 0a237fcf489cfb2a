// `hysim edit`: the physician's pathology editor (seed paper, section 5; docs/editor.md). Loads a
// case (or the built-in one), applies `--set KEY=VALUE` changes as the window's controls do,
// validates and rebuilds the fused scene through the session's own path, and saves the case,
// exports the scene mesh and renders the endoscope view; in a window without --headless.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "base/number.hpp"
#include "base/output_files.hpp"
#include "engine/commands.hpp"
#include "engine/edit_case.hpp"
#include "engine/edit_view.hpp"
#include "engine/edit_window.hpp"
#include "engine/scene_files.hpp"
#include "engine/scene_setup.hpp"
#include "scenarios/case.hpp"
#include "scenarios/resolve.hpp"

namespace hysim::engine {
namespace {

struct EditFlags {
  std::string case_file, seed, save, screenshot, exported;
  std::vector<std::string> sets;
  bool headless = false;
  int width = 0, height = 0;  // [px] 0: 640 x 480 for the screenshot, 800 x 640 for the window
};

int bad_input(const std::string& message) {
  std::cerr << "hysim edit: " << message << "\n";
  return kBadInput;
}

// The case to start from: the file's draw with the seed (redrawn as sessions redraw an impossible
// draw), or the built-in case.
Expected<EditCase> load_document(const EditFlags& f) {
  std::optional<std::uint64_t> seed;
  if (!f.seed.empty()) {
    const auto s = base::parse_unsigned(f.seed, 0, UINT64_MAX, base::Hex::allowed);
    if (!s) return fail(base::number_message("--seed", f.seed, s.problem, "0 to 18446744073709551615, or 0x hex"));
    seed = s.value;
  }
  if (f.case_file.empty()) {
    EditCase c = default_edit_case();
    if (seed) c.seed = *seed;
    return c;
  }
  const scenarios::CaseLoad load = scenarios::load_case_file(f.case_file);
  if (!load.ok()) {
    std::string text = scenarios::format_all(load.diagnostics);
    while (!text.empty() && text.back() == '\n') text.pop_back();
    return fail(text);
  }
  const std::uint64_t first = scenarios::choose_seed(*load.spec, seed);
  std::string first_error;
  for (int attempt = 0; attempt < kDrawAttempts; ++attempt) {
    const std::uint64_t s = attempt == 0 ? first : base::derive_seed(first, "redraw/" + std::to_string(attempt));
    auto session = scenarios::resolve(*load.spec, s);
    if (!session) {
      if (first_error.empty()) first_error = session.error().message;
      continue;
    }
    EditCase c = edit_case_from(*load.spec, *session);
    const EditBuild b = build_edit(c, f.case_file);
    if (b.ok()) return c;
    if (first_error.empty()) first_error = b.error->message;
    if (b.error->kind == ErrorKind::internal) return *b.error;
  }
  return fail(ErrorKind::does_not_fit,
              f.case_file + ": no draw of seed " + std::to_string(first) + " can be built: " + first_error);
}

// The --set that a validation error belongs to ("--set K=V: "), or nothing.
std::string blame(const std::vector<std::string>& sets, const std::string& key) {
  for (auto it = sets.rbegin(); it != sets.rend() && !key.empty(); ++it) {
    std::string k = it->substr(0, it->find('='));
    if (k == "session.seed") k = "seed";
    // The key itself, a part of it (widths_mm[1]), or the whole it is part of (an octave's sum).
    const auto within = [](const std::string& part, const std::string& whole) {
      return part.rfind(whole, 0) == 0 && part.size() > whole.size() && part[whole.size()] == '.';
    };
    if (k == key || within(key, k) || within(k, key)) return "--set " + *it + ": ";
  }
  return {};
}

int run_edit(const EditFlags& f) {
  // Every output is checked before any work.
  std::vector<std::filesystem::path> inputs;
  if (!f.case_file.empty()) inputs.emplace_back(f.case_file);
  if (!f.save.empty())
    if (const auto problem = base::output_problem(f.save, inputs))
      return bad_input("--save '" + f.save + "' " + *problem);
  if (!f.exported.empty())
    if (const auto problem = scene_output_problem("--export", f.exported, inputs)) return bad_input(*problem);
  if (!f.screenshot.empty())
    if (const auto problem = base::output_problem(f.screenshot, inputs))
      return bad_input("--screenshot '" + f.screenshot + "' " + *problem);

  auto document = load_document(f);
  if (!document) {
    std::cerr << "hysim edit: " << document.error().message << "\n";
    return exit_code(document.error().kind);
  }
  EditCase c = std::move(*document);
  for (const std::string& set : f.sets) {
    const auto eq = set.find('=');
    if (eq == std::string::npos || eq == 0)
      return bad_input("--set '" + set + "': expected KEY=VALUE (e.g. pathology.1.diameter_mm=25)");
    if (const Status s = set_field(c, set.substr(0, eq), set.substr(eq + 1)); !s) return bad_input(s.error().message);
  }

  // A window when a display is there and --headless is not given (--save and --export name the
  // files its buttons write).
  const char* display = std::getenv("DISPLAY");
  if (!f.headless && display != nullptr && *display != '\0') {
    EditWindowOptions options;
    if (!f.save.empty()) options.save = f.save;
    if (!f.exported.empty()) options.exported = f.exported;
    options.label = f.save.empty() ? std::string("edited case") : f.save;
    options.screenshot = f.screenshot;
    options.width = f.width > 0 ? f.width : 800;
    options.height = f.height > 0 ? f.height : 640;
    return run_edit_window(std::move(c), options);
  }
  const std::string label = f.save.empty() ? std::string("edited case") : f.save;
  const EditBuild b = build_edit(c, label);
  if (!b.ok()) {
    if (!b.diagnostics.empty()) {
      for (const auto& d : b.diagnostics)
        std::cerr << "hysim edit: " << blame(f.sets, edit_key_of(d.key_path)) << d.format() << "\n";
    } else {
      std::cerr << "hysim edit: " << blame(f.sets, b.error_key) << "cannot be built: " << b.error->message << "\n";
    }
    return exit_code(b.error->kind);
  }

  // The outputs, published together or not at all.
  base::OutputSet outputs;
  if (!f.save.empty()) {
    std::ofstream out(outputs.stage(f.save), std::ios::binary);
    out << b.text;
    out.close();
    if (!out) {
      std::cerr << "hysim edit: --save: cannot write '" << f.save << "'\n";
      return kFailure;
    }
  }
  if (!f.exported.empty())
    if (const auto error = stage_scene_files(outputs, f.exported, *b.scene)) {
      std::cerr << "hysim edit: --export: " << *error << "\n";
      return kFailure;
    }
  if (!f.screenshot.empty())
    if (const auto error = render_edit_png(*b.scene, *b.session, outputs.stage(f.screenshot).string(),
                                           f.width > 0 ? f.width : 640, f.height > 0 ? f.height : 480)) {
      std::cerr << "hysim edit: --screenshot " << f.screenshot << ": " << *error << "\n";
      return kFailure;
    }
  if (const auto error = outputs.commit()) {
    std::cerr << "hysim edit: " << *error << "\n";
    return kFailure;
  }
  for (const auto* path : {&f.save, &f.exported, &f.screenshot})
    if (!path->empty()) std::cout << "hysim edit: wrote " << *path << "\n";
  std::printf("hysim edit: %zu patholog%s, %zu vertices; regenerated in %.1f ms (designer %.1f ms, fusion %.1f ms)\n",
              b.scene->pathologies.size(), b.scene->pathologies.size() == 1 ? "y" : "ies", b.scene->mesh.vertex_count(),
              b.total_ms, b.designer_ms, b.fusion_ms);
  return kOk;
}

}  // namespace

void add_edit_command(CLI::App& root, Commands& commands) {
  auto* app =
      root.add_subcommand("edit", "The physician's pathology editor: change a case, rebuild, save (docs/editor.md)");
  auto flags = std::make_shared<EditFlags>();
  app->add_option("--case", flags->case_file,
                  "Case file to start from (default: one 12 mm FIGO 1 myoma on the anterior wall)");
  app->add_option("--seed", flags->seed, "Seed the case is drawn with (default: the case's, else a fresh one)");
  app->add_option("--set", flags->sets,
                  "KEY=VALUE, a case key as the case file names it (pathology.1.diameter_mm=25); repeatable")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->allow_extra_args(false);
  app->add_option("--save", flags->save, "Write the edited case (TOML with the template's comments)");
  app->add_option("--export", flags->exported,
                  "Write the fused scene mesh as `hysim scene --out` does (.ply/.obj/.off/.stl)");
  app->add_option("--screenshot", flags->screenshot, "Write the endoscope view as a PNG (offscreen GL)");
  app->add_option("--width", flags->width, "View width [px], 64-4096 (default 640 screenshot, 800 window)")
      ->check(CLI::Range(64, 4096));
  app->add_option("--height", flags->height, "View height [px], 64-4096 (default 480 screenshot, 640 window)")
      ->check(CLI::Range(64, 4096));
  app->add_flag("--headless", flags->headless, "No window: apply, build, write and exit");
  commands.push_back({app, [flags] { return run_edit(*flags); }});
}

}  // namespace hysim::engine
