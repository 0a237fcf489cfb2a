#include "engine/session.hpp"

#include <GLFW/glfw3.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <memory>
#include <thread>

#include "base/output_files.hpp"
#include "engine/input.hpp"
#include "engine/interrupt.hpp"
#include "engine/render_scene.hpp"
#include "engine/report.hpp"
#include "engine/scene_setup.hpp"
#include "engine/sight.hpp"
#include "engine/simulation.hpp"
#include "engine/tick_clock.hpp"
#include "engine/tick_protection.hpp"
#include "engine/triple_buffer.hpp"
#include "engine/visibility.hpp"
#include "haptics/device_handler.hpp"
#include "hysim/default_case.hpp"
#include "hysim/version.hpp"
#include "render/renderer.hpp"
#include "scenarios/case.hpp"
#include "scenarios/recording.hpp"
#include "scenarios/recording_writer.hpp"
#include "scenarios/replay_plan.hpp"
#include "scenarios/resolve.hpp"

namespace hysim::engine {

namespace {

constexpr int kExitOk = 0, kExitFailure = 1, kExitBadInput = 2;
constexpr std::uint64_t kHashInterval = 100;  // ticks between state hashes in a recording

std::string build_version() { return std::string("hysim ") + kVersion + " (git " + kGitHash + ")"; }

// Everything a loaded session needs besides its input.
struct Loaded {
  scenarios::CaseSpec spec;
  scenarios::Session session;
  std::unique_ptr<Simulation> sim;
};

// Case text -> validated spec -> resolved session -> scene -> simulation. Returns the exit code.
int load_session(const std::string& file, const std::string& text, std::optional<std::uint64_t> seed,
                 const SimulationOptions& sim_options, Loaded& loaded, std::ostream& out, std::ostream& err) {
  auto load = scenarios::parse_case(text, file);
  if (!load.ok()) {
    err << scenarios::format_all(load.diagnostics);
    return kExitBadInput;
  }
  loaded.spec = std::move(*load.spec);
  const std::uint64_t chosen = scenarios::choose_seed(loaded.spec, seed);
  out << "hysim: case " << file << ", seed " << chosen << "\n";
  const auto t0 = std::chrono::steady_clock::now();
  auto drawn = draw_session_scene(loaded.spec, chosen, sim_options);
  if (!drawn.setup.scene) {
    err << file << " (seed " << chosen << "): " << drawn.first_error << "\n";
    return drawn.setup.error ? exit_code(drawn.setup.error->kind) : kExitBadInput;
  }
  loaded.session = std::move(drawn.session);
  SceneSetup& setup = drawn.setup;
  const double load_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  out << setup.scene->summary << "hysim: scene of " << setup.scene->mesh.vertex_count() << " vertices, "
      << setup.scene->model.spring_count() << " springs built in " << static_cast<int>(load_ms) << " ms\n";
  loaded.sim = std::make_unique<Simulation>(std::move(*setup.scene), sim_options);
  return kExitOk;
}

// The renderer's view of a snapshot: the scene's topology, labels and ostia, the snapshot's positions.
struct RenderMesh {
  RenderScene base;
  explicit RenderMesh(const SessionScene& scene) : base(to_render_scene(scene.mesh)) {
    for (std::size_t t = 0; t < scene.targets.size() && t < 2; ++t) {  // targets 0, 1: the ostia
      const auto& p = scene.targets[t].position_m;
      render::Ostium o;
      o.centre_m[0] = static_cast<float>(p.x());
      o.centre_m[1] = static_cast<float>(p.y());
      o.centre_m[2] = static_cast<float>(p.z());
      o.radius_m = kOstiumRadiusM;
      base.ostia.push_back(o);
    }
  }
  render::MeshView view(const Snapshot& s) const {
    render::MeshView v = base.view();
    v.positions_m = s.positions_m;
    return v;
  }
};

render::EndoscopeCamera camera_of(const ScopePose& pose, double oblique_deg) {
  // The renderer tilts by the oblique angle itself: hand it the lens "up" before the tilt.
  const double a = oblique_deg * M_PI / 180.0;
  const Vec3 up0 = std::cos(a) * pose.up + std::sin(a) * pose.view_dir;
  render::EndoscopeCamera c;
  c.tip_m = {static_cast<float>(pose.tip_m.x()), static_cast<float>(pose.tip_m.y()),
             static_cast<float>(pose.tip_m.z())};
  c.axis = {static_cast<float>(pose.shaft_dir.x()), static_cast<float>(pose.shaft_dir.y()),
            static_cast<float>(pose.shaft_dir.z())};
  c.up = {static_cast<float>(up0.x()), static_cast<float>(up0.y()), static_cast<float>(up0.z())};
  c.oblique_deg = static_cast<float>(oblique_deg);
  return c;
}

render::Overlay overlay_of(const Snapshot& s, const std::string& briefing) {
  render::Overlay o;
  o.visible = true;
  o.elapsed_s = static_cast<float>(s.time_s);
  o.force_n = static_cast<float>(s.force_n);
  o.pressure_pa = static_cast<float>(s.pressure_pa);
  o.briefing = briefing;
  return o;
}

int write_screenshot(const std::string& path, const Simulation& sim, const std::string& briefing, std::ostream& out,
                     std::ostream& err) {
  auto renderer = render::Renderer::create({.width = 640, .height = 480, .window = false});
  if (!renderer) {
    err << "--screenshot " << path << ": " << renderer.error().message << "\n";
    return kExitFailure;
  }
  const Snapshot s = sim.make_snapshot();
  const RenderMesh mesh(sim.scene());
  auto& r = *renderer.value();
  if (auto st = r.upload(mesh.view(s)); !st) {
    err << "--screenshot " << path << ": " << st.error().message << "\n";
    return kExitFailure;
  }
  if (auto st = r.draw(camera_of(s.pose, sim.scene().scope.oblique_deg), {}, overlay_of(s, briefing)); !st) {
    err << "--screenshot " << path << ": " << st.error().message << "\n";
    return kExitFailure;
  }
  base::OutputSet png;
  if (auto st = render::save_png(r.read_pixels(), png.stage(path).string()); !st) {
    err << "--screenshot " << path << ": " << st.error().message << "\n";
    return kExitFailure;
  }
  if (const auto error = png.commit()) {
    err << "--screenshot: " << *error << "\n";
    return kExitFailure;
  }
  out << "hysim: screenshot " << path << "\n";
  return kExitOk;
}

ReportInput report_input(const Loaded& l, const std::string& case_name, const SightTracker& sight) {
  ReportInput in;
  in.case_name = case_name;
  in.briefing = l.session.briefing;
  in.seed = l.session.seed;
  in.hysim_version = build_version();
  in.pathology_summary = l.sim->scene().summary;
  in.metrics = l.sim->metrics().metrics();
  sight.apply(in.metrics);
  in.trace = l.sim->metrics().trace();
  const auto& mesh = l.sim->scene().mesh;
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    if (!l.sim->scene().cavity_triangle[t]) continue;
    const auto& tri = mesh.triangles[t];
    in.surface_centroids_m.push_back((mesh.vertices_m[tri[0]] + mesh.vertices_m[tri[1]] + mesh.vertices_m[tri[2]]) /
                                     3.0);
    in.surface_seen.push_back(sight.map().seen()[t]);
  }
  in.safety_force_n = l.sim->options().metrics.safety_force_n;
  in.perforation_force_n = l.sim->options().metrics.perforation_force_n;
  return in;
}

// Per-tick work shared by run and replay: inputs -> tick -> force out -> record -> hash check.
struct TickHooks {
  scenarios::RecordingWriter* writer = nullptr;
  const std::vector<std::pair<std::uint64_t, std::uint64_t>>* expected_hashes = nullptr;  // (tick, hash)
  std::size_t next_expected = 0;
  std::uint64_t verified = 0;
  std::optional<std::uint64_t> mismatch_tick;
  std::uint64_t mismatch_recorded = 0, mismatch_replayed = 0;
};

void run_tick(Simulation& sim, InputSource& input, TickHooks& hooks) {
  const std::uint64_t tick = sim.ticks();
  const TickInputs in = input.next(tick, sim.time_s());
  sim.tick(in);
  input.send_force(sim.device_force_n(), tick, sim.time_s());
  if (hooks.writer) {
    scenarios::TickRecord r;
    r.tick = tick;
    r.sample_count = 2;
    r.roles = {0, 1, 0, 0};
    r.samples[0] = in.endoscope;
    r.samples[1] = in.instrument;
    hooks.writer->push(r);
    if ((tick + 1) % kHashInterval == 0) hooks.writer->push(scenarios::StateHashRecord{tick, sim.state_hash()});
  }
  if (hooks.expected_hashes && !hooks.mismatch_tick) {
    const auto& e = *hooks.expected_hashes;
    while (hooks.next_expected < e.size() && e[hooks.next_expected].first < tick) ++hooks.next_expected;
    if (hooks.next_expected < e.size() && e[hooks.next_expected].first == tick) {
      const std::uint64_t h = sim.state_hash();
      if (h != e[hooks.next_expected].second) {
        hooks.mismatch_tick = tick;
        hooks.mismatch_recorded = e[hooks.next_expected].second;
        hooks.mismatch_replayed = h;
      } else {
        ++hooks.verified;
      }
      ++hooks.next_expected;
    }
  }
}

// Keyboard layout of the window (shown in the window title and docs/session.md).
haptics::DeviceSample keyboard_sample(GLFWwindow* w, haptics::DeviceSample previous) {
  auto key = [&](int k) { return glfwGetKey(w, k) == GLFW_PRESS ? 1.0 : 0.0; };
  haptics::DeviceSample s = previous;
  s.translation_rate = {key(GLFW_KEY_LEFT) - key(GLFW_KEY_RIGHT), key(GLFW_KEY_UP) - key(GLFW_KEY_DOWN),
                        key(GLFW_KEY_W) - key(GLFW_KEY_S)};
  s.rotation_rate = {key(GLFW_KEY_E) - key(GLFW_KEY_D), 0.0, key(GLFW_KEY_Q) - key(GLFW_KEY_A)};
  if (glfwGetKey(w, GLFW_KEY_I) == GLFW_PRESS) s.inflow = std::min(1.0, s.inflow + 0.02);
  if (glfwGetKey(w, GLFW_KEY_K) == GLFW_PRESS) s.inflow = std::max(0.0, s.inflow - 0.02);
  if (glfwGetKey(w, GLFW_KEY_L) == GLFW_PRESS) s.outflow = std::min(1.0, s.outflow + 0.02);
  if (glfwGetKey(w, GLFW_KEY_J) == GLFW_PRESS) s.outflow = std::max(0.0, s.outflow - 0.02);
  s.gripper = key(GLFW_KEY_SPACE);
  s.connected = true;
  return s;
}
constexpr const char* kKeyHelp =
    "W/S insert/retract, arrows tilt, Q/A roll lens, E/D instrument, Space grip, I/K inflow, L/J outflow, O outside "
    "view, Esc end";

// What one tick cost on the tick thread, its hand-offs included [ns].
struct TickCost {
  std::int64_t total_ns = 0, max_ns = 0;
  std::uint64_t ticks = 0;
  void add(std::int64_t ns) { total_ns += ns, max_ns = std::max(max_ns, ns), ++ticks; }
};

// The end line of a paced loop: late fraction, dropped ticks, p99 and worst wake-up lateness, and
// what the ticks themselves cost.
void print_timing(const TickStats& st, const TickCost& cost, std::ostream& out) {
  out << "hysim: real time: " << cost.ticks << " ticks, late fraction " << 100.0 * st.late_fraction() << " % ("
      << st.late_wakeups << " wake-ups a period or more late), " << st.dropped_ticks << " ticks dropped, lateness p99 "
      << st.lateness.percentile_ns(0.99) / 1000 << " us, max " << st.lateness.max_ns() / 1000 << " us; tick mean "
      << (cost.ticks ? cost.total_ns / static_cast<std::int64_t>(cost.ticks) / 1000 : 0) << " us, max "
      << cost.max_ns / 1000 << " us\n";
}

void print_sight(const SightWorker& worker, std::ostream& out) {
  if (worker.skipped() > 0)
    out << "hysim: visibility: " << worker.skipped() << " of " << worker.skipped() + worker.observed()
        << " passes skipped (the worker fell behind): cavity seen is not the replay's\n";
}

// Runs the loop; nothing but the tick runs on the tick thread. Headless: the tick on this thread
// (paced when realtime). Window: the tick on its own thread against absolute deadlines, the view on
// this one from a lock-free triple buffer. Visibility runs on the sight worker in both. In the
// paced modes the tick thread is protected (docs/session.md, "Real-time privileges") and pinned to
// tick_cpu (>= 0 when there are two cores or more), which the caller already keeps itself off.
int drive(Loaded& l, InputSource& input, KeyboardInput* keyboard, bool window, bool realtime, int tick_cpu,
          std::uint64_t ticks, TickHooks& hooks, SightTracker& sight, std::ostream& out, std::ostream& err) {
  Simulation& sim = *l.sim;
  const auto period_ns = static_cast<std::int64_t>(std::llround(sim.options().tick_s * 1e9));
  // Unpaced, the tick may wait for the worker (nothing is real time); paced, it never blocks and a
  // full queue skips a pass (reported).
  const bool paced = window || realtime;
  SightWorker worker(sight, sim, paced ? SightWorker::WhenFull::skip : SightWorker::WhenFull::wait, tick_cpu);
  if (!window) {
    std::optional<TickThreadProtection> guard;
    if (realtime) {
      guard.emplace(TickProtectionOptions{.cpu = tick_cpu});
      out << guard->summary() << "\n";
    }
    const auto t0 = std::chrono::steady_clock::now();
    TickClock clock(period_ns, 5, monotonic_ns());
    TickCost cost;
    std::string paused;
    for (std::uint64_t i = 0; i < ticks && !hooks.mismatch_tick && !interrupted();) {
      int due = 1;
      if (realtime) {
        sleep_until_ns(clock.next_deadline_ns());
        due = clock.due(monotonic_ns());
        if (due == 0) continue;
      }
      const std::string reason = input.pause_reason();
      if (!reason.empty()) {
        // A lost device pauses the session (forces are zeroed by the device layer).
        if (reason != paused) err << "hysim: paused: " << reason << "\n";
        paused = reason;
        if (!realtime) std::this_thread::sleep_for(std::chrono::milliseconds(1));
        continue;
      }
      if (!paused.empty()) out << "hysim: resumed\n", paused.clear();
      for (int k = 0; k < due && i < ticks && !hooks.mismatch_tick; ++k, ++i) {  // catch-up after a late wake-up
        const std::int64_t t_start = realtime ? monotonic_ns() : 0;
        run_tick(sim, input, hooks);
        worker.after_tick(sim);
        if (realtime) cost.add(monotonic_ns() - t_start);
      }
    }
    guard.reset();
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    worker.finish();
    if (realtime) {
      print_timing(clock.stats(), cost, out);
    } else {
      out << "hysim: not paced (--realtime paces the ticks): " << (wall_s > 0 ? sim.time_s() / wall_s : 0.0)
          << "x real time, no lateness figures\n";
    }
    print_sight(worker, out);
    return kExitOk;
  }

  if (tick_cpu >= 0) limit_llvmpipe_threads(tick_cpu);  // before GL: llvmpipe leaves the tick its core
  auto renderer = render::Renderer::create(
      {.width = 1024, .height = 768, .window = true, .title = std::string("hysim — ") + kKeyHelp});
  if (!renderer) {
    err << "hysim run: cannot open a window: " << renderer.error().message
        << " (use --headless, or run under xvfb-run)\n";
    return kExitFailure;
  }
  render::Renderer& r = *renderer.value();
  GLFWwindow* glfw_window = glfwGetCurrentContext();
  TripleBuffer<Snapshot> buffer(sim.make_snapshot());
  std::atomic<bool> stop{false}, done{false}, started{false};
  std::string protection;  // written by the tick thread before `started`
  TickStats timing;        // written by the tick thread before `done`
  TickCost cost;           // likewise
  std::thread tick_thread([&] {
    TickThreadProtection guard(TickProtectionOptions{.cpu = tick_cpu});
    protection = guard.summary();
    started.store(true, std::memory_order_release);
    TickClock clock(period_ns, 5, monotonic_ns());
    while (!stop.load(std::memory_order_relaxed) && sim.ticks() < ticks && !hooks.mismatch_tick) {
      sleep_until_ns(clock.next_deadline_ns());
      const int due = clock.due(monotonic_ns());
      for (int k = 0; k < due && sim.ticks() < ticks; ++k) {
        if (!input.pause_reason().empty()) break;
        const std::int64_t t_start = monotonic_ns();
        run_tick(sim, input, hooks);
        worker.after_tick(sim);
        cost.add(monotonic_ns() - t_start);
      }
      sim.fill_snapshot(buffer.write_slot());
      buffer.publish();
    }
    timing = clock.stats();
    done.store(true, std::memory_order_release);
  });
  while (!started.load(std::memory_order_acquire)) std::this_thread::yield();
  out << protection << "\n";
  const RenderMesh mesh(sim.scene());
  haptics::DeviceSample keys;
  keys.inflow = 1.0;
  keys.outflow = 0.3;
  while (r.window_open() && !done.load(std::memory_order_acquire) && !interrupted()) {
    if (keyboard && glfw_window) {
      keys = keyboard_sample(glfw_window, keys);
      keyboard->publish(keys);
    }
    buffer.update();
    const Snapshot& s = buffer.read();
    if (auto st = r.upload(mesh.view(s)); !st) err << "hysim: " << st.error().message << "\n";
    if (auto st = r.draw(camera_of(s.pose, sim.scene().scope.oblique_deg), {}, overlay_of(s, l.session.briefing)); !st)
      err << "hysim: " << st.error().message << "\n";
    r.present();
    const std::string reason = input.pause_reason();
    if (!reason.empty()) glfwSetWindowTitle(glfw_window, ("hysim — paused: " + reason).c_str());
  }
  stop.store(true);
  tick_thread.join();
  worker.finish();
  out << "hysim: window closed after " << sim.ticks() << " ticks\n";
  print_timing(timing, cost, out);
  print_sight(worker, out);
  return kExitOk;
}

bool have_display() {
  const char* d = std::getenv("DISPLAY");
  const char* w = std::getenv("WAYLAND_DISPLAY");
  return (d && *d) || (w && *w);
}

// Chooses the input source; sets `keyboard` when the keyboard drives the session.
int make_input(const RunOptions& o, bool window, std::unique_ptr<InputSource>& input, KeyboardInput*& keyboard,
               std::ostream& out, std::ostream& err) {
  keyboard = nullptr;
  const std::string& kind = o.input;
  if (kind.rfind("mock:", 0) == 0) {
    const auto script = haptics::load_device_script(kind.substr(5));
    if (!script) {
      err << "--input " << kind << ": " << script.error().message << "\n";
      return exit_code(script.error().kind);
    }
    input = std::make_unique<ScriptInput>(*script);
    return kExitOk;
  }
  if (kind == "tour") return kExitOk;  // made once the scene is loaded (it plans on the scene)
  if (kind == "keyboard") {
    if (!window) {
      err << "--input keyboard: needs a window (drop --headless, and have a display)\n";
      return kExitBadInput;
    }
    auto k = std::make_unique<KeyboardInput>();
    keyboard = k.get();
    input = std::move(k);
    return kExitOk;
  }
  if (kind != "auto" && kind != "hid" && kind != "falcon") {
    err << "--input " << kind << ": unknown input (allowed: auto, tour, keyboard, mock:SCRIPT, hid, falcon)\n";
    return kExitBadInput;
  }
  haptics::DeviceHandler handler(haptics::load_profile_dir(haptics::default_profile_dir()));
  if (!o.falcon_firmware.empty()) handler.set_falcon_firmware(o.falcon_firmware);
  auto endoscope = handler.open_role(haptics::Role::endoscope);
  auto instrument = handler.open_role(haptics::Role::instrument);
  const bool none =
      endoscope->state() == haptics::DeviceState::absent && instrument->state() == haptics::DeviceState::absent;
  if (none && kind != "auto") {
    err << "--input " << kind << ": no device found (see `hysim devices` for permissions and udev rules)\n";
    return kExitFailure;
  }
  if (none) {
    if (window) {
      auto k = std::make_unique<KeyboardInput>();
      keyboard = k.get();
      input = std::move(k);
      out << "hysim: no device connected: keyboard (" << kKeyHelp << ")\n";
    } else {
      out << "hysim: no device connected: built-in inspection tour\n";  // made with the scene
    }
    return kExitOk;
  }
  // The instrument device may be the endoscope itself (one device serving both roles).
  if (endoscope->state() == haptics::DeviceState::absent) std::swap(endoscope, instrument);
  endoscope->start();
  instrument->start();
  input = std::make_unique<DeviceInput>(std::move(endoscope), std::move(instrument));
  return kExitOk;
}

int finish(Loaded& l, const std::string& case_name, const SightTracker& sight, const std::string& report,
           const std::string& screenshot, std::ostream& out, std::ostream& err) {
  int rc = kExitOk;
  const auto in = report_input(l, case_name, sight);
  const auto& m = in.metrics;
  out << "hysim: " << l.sim->ticks() << " ticks (" << l.sim->time_s() << " s simulated); path "
      << m.scope_path_length_m * 1e3 << " mm; max force " << m.max_force_n << " N; cavity seen "
      << 100.0 * m.surface_seen_fraction << " %; physics restores " << l.sim->state().blowups << ", asleep "
      << (l.sim->ticks()
              ? 100.0 * static_cast<double>(l.sim->state().asleep_ticks) / static_cast<double>(l.sim->ticks())
              : 0.0)
      << " % of ticks\n";
  if (!report.empty()) {
    if (const auto st = write_report(report, in); !st) {
      err << st.error().message << "\n";
      rc = kExitFailure;
    } else {
      out << "hysim: report " << (std::filesystem::path(report) / "report.html").string() << "\n";
    }
  }
  if (!screenshot.empty()) rc = std::max(rc, write_screenshot(screenshot, *l.sim, l.session.briefing, out, err));
  return rc;
}

// Every file the session will write is checked before the scene is built: a folder in the way,
// a missing folder, or a recording over the case file is bad input, found before any work.
int check_outputs(const RunOptions& o, std::ostream& err) {
  const std::filesystem::path inputs[] = {o.case_path};
  for (const auto& [flag, path] : {std::pair{"--record", o.record}, std::pair{"--screenshot", o.screenshot}}) {
    if (path.empty()) continue;
    if (const auto problem = base::output_problem(path, inputs)) {
      err << flag << " '" << path << "' " << *problem << "\n";
      return kExitBadInput;
    }
  }
  if (!o.report.empty()) {
    if (const auto problem = report_problem(o.report)) {
      err << "--report '" << o.report << "' " << *problem << "\n";
      return kExitBadInput;
    }
    const std::filesystem::path report_files[] = {std::filesystem::path(o.report) / "report.json",
                                                  std::filesystem::path(o.report) / "report.html"};
    for (const auto& [flag, path] : {std::pair{"--record", o.record}, std::pair{"--screenshot", o.screenshot}})
      if (!path.empty() && base::output_problem(path, report_files)) {
        err << flag << " '" << path << "' is one of the report's files (allowed: another file)\n";
        return kExitBadInput;
      }
  }
  return kExitOk;
}

}  // namespace

