// The window's keys into a resection's inputs, end to end under X: real key events (xdotool via
// XTEST) into a window, read by keyboard_state() each frame and turned into ticks by the keyboard
// input: bit 2 exactly while C is held, bit 3 while Space is, one bit-4 press per press of X, and
// E moving the instrument out per tick; the keyboard gives a resection what a device script would
// and cuts a polyp with the pedal held (no window needed); and a whole window session of a resect case played by
// keys: its recording holds the pedal, grasp and switch bits as pressed and replays bit for bit.
// Needs a display (xvfb-run) and xdotool, else skipped.
#include "engine/session_input.hpp"

#include <gtest/gtest.h>

#include <unistd.h>
#include <algorithm>
#include <cmath>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <variant>
#include <vector>

#include "engine/resection.hpp"
#include "engine/scene_setup.hpp"
#include "engine/session.hpp"
#include "engine/support/resect_scene.hpp"
#include "pathology/mesh_query.hpp"
#include "scenarios/case.hpp"
#include "scenarios/recording.hpp"

namespace hysim::engine {
namespace {

using Eigen::Vector3d;

constexpr const char* kPolyp = testing::kPedunculatedPolypCase;

using testing::resect_scene;

// Keys held for a number of ticks, as a trainee would press them.
struct KeyPhase {
  int ticks;
  KeyState keys;
};

TEST(SessionInput, TheKeyboardGivesTheScriptsControlsAndCutsWithThePedalHeld) {
  SimulationOptions options;
  options.resect = true;
  Simulation sim(resect_scene(kPolyp), options);  // the polyp hangs from the fundus, ahead of the scope
  const ScopeConfig& scope = sim.scene().scope;
  KeyboardInput keyboard(keyboard_config(sim));
  // Aim: tilt (arrows) the shaft from the fulcrum onto the polyp (the centroid of its surface), as the tour aims
  // (engine/input.cpp), then insert (W) until the lens is 8 mm short of it.
  const CutBody& body = sim.resection()->bodies()[0];
  Vector3d centroid = Vector3d::Zero();
  for (std::uint32_t v = body.first_vertex; v < body.first_vertex + body.vertex_count; ++v)
    centroid += sim.scene().mesh.vertices_m[v];
  centroid /= static_cast<double>(std::max<std::uint32_t>(1, body.vertex_count));
  const Vector3d axis = scope.entry_axis.normalized();
  const Vector3d anterior = (scope.anterior - scope.anterior.dot(axis) * axis).normalized();
  const Vector3d dir = (centroid - scope.fulcrum_m).normalized();
  const double pitch = std::asin(dir.dot(anterior)), yaw = std::asin(dir.dot(axis.cross(anterior)) / std::cos(pitch));
  const double tilt_step = scope.tilt_speed_rad_per_s * 1e-3;
  const int yaw_ticks = static_cast<int>(std::lround(yaw / tilt_step));
  const int pitch_ticks = static_cast<int>(std::lround(pitch / tilt_step));
  ScopeState aimed = sim.scope_state();
  aimed.yaw_rad = yaw_ticks * tilt_step;
  aimed.pitch_rad = pitch_ticks * tilt_step;
  clamp_state(scope, aimed);
  const ScopePose pose = scope_pose(scope, aimed);
  const pathology::MeshQuery query(sim.scene().mesh);
  const auto ahead = query.ray(pose.tip_m, pose.shaft_dir, 0.0, 1.0);
  ASSERT_TRUE(ahead);
  const std::uint32_t corner = sim.scene().mesh.triangles[ahead->triangle][0];
  ASSERT_TRUE(corner >= body.first_vertex && corner < body.first_vertex + body.vertex_count)
      << "the shaft points at the polyp";
  const int insert_ticks = static_cast<int>((ahead->t - 0.008) / (scope.insertion_speed_m_per_s * 1e-3));
  ASSERT_GT(insert_ticks, 0);
  KeyState turn, tilt;
  turn.translation_rate = {yaw_ticks > 0 ? 1.0 : -1.0, 0.0, 0.0};    // Left / Right
  tilt.translation_rate = {0.0, pitch_ticks > 0 ? 1.0 : -1.0, 0.0};  // Up / Down
  KeyState insert, out, in, grasp;
  insert.translation_rate = {0.0, 0.0, 1.0};
  out.pedal = in.pedal = true;  // the loop electrode, energised, drawn out and back through the polyp
  out.extension_rate = 1.0;
  in.extension_rate = -1.0;
  grasp.switch_presses = 2;  // two presses within one frame: cold loop, then grasper
  grasp.grip = true;
  const std::vector<KeyPhase> phases = {{std::abs(yaw_ticks), turn},
                                        {std::abs(pitch_ticks), tilt},
                                        {insert_ticks, insert},
                                        {1200, out},
                                        {1200, in},
                                        {300, grasp}};
  // The device script a trainee's hands on a device would give: per tick the pedal, grasp and
  // switch bits and the extension (a linear ramp at the scope's extension speed) as the gripper.
  haptics::DeviceScript script;
  script.source = "keys";
  const double step = scope.extension_speed_m_per_s * 1e-3 / scope.max_extension_m;
  {
    int tick = 0, extension_ticks = 0, max_ticks = static_cast<int>(std::ceil(1.0 / step - 1e-9));
    std::uint32_t presses = 0;
    bool switch_down = false;
    for (const KeyPhase& p : phases)
      for (int i = 0; i < p.ticks; ++i, ++tick) {
        haptics::ScriptEvent e;
        e.t_s = (tick - 0.5) * 1e-3;  // in force from this tick on
        extension_ticks = std::clamp(extension_ticks + static_cast<int>(p.keys.extension_rate), 0, max_ticks);
        e.gripper = std::min(1.0, extension_ticks * step);
        e.buttons = (p.keys.pedal ? kCutPedalBit : 0u) | (p.keys.grip ? kGraspBit : 0u);
        if (switch_down) {
          switch_down = false;
        } else if (presses < p.keys.switch_presses) {
          ++presses;
          switch_down = true;
          e.buttons |= kSwitchBit;
        }
        script.events.push_back(e);
      }
  }
  ScriptInput scripted(script);
  std::uint64_t n = 0;
  std::uint32_t cuts_after_out = 0;
  for (std::size_t p = 0; p < phases.size(); ++p) {
    keyboard.publish(phases[p].keys);  // one frame's keys held through the phase
    for (int i = 0; i < phases[p].ticks; ++i, ++n) {
      const double t = sim.time_s();
      const TickInputs k = keyboard.next(n, t), s = scripted.next(n, t);
      ASSERT_EQ(k.endoscope.buttons, s.endoscope.buttons) << "tick " << n;
      ASSERT_NEAR(k.endoscope.gripper, s.endoscope.gripper, 1e-9) << "tick " << n;
      ASSERT_EQ(k.endoscope.inflow, s.endoscope.inflow);
      ASSERT_EQ(k.endoscope.outflow, s.endoscope.outflow);
      sim.tick(k);
    }
    if (p == 3) cuts_after_out = sim.resection()->cuts();
  }
  const Resection& r = *sim.resection();
  const Snapshot snap = sim.make_snapshot();
  // The loop cut while drawn out and back with the pedal held; the switch presses went to the grasper.
  EXPECT_GE(r.cuts(), 1u);
  EXPECT_GT(snap.removed_fraction, 0.0);
  EXPECT_GT(r.chips_left(), 0u);
  EXPECT_EQ(r.instrument(), Instrument::grasper);
  EXPECT_TRUE(r.grasp_closed());
  EXPECT_EQ(snap.chip_count, r.chips_left());
  EXPECT_NEAR(snap.extension_m, 0.0, 1e-9);
  std::cout << "keyboard session: " << insert_ticks << " ticks in, " << cuts_after_out << " cuts drawing out, "
            << r.cuts() << " in all, removed " << 100.0 * snap.removed_fraction << " % ("
            << r.bodies()[0].grid.removed_pathology << " pathology cells, " << r.bodies()[0].grid.removed_wall
            << " wall), chips " << r.chips_left() << "\n";
}

TEST(SessionInput, RealKeysInAWindowGiveTheResectionsBits) {
  if (!have_display()) GTEST_SKIP() << "no display";
  if (std::system("command -v xdotool > /dev/null 2>&1") != 0) GTEST_SKIP() << "xdotool not installed";
  const std::string title = "hysim session keys " + std::to_string(::getpid());
  render::RendererOptions options;
  options.width = 200;
  options.height = 160;
  options.window = true;
  options.title = title;
  auto window = render::Renderer::create(options);
  ASSERT_TRUE(window) << window.error().message;
  render::Renderer& w = *window.value();
  w.present();
  ASSERT_EQ(std::system(("xdotool search --sync --name '" + title + "' windowfocus --sync").c_str()), 0);
  KeyboardInput keyboard({.tick_s = 1e-3, .resect = true, .max_extension_m = 0.030, .extension_speed_m_per_s = 0.015});
  std::uint64_t tick = 0;
  // One frame: poll the window, publish its keys, run 16 ticks; what those ticks' buttons were.
  struct Frame {
    std::uint32_t all = 0, any = 0;
    int switch_ticks = 0;
    double gripper = 0.0;
  };
  const auto frame = [&] {
    w.present();
    keyboard.publish(keyboard_state(w));
    Frame f{~0u, 0u, 0, 0.0};
    for (int i = 0; i < 16; ++i, ++tick) {
      const TickInputs in = keyboard.next(tick, static_cast<double>(tick) * 1e-3);
      f.all &= in.endoscope.buttons;
      f.any |= in.endoscope.buttons;
      f.switch_ticks += (in.endoscope.buttons & kSwitchBit) != 0;
      f.gripper = in.endoscope.gripper;
    }
    return f;
  };
  // Frames until `done` holds for a frame (bounded: events arrive when the window polls).
  const auto until = [&](const std::function<bool(const Frame&)>& done, int& switches) {
    for (int i = 0; i < 300; ++i) {
      const Frame f = frame();
      switches += f.switch_ticks;
      if (done(f)) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  };
  int switches = 0;
  ASSERT_EQ(std::system("xdotool keydown c keydown e"), 0);
  EXPECT_TRUE(until([](const Frame& f) { return (f.all & kCutPedalBit) != 0; }, switches)) << "pedal with C held";
  const double out_before = frame().gripper;
  const double out_after = frame().gripper;
  EXPECT_NEAR(out_after - out_before, 16 * 1e-3 * 0.015 / 0.030, 1e-12) << "E: 16 ticks of travel a frame";
  ASSERT_EQ(std::system("xdotool keyup c keyup e keydown space"), 0);
  EXPECT_TRUE(until([](const Frame& f) { return f.all == kGraspBit; }, switches)) << "grasp only with Space held";
  ASSERT_EQ(std::system("xdotool keyup space"), 0);
  EXPECT_TRUE(until([](const Frame& f) { return f.any == 0; }, switches)) << "nothing once released";
  EXPECT_EQ(switches, 0);
  ASSERT_EQ(std::system("xdotool key x x"), 0);
  EXPECT_TRUE(until([&](const Frame&) { return switches >= 2 && w.key_presses(render::Key::x) >= 2; }, switches));
  for (int i = 0; i < 5; ++i) switches += frame().switch_ticks;
  EXPECT_EQ(switches, 2) << "one switch tick per press";
}

// Runs of ticks with `bit` down in the recorded endoscope samples: (first tick, length) each.
std::vector<std::pair<std::uint64_t, std::uint64_t>> runs_of(const scenarios::Recording& rec, std::uint32_t bit) {
  std::vector<std::pair<std::uint64_t, std::uint64_t>> runs;
  bool down = false;
  for (const auto& r : rec.records) {
    const auto* t = std::get_if<scenarios::TickRecord>(&r);
    if (!t || t->sample_count == 0) continue;
    const bool now = (t->samples[0].buttons & bit) != 0;
    if (now && !down) runs.push_back({t->tick, 0});
    if (now) ++runs.back().second;
    down = now;
  }
  return runs;
}

TEST(SessionInput, AWindowResectionSessionPlayedByKeysRecordsTheirBitsAndReplays) {
  if (!have_display()) GTEST_SKIP() << "no display";
  if (std::system("command -v xdotool > /dev/null 2>&1") != 0) GTEST_SKIP() << "xdotool not installed";
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("hysim_keys_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path record = dir / "keys.hyrec";
  // The trainee's hands, once the session's window is up (2 s: its first frame makes the HUD's
  // ImGui context and, in the dev build on a loaded machine, took over a second; a key held and
  // released before the window polls is never seen held): the pedal held a second, two presses of
  // X (cold loop, grasper), the grasper closed half a second, then Esc (the pause menu), Enter (End
  // session: the report, then the debrief), Enter (the debrief closes).
  const std::string keys =
      "( xdotool search --sync --onlyvisible --name '^hysim' windowfocus --sync && sleep 2 && xdotool keydown c && "
      "sleep 1 && xdotool keyup c && sleep 0.3 && xdotool key x && sleep 0.3 && xdotool key x && sleep 0.3 && "
      "xdotool keydown space && sleep 0.5 && xdotool keyup space && sleep 0.3 && xdotool key Escape && sleep 0.5 && "
      "xdotool key Return && sleep 2 && xdotool key Return ) > /dev/null 2>&1 &";
  ASSERT_EQ(std::system(keys.c_str()), 0);
  RunOptions o;
  o.case_path = std::string(HYSIM_SOURCE_DIR) + "/scenarios/cases/resect-polyp-sessile.toml";
  o.seed = 1;
  o.input = "keyboard";
  o.ticks = 30000;  // a bound only: the pause menu ends it
  o.record = record.string();
  o.report = (dir / "report").string();
  o.no_history = true;
  std::ostringstream out, err;
  ASSERT_EQ(run_session(o, out, err), 0) << err.str();
  ASSERT_NE(out.str().find("window closed"), std::string::npos) << out.str();
  EXPECT_TRUE(fs::exists(dir / "report" / "report.json")) << "End session writes the report";
  auto rec = scenarios::read_recording(record);
  ASSERT_TRUE(rec) << rec.error().message;
  const auto pedal = runs_of(*rec, kCutPedalBit), grasp = runs_of(*rec, kGraspBit), sw = runs_of(*rec, kSwitchBit);
  ASSERT_EQ(pedal.size(), 1u) << "one hold of C (X presses " << sw.size() << ", Space holds " << grasp.size() << ")\n"
                              << out.str();
  ASSERT_EQ(sw.size(), 2u) << "two presses of X, two switches";
  ASSERT_EQ(grasp.size(), 1u) << "one hold of Space";
  EXPECT_GT(pedal[0].second, 50u);
  EXPECT_EQ(sw[0].second, 1u);
  EXPECT_EQ(sw[1].second, 1u);
  EXPECT_GT(grasp[0].second, 20u);
  // In the order pressed (keys that change within one frame reach the same tick).
  EXPECT_LE(pedal[0].first + pedal[0].second, sw[0].first);
  EXPECT_LT(sw[0].first, sw[1].first);
  EXPECT_LE(sw[1].first, grasp[0].first);
  // The keyboard session replays bit for bit.
  std::ostringstream rout, rerr;
  ReplayOptions replay;
  replay.file = record.string();
  replay.verify = true;  // headless by default
  EXPECT_EQ(replay_session(replay, rout, rerr), 0) << rerr.str();
  EXPECT_NE(rout.str().find("all match"), std::string::npos) << rout.str();
  std::cout << "keys session: pedal " << pedal[0].second << " ticks, switches at " << sw[0].first << " and "
            << sw[1].first << ", grasp " << grasp[0].second << " ticks\n";
  fs::remove_all(dir);
}

// Esc pauses a window session: no tick runs until the pause menu's End session. Two seconds
// paused, half a second running before: the session simulates far less than its wall time.
TEST(SessionInput, EscPausesTheTicksUntilThePauseMenuEndsTheSession) {
  if (!have_display()) GTEST_SKIP() << "no display";
  if (std::system("command -v xdotool > /dev/null 2>&1") != 0) GTEST_SKIP() << "xdotool not installed";
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("hysim_pause_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string t0 = (dir / "t0").string(), t1 = (dir / "t1").string();
  const std::string keys =
      "( xdotool search --sync --onlyvisible --name '^hysim' windowfocus --sync && date +%s.%N > " + t0 +
      " && sleep 0.5 && xdotool key Escape && sleep 2 && xdotool key Return && date +%s.%N > " + t1 +
      " && sleep 2 && xdotool key Escape ) > /dev/null 2>&1 &";
  ASSERT_EQ(std::system(keys.c_str()), 0);
  RunOptions o;
  o.case_path = std::string(HYSIM_SOURCE_DIR) + "/scenarios/cases/normal-cavity.toml";
  o.seed = 1;
  o.input = "keyboard";
  o.ticks = 60000;  // a bound only
  o.no_history = true;
  std::ostringstream out, err;
  ASSERT_EQ(run_session(o, out, err), 0) << err.str();
  const std::string text = out.str();
  const auto at = text.find("window closed after ");
  ASSERT_NE(at, std::string::npos) << text;
  const double simulated_s = 1e-3 * std::stod(text.substr(at + 20));
  const auto read_time = [](const std::string& path) {
    std::ifstream in(path);
    double t = 0.0;
    in >> t;
    return t;
  };
  const double wall_s = read_time(t1) - read_time(t0);
  ASSERT_GT(wall_s, 2.0) << "the key script ran";
  EXPECT_LT(simulated_s, wall_s - 1.5) << "no tick while paused (" << simulated_s << " s simulated in " << wall_s
                                       << " s)";
  EXPECT_GT(simulated_s, 0.1) << "it ran before the pause";
  std::cout << "pause: " << simulated_s << " s simulated in " << wall_s << " s of wall time, 2 s paused\n";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace hysim::engine
