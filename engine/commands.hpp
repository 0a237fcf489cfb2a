// Every subcommand of `hysim`, one registrar each, in the order `hysim --help` lists them.
#pragma once

#include "engine/cli.hpp"

namespace hysim::engine {

using CommandRegistrar = void (*)(CLI::App& root, Commands& commands);

void add_info_command(CLI::App& root, Commands& commands);
void add_generate_command(CLI::App& root, Commands& commands);
void add_scene_command(CLI::App& root, Commands& commands);

inline constexpr CommandRegistrar kCommandRegistrars[] = {
    add_info_command,
    add_generate_command,
    add_scene_command,
};

}  // namespace hysim::engine