int run_session(const RunOptions& o_in, std::ostream& out, std::ostream& err) {
  RunOptions o = o_in;
  if (!(o.tick_ms >= 0.25 && o.tick_ms <= 2.0)) {
    err << "--tick-ms " << o.tick_ms << ": out of range (allowed: 0.25 to 2)\n";
    return kExitBadInput;
  }
  // No window without a display: a short headless session with a screenshot (when GL can be had)
  // and a report, in a folder named after the seed.
  bool window = !o.headless && have_display();
  const bool defaulted_headless = !o.headless && !window;
  std::string case_name = kDefaultCaseName, case_text = kDefaultCaseText;
  if (!o.case_path.empty()) {
    auto load = scenarios::load_case_file(o.case_path);
    if (!load.ok()) {
      err << scenarios::format_all(load.diagnostics);
      return kExitBadInput;
    }
    case_name = o.case_path;
    case_text = load.spec->text;
  }
  if (const int rc = check_outputs(o, err); rc != kExitOk) return rc;
  std::unique_ptr<InputSource> input;
  KeyboardInput* keyboard = nullptr;
  if (const int rc = make_input(o, window, input, keyboard, out, err); rc != kExitOk) return rc;
  if (!keyboard && window && o.input.rfind("mock:", 0) == 0) window = have_display();

  SimulationOptions sim_options;
  sim_options.tick_s = o.tick_ms * 1e-3;
  sim_options.scope_absolute = input && input->absolute();  // no input yet: the tour (rates)
  if (auto* dev = dynamic_cast<DeviceInput*>(input.get())) {
    const auto& spec =
        dev->endoscope().info().spec.actuated_dof > 0 ? dev->endoscope().info().spec : dev->instrument().info().spec;
    if (spec.max_force_n > 0) sim_options.haptic.max_force_n = spec.max_force_n;
    if (spec.device_damping_n_s_per_m > 0) sim_options.haptic.device_damping_n_s_per_m = spec.device_damping_n_s_per_m;
    o.realtime = true;  // real devices live in wall-clock time
  }
  Loaded l;
  if (const int rc = load_session(case_name, case_text, o.seed, sim_options, l, out, err); rc != kExitOk) return rc;
  if (!input) input = std::make_unique<TourInput>(l.sim->scene(), sim_options.tick_s);
  out << "hysim: input: " << input->describe() << "\n";

  if (defaulted_headless && o.report.empty() && o.screenshot.empty()) {
    const std::string dir = "hysim-session-" + std::to_string(l.session.seed);
    o.report = dir;
    if (std::getenv("DISPLAY")) o.screenshot = dir + "/view.png";
    out << "hysim: no display: running a short headless session into " << dir << "/\n";
  }

  // A paced session keeps this thread and every thread it starts from here on (recording writer,
  // sight worker, renderer) off the core the tick will take.
  const KeepOffCpu off_tick_core(window || o.realtime ? choose_tick_cpu() : -1);
  std::unique_ptr<scenarios::RecordingWriter> writer;
  if (!o.record.empty()) {
    scenarios::RecordingHeader header;
    header.build_version = build_version();
    header.seed = l.session.seed;
    header.tick_period_ns = static_cast<std::uint64_t>(std::llround(sim_options.tick_s * 1e9));
    header.hash_interval_ticks = kHashInterval;
    header.created_unix_s = static_cast<std::int64_t>(std::time(nullptr));
    header.case_file = case_name;
    header.case_text = case_text;
    header.roles = {input->absolute() ? "endoscope:absolute" : "endoscope:rate", "instrument"};
    auto opened = scenarios::RecordingWriter::open(o.record, header);
    if (!opened) {
      err << "--record " << o.record << ": " << opened.error().message << "\n";
      return kExitBadInput;
    }
    writer = std::move(*opened);
  }
  const std::uint64_t default_ticks =
      window ? static_cast<std::uint64_t>(std::max(1.0, l.session.time_limit_s > 0 ? l.session.time_limit_s : 1800.0) /
                                          sim_options.tick_s)
             : static_cast<std::uint64_t>(10.0 / sim_options.tick_s);
  const std::uint64_t ticks = o.ticks.value_or(default_ticks);
  TickHooks hooks;
  hooks.writer = writer.get();
  SightTracker sight(*l.sim);
  const InterruptGuard interrupt_guard;
  int rc = drive(l, *input, keyboard, window, o.realtime, off_tick_core.cpu(), ticks, hooks, sight, out, err);
  if (interrupted()) {
    out << "hysim: interrupted (signal " << interrupt_signal() << ") after " << l.sim->ticks()
        << " ticks: closing the session\n";
    rc = 128 + interrupt_signal();
  }
  if (writer) {
    if (const auto st = writer->close(); !st) {
      err << "--record " << o.record << ": " << st.error().message << "\n";
      rc = std::max(rc, kExitFailure);
    } else {
      out << "hysim: recording " << o.record << " (" << l.sim->ticks() << " ticks, " << writer->dropped()
          << " records dropped)\n";
    }
  }
  return std::max(rc, finish(l, case_name, sight, o.report, o.screenshot, out, err));
}

