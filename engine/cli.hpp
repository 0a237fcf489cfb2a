// The `hysim` command line: each area adds its subcommand to the root app and says how to run it.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <vector>

namespace hysim::engine {

//! Exit codes of every subcommand.
enum ExitCode : int { kOk = 0, kFailure = 1, kBadInput = 2 };

//! A parsed subcommand and the action that runs it; returns the exit code.
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

using Commands = std::vector<Command>;

//! Parses argv, runs the chosen subcommand; prints usage errors to stderr and returns kBadInput.
int run_cli(int argc, const char* const* argv);

}  // namespace hysim::engine
