#include "engine/drive_window.hpp"

#include <atomic>
#include <cmath>
#include <thread>

#include "engine/interrupt.hpp"
#include "engine/session_input.hpp"
#include "engine/tick_clock.hpp"
#include "engine/tick_protection.hpp"
#include "engine/trainee_ui.hpp"
#include "engine/triple_buffer.hpp"

namespace hysim::engine {

namespace {
// The keys in the title; without menus Esc closes the window instead of pausing.
std::string window_title(bool menus) {
  std::string keys = kKeyHelp;
  const std::string pause = "Esc pause menu";
  if (!menus && keys.size() >= pause.size() && keys.compare(keys.size() - pause.size(), pause.size(), pause) == 0)
    keys.replace(keys.size() - pause.size(), pause.size(), "Esc close");
  return "hysim — " + keys;
}
}  // namespace

std::unique_ptr<render::Renderer> open_session_window(int tick_cpu, bool menus, int& rc, std::ostream& err) {
  if (tick_cpu >= 0) limit_llvmpipe_threads(tick_cpu);  // before GL: llvmpipe leaves the tick its core
  auto renderer = render::Renderer::create({.width = 1024,
                                            .height = 768,
                                            .window = true,
                                            .title = window_title(menus),
                                            .ui_over_frame = true,
                                            .escape_closes = !menus});
  if (!renderer) {
    err << "hysim run: cannot open a window: " << renderer.error().message
        << " (use --headless, or run under xvfb-run)\n";
    rc = exit_code(renderer.error().kind);
    return nullptr;
  }
  rc = 0;
  return std::move(renderer.value());
}

int drive_window(Simulation& sim, InputSource& input, KeyboardInput* keyboard, render::Renderer& r, WindowDrive& drive,
                 int tick_cpu, std::uint64_t ticks, TickHooks& hooks, SightWorker& worker, std::ostream& out,
                 std::ostream& err) {
  const auto period_ns = static_cast<std::int64_t>(std::llround(sim.options().tick_s * 1e9));
  TripleBuffer<Snapshot> buffer(sim.make_snapshot());
  std::atomic<bool> stop{false}, done{false}, started{false}, paused{false};
  std::string protection;  // written by the tick thread before `started`
  TickStats timing;        // written by the tick thread before `done`
  TickCost cost;           // likewise
  std::thread tick_thread([&] {
    TickThreadProtection guard(TickProtectionOptions{.cpu = tick_cpu});
    protection = guard.summary();
    started.store(true, std::memory_order_release);
    TickClock clock(period_ns, 5, monotonic_ns());
    bool was_paused = false;
    while (!stop.load(std::memory_order_relaxed) && sim.ticks() < ticks && !hooks.mismatch_tick && !input.finished() &&
           !sim.stopped()) {
      // Paused: no tick, no deadline counted; the schedule restarts from the resume.
      if (paused.load(std::memory_order_acquire)) {
        was_paused = true;
        sleep_until_ns(monotonic_ns() + 5'000'000);
        continue;
      }
      if (was_paused) clock.resume_at(monotonic_ns()), was_paused = false;
      sleep_until_ns(clock.next_deadline_ns());
      const int due = clock.due(monotonic_ns());
      for (int k = 0; k < due && sim.ticks() < ticks && !sim.stopped(); ++k) {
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
  SessionMeshView mesh(sim.scene());
  MouseControls mouse;
  PauseChoice choice = PauseChoice::none;
  bool menu = false;
  std::uint32_t escapes = r.key_presses(render::Key::escape), enters = r.key_presses(render::Key::enter);
  r.set_ui([&] {
    const bool enter = r.key_presses(render::Key::enter) != enters;
    enters = r.key_presses(render::Key::enter);
    if (menu) choice = pause_menu(enter);
  });
  drive.end = WindowEnd::closed;
  while (r.window_open() && !done.load(std::memory_order_acquire) && !interrupted()) {
    // Esc opens the pause menu and closes it again (Resume).
    if (drive.menus && r.key_presses(render::Key::escape) != escapes) {
      escapes = r.key_presses(render::Key::escape);
      menu = !menu;
    }
    if (choice == PauseChoice::resume) menu = false;
    if (choice == PauseChoice::end || choice == PauseChoice::quit) {
      drive.end = choice == PauseChoice::end ? WindowEnd::ended : WindowEnd::quit;
      break;
    }
    choice = PauseChoice::none;
    paused.store(menu, std::memory_order_release);
    if (keyboard && !menu) keyboard->publish(window_controls(r, mouse));
    if (menu) mouse.update(r.mouse(), r.content_scale(), false);  // nothing the mouse does while paused counts
    buffer.update();
    const Snapshot& s = buffer.read();
    if (auto st = r.upload(mesh.view(s)); !st) err << "hysim: " << st.error().message << "\n";
    r.style().blood = blood_of(s);
    if (auto st = r.draw(camera_of(s.pose, sim.scene().scope.oblique_deg), instrument_of(s), hud_of(s, drive.hud)); !st)
      err << "hysim: " << st.error().message << "\n";
    r.present();
    const std::string reason = input.pause_reason();
    if (!reason.empty()) r.set_title("hysim — paused: " + reason);
  }
  if (done.load(std::memory_order_acquire) && drive.end == WindowEnd::closed) drive.end = WindowEnd::finished;
  r.set_ui({});
  stop.store(true);
  tick_thread.join();
  worker.finish();
  out << "hysim: window closed after " << sim.ticks() << " ticks\n";
  print_timing(timing, cost, out);
  print_sight(worker, out);
  return 0;
}

}  // namespace hysim::engine