// Replays a recording's inputs into a freshly loaded session.
class ReplayInput final : public InputSource {
 public:
  explicit ReplayInput(std::vector<TickInputs> ticks) : ticks_(std::move(ticks)) {}
  TickInputs next(std::uint64_t tick, double) override { return tick < ticks_.size() ? ticks_[tick] : TickInputs{}; }
  std::string describe() const override { return "recording"; }
  std::size_t size() const { return ticks_.size(); }

 private:
  std::vector<TickInputs> ticks_;
};

int replay_session(const ReplayOptions& o, std::ostream& out, std::ostream& err) {
  RunOptions outputs;
  outputs.case_path = o.file;  // a report or screenshot must not overwrite the recording
  outputs.report = o.report;
  outputs.screenshot = o.screenshot;
  if (const int rc = check_outputs(outputs, err); rc != kExitOk) return rc;
  auto rec = scenarios::read_recording(o.file);
  if (!rec) {
    err << rec.error().message << "\n";
    return kExitBadInput;
  }
  const auto& h = rec->header;
  auto plan = scenarios::plan_replay(*rec, o.file);
  if (!plan) {
    err << plan.error().message << "\n";
    return kExitBadInput;
  }
  std::vector<TickInputs> inputs;
  inputs.reserve(plan->inputs.size());
  for (const auto& [endoscope, instrument] : plan->inputs) {
    TickInputs in;
    in.endoscope = endoscope;
    in.instrument = instrument;
    inputs.push_back(in);
  }
  const auto& hashes = plan->hashes;
  const auto& gap_at = plan->gap_at;
  SimulationOptions sim_options;
  sim_options.tick_s = static_cast<double>(h.tick_period_ns) * 1e-9;
  sim_options.scope_absolute = !h.roles.empty() && h.roles[0] == "endoscope:absolute";
  if (h.build_version != build_version())
    out << "hysim: note: recorded by " << h.build_version << ", replayed by " << build_version()
        << " (hashes match only on the same build)\n";
  Loaded l;
  if (const int rc = load_session(h.case_file, h.case_text, h.seed, sim_options, l, out, err); rc != kExitOk) return rc;
  ReplayInput input(std::move(inputs));
  TickHooks hooks;
  hooks.expected_hashes = o.verify ? &hashes : nullptr;
  SightTracker sight(*l.sim);
  const bool window = !o.headless && have_display();
  const KeepOffCpu off_tick_core(window ? choose_tick_cpu() : -1);
  int rc = drive(l, input, nullptr, window, window, off_tick_core.cpu(), input.size(), hooks, sight, out, err);
  if (rec->truncated) {
    out << "hysim: the recording was cut off; replayed up to its last whole record";
    if (rec->tail_bytes > 0)
      out << " (then " << (rec->tail_endless ? "more than " : "") << rec->tail_bytes
          << " unreadable bytes, as a crash or power loss leaves)";
    out << "\n";
  }
  if (gap_at) out << "hysim: the recording lost records after tick " << *gap_at << "; replayed up to there\n";
  if (o.verify) {
    if (hooks.mismatch_tick) {
      err << "hysim replay: state differs at tick " << *hooks.mismatch_tick << " (recorded hash " << std::hex
          << hooks.mismatch_recorded << ", replayed " << hooks.mismatch_replayed << std::dec << ")\n";
      rc = kExitFailure;
    } else if (gap_at) {
      err << "hysim replay: cannot verify past the gap after tick " << *gap_at << "\n";
      rc = kExitFailure;
    } else if (hooks.verified != hashes.size()) {
      err << "hysim replay: verified " << hooks.verified << " of " << hashes.size() << " state hashes; "
          << hashes.size() - hooks.verified << " lie past the replayed ticks or between them and were not checked\n";
      rc = kExitFailure;
    } else {
      out << "hysim: verified " << hooks.verified << " of " << hashes.size() << " state hashes: all match\n";
    }
  }
  return std::max(rc, finish(l, h.case_file, sight, o.report, o.screenshot, out, err));
}

}  // namespace hysim::engine
