#include "engine/session_load.hpp"

#include <chrono>

#include "engine/scene_setup.hpp"
#include "hysim/version.hpp"
#include "scenarios/seed.hpp"

namespace hysim::engine {

std::string build_version() { return std::string("hysim ") + kVersion + " (git " + kGitHash + ")"; }

int load_session(const std::string& file, const std::string& text, std::optional<std::uint64_t> seed,
                 const SimulationOptions& sim_options, LoadedSession& loaded, std::ostream& out, std::ostream& err) {
  auto load = scenarios::parse_case(text, file);
  if (!load.ok()) {
    err << scenarios::format_all(load.diagnostics);
    return exit_code(ErrorKind::bad_input);
  }
  loaded.spec = std::move(*load.spec);
  const std::uint64_t chosen = scenarios::choose_seed(loaded.spec, seed);
  out << "hysim: case " << file << ", seed " << chosen << "\n";
  const auto t0 = std::chrono::steady_clock::now();
  SimulationOptions options = sim_options;
  options.resect = loaded.spec.task == scenarios::TaskKind::resect;
  options.energy = loaded.spec.energy;
  options.fluid = loaded.spec.fluid;
  options.on_perforation = loaded.spec.on_perforation;
  auto drawn = draw_session_scene(loaded.spec, chosen, options);
  if (!drawn.setup.scene) {
    err << file << " (seed " << chosen << "): " << drawn.first_error << "\n";
    return exit_code(drawn.setup.error ? drawn.setup.error->kind : ErrorKind::bad_input);
  }
  loaded.session = std::move(drawn.session);
  loaded.printed_seed = chosen;
  options.seed = loaded.session.seed;  // the seed a replay loads with (a redrawn case's own)
  SceneSetup& setup = drawn.setup;
  const double load_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  out << setup.scene->summary << "hysim: scene of " << setup.scene->mesh.vertex_count() << " vertices, "
      << setup.scene->model.spring_count() << " springs built in " << static_cast<int>(load_ms) << " ms\n";
  loaded.sim = std::make_unique<Simulation>(std::move(*setup.scene), options);
  return 0;
}

}  // namespace hysim::engine
