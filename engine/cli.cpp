#include "engine/cli.hpp"

#include <iostream>

#include "engine/cli_number.hpp"
#include "engine/commands.hpp"
#include "hysim/version.hpp"

namespace hysim::engine {

int run_cli(int argc, const char* const* argv) {
  CLI::App app{"hysim: real-time hysteroscopy training simulator with haptics"};
  app.set_version_flag("--version", std::string("hysim ") + kVersion + " (git " + kGitHash + ")");
  app.require_subcommand(0, 1);
  Commands commands;
  for (const auto add : kCommandRegistrars) add(app, commands);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // Help and version exit 0; every other parse error is bad input (exit 2) with one line on stderr.
    if (e.get_exit_code() == 0) return app.exit(e, std::cout, std::cerr) == 0 ? kOk : kBadInput;
    std::cerr << "hysim: " << e.what() << "\n";
    return kBadInput;
  }
  if (const std::string empty = empty_value_error(app); !empty.empty()) {
    std::cerr << "hysim: " << empty << "\n";
    return kBadInput;
  }
  for (const auto& command : commands)
    if (command.app->parsed()) return command.run();
  std::cout << app.help();
  return kOk;
}

}  // namespace hysim::engine
