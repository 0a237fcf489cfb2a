// `hysim run` and `hysim replay`: a session from the command line, and its exact replay.
#include <iostream>
#include <memory>

#include "engine/cli_number.hpp"
#include "engine/commands.hpp"
#include "engine/session.hpp"
#include "scenarios/seed.hpp"

namespace hysim::engine {

void add_run_command(CLI::App& root, Commands& commands) {
  auto o = std::make_shared<RunOptions>();
  auto seed_text = std::make_shared<std::string>();
  auto* app = root.add_subcommand("run", "Run a session: a new random patient unless the case fixes it");
  app->add_option("--case", o->case_path, "Instructor case file (TOML); default: a random patient")
      ->check(CLI::ExistingFile);
  app->add_option("--seed", *seed_text, "Session seed (decimal or 0x hex); default: the case's, else fresh");
  app->add_flag("--headless", o->headless, "No window (as fast as the machine allows unless --realtime)");
  app->add_flag("--realtime", o->realtime, "Headless at wall-clock pace");
  app->add_option("--ticks", o->ticks, "Ticks to run (1 ms each by default)")->transform(integer_in(1, 1ULL << 40));
  app->add_option("--tick-ms", o->tick_ms, "Tick period [ms], 0.25 to 2")->transform(real_in(0.25, 2.0, "ms"));
  app->add_option("--input", o->input, "auto | tour | demo (resect cases) | keyboard | mock:SCRIPT | hid | falcon");
  app->add_option("--falcon-firmware", o->falcon_firmware, "Novint Falcon firmware file (for --input falcon)");
  app->add_option("--record", o->record, "Record the session to FILE");
  app->add_option("--report", o->report, "Write report.json and report.html into DIR");
  app->add_option("--screenshot", o->screenshot, "Write the final endoscope view as PNG");
  app->add_flag("--reference", o->reference,
                "Also run the built-in demonstration on the same patient and score the session against it");
  app->add_option("--trainee", o->trainee, "Who trains: the session goes into their history (default: $USER)");
  app->add_option("--db", o->db,
                  "History database: an SQLite FILE or postgresql://... (default: $HYSIM_HISTORY_DB, else "
                  "$XDG_DATA_HOME/hysim/history.sqlite)");
  app->add_flag("--no-history", o->no_history, "Keep this session out of the history");
  app->add_flag("--no-menus", o->no_menus,
                "Window: no start screen, pause menu or debrief; Esc closes the window (scripts, demonstrations)");
  commands.push_back({app, [o, seed_text] {
                        if (!seed_text->empty()) {
                          const auto seed = scenarios::parse_seed(*seed_text, "--seed");
                          if (!seed) {
                            std::cerr << "hysim run: " << seed.error().message << "\n";
                            return static_cast<int>(kBadInput);
                          }
                          o->seed = *seed;
                        }
                        return run_session(*o, std::cout, std::cerr);
                      }});
}

void add_replay_command(CLI::App& root, Commands& commands) {
  auto o = std::make_shared<ReplayOptions>();
  auto* app = root.add_subcommand("replay", "Re-run a recorded session exactly");
  app->add_option("RECORDING", o->file, "Recording file (.hysimrec)")->required()->check(CLI::ExistingFile);
  app->add_flag("--headless", o->headless, "No window (default)");
  auto window = std::make_shared<bool>(false);
  app->add_flag("--window", *window, "Show the replay in a window, in real time");
  app->add_flag("--verify", o->verify, "Check every stored state hash; exit 0 only if all match");
  app->add_option("--report", o->report, "Write report.json and report.html into DIR");
  app->add_option("--screenshot", o->screenshot, "Write the final endoscope view as PNG");
  app->add_flag("--reference", o->reference, "Also score the built-in demonstration on the same patient");
  app->add_option("--trainee", o->trainee, "Append the replay to this trainee's history");
  app->add_option("--db", o->db,
                  "History database: an SQLite FILE or postgresql://... (default: $HYSIM_HISTORY_DB, else "
                  "$XDG_DATA_HOME/hysim/history.sqlite)");
  commands.push_back({app, [o, window] {
                        if (*window) o->headless = false;
                        return replay_session(*o, std::cout, std::cerr);
                      }});
}

}  // namespace hysim::engine
