#include "engine/drive_window.hpp"

#include <atomic>
#include <cmath>
#include <thread>

#include "engine/interrupt.hpp"
#include "engine/session_input.hpp"
#include "engine/session_view.hpp"
#include "engine/tick_clock.hpp"
#include "engine/tick_protection.hpp"
#include "engine/triple_buffer.hpp"
#include "render/renderer.hpp"

namespace hysim::engine {

int drive_window(Simulation& sim, InputSource& input, KeyboardInput* keyboard, const std::string& briefing,
                 int tick_cpu, std::uint64_t ticks, TickHooks& hooks, SightWorker& worker, std::ostream& out,
                 std::ostream& err) {
  const auto period_ns = static_cast<std::int64_t>(std::llround(sim.options().tick_s * 1e9));
  if (tick_cpu >= 0) limit_llvmpipe_threads(tick_cpu);  // before GL: llvmpipe leaves the tick its core
  auto renderer = render::Renderer::create(
      {.width = 1024, .height = 768, .window = true, .title = std::string("hysim — ") + kKeyHelp});
  if (!renderer) {
    err << "hysim run: cannot open a window: " << renderer.error().message
        << " (use --headless, or run under xvfb-run)\n";
    return exit_code(renderer.error().kind);
  }
  render::Renderer& r = *renderer.value();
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
    while (!stop.load(std::memory_order_relaxed) && sim.ticks() < ticks && !hooks.mismatch_tick && !input.finished() &&
           !sim.stopped()) {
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
  while (r.window_open() && !done.load(std::memory_order_acquire) && !interrupted()) {
    if (keyboard) keyboard->publish(keyboard_state(r));
    buffer.update();
    const Snapshot& s = buffer.read();
    if (auto st = r.upload(mesh.view(s)); !st) err << "hysim: " << st.error().message << "\n";
    r.style().blood = blood_of(s);
    if (auto st = r.draw(camera_of(s.pose, sim.scene().scope.oblique_deg), instrument_of(s), overlay_of(s, briefing));
        !st)
      err << "hysim: " << st.error().message << "\n";
    r.present();
    const std::string reason = input.pause_reason();
    if (!reason.empty()) r.set_title("hysim — paused: " + reason);
  }
  stop.store(true);
  tick_thread.join();
  worker.finish();
  out << "hysim: window closed after " << sim.ticks() << " ticks\n";
  print_timing(timing, cost, out);
  print_sight(worker, out);
  return 0;
}

}  // namespace hysim::engine
