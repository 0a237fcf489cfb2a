// Every subcommand of `hysim`, one registrar each, in the order `hysim --help` lists them.
#pragma once

#include "engine/cli.hpp"

namespace hysim::engine {

using CommandRegistrar = void (*)(CLI::App& root, Commands& commands);

void add_info_command(CLI::App& root, Commands& commands);
void add_generate_command(CLI::App& root, Commands& commands);
void add_scene_command(CLI::App& root, Commands& commands);
void add_run_command(CLI::App& root, Commands& commands);
void add_replay_command(CLI::App& root, Commands& commands);
void add_validate_command(CLI::App& root, Commands& commands);
void add_devices_command(CLI::App& root, Commands& commands);
void add_render_command(CLI::App& root, Commands& commands);
void add_bench_command(CLI::App& root, Commands& commands);
void add_history_command(CLI::App& root, Commands& commands);
void add_edit_command(CLI::App& root, Commands& commands);

inline constexpr CommandRegistrar kCommandRegistrars[] = {
    add_info_command,   add_generate_command, add_scene_command,   add_run_command,
    add_replay_command, add_validate_command, add_devices_command, add_render_command,
    add_bench_command,  add_history_command,  add_edit_command,
};

}  // namespace hysim::engine
