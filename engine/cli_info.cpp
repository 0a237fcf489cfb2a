// `hysim info`: version, build and the module graph, for bug reports.
#include <iostream>

#include "engine/commands.hpp"
#include "hysim/version.hpp"

namespace hysim::engine {

void add_info_command(CLI::App& root, Commands& commands) {
  auto* app = root.add_subcommand("info", "Print version, git hash and build configuration");
  commands.push_back({app, [] {
                        std::cout << "hysim " << kVersion << " (git " << kGitHash << ")\n"
                                  << "modules: physics pathology haptics render scenarios engine\n"
#ifdef NDEBUG
                                  << "build: release\n";
#else
                                  << "build: debug\n";
#endif
                        return static_cast<int>(kOk);
                      }});
}

}  // namespace hysim::engine
