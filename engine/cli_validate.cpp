// `hysim validate FILE...`: checks case files before anything runs; every error of every file on
// stderr as FILE:LINE:COL: key.path: what is wrong (allowed: ...); exit 0 if all valid, else 2.
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/commands.hpp"
#include "scenarios/case.hpp"
#include "scenarios/resolve.hpp"
#include "scenarios/seed.hpp"

namespace hysim::engine {

void add_validate_command(CLI::App& root, Commands& commands) {
  auto* app = root.add_subcommand("validate", "Check case files; print every error with its position");
  struct Options {
    std::vector<std::string> files;
    std::string resolve_seed;
  };
  auto options = std::make_shared<Options>();
  app->add_option("FILE", options->files, "Case files (TOML)")->required();
  app->add_option("--resolve", options->resolve_seed,
                  "Also draw each valid case with this seed (decimal or 0x hex) and print the session as TOML");
  commands.push_back({app, [options] {
                        std::optional<std::uint64_t> seed;
                        if (!options->resolve_seed.empty()) {
                          const auto parsed = scenarios::parse_seed(options->resolve_seed, "--resolve");
                          if (!parsed) {
                            std::cerr << "hysim validate: " << parsed.error().message << "\n";
                            return static_cast<int>(kBadInput);
                          }
                          seed = *parsed;
                        }
                        bool all_valid = true;
                        for (const auto& file : options->files) {
                          const auto load = scenarios::load_case_file(file);
                          if (!load.ok()) {
                            all_valid = false;
                            std::cerr << scenarios::format_all(load.diagnostics);
                            continue;
                          }
                          if (!seed) {
                            std::cout << file << ": valid\n";
                            continue;
                          }
                          const auto session = scenarios::resolve(*load.spec, *seed);
                          if (!session) {
                            all_valid = false;
                            std::cerr << session.error().message << "\n";
                            continue;
                          }
                          std::cout << "# " << file << "\n" << scenarios::to_toml(*session) << "\n";
                        }
                        return static_cast<int>(all_valid ? kOk : kBadInput);
                      }});
}

}  // namespace hysim::engine
