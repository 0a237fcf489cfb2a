#include "engine/sight.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "engine/render_scene.hpp"
#include "engine/tick_protection.hpp"

namespace hysim::engine {

namespace {

std::vector<double> rest_positions(const SessionScene& scene) {
  std::vector<double> p(3 * scene.mesh.vertex_count());
  for (std::size_t i = 0; i < scene.mesh.vertex_count(); ++i)
    for (int k = 0; k < 3; ++k) p[3 * i + k] = scene.mesh.vertices_m[i][k];
  return p;
}

}  // namespace

SightTracker::SightTracker(const Simulation& sim)
    : positions_(3 * sim.scene().mesh.vertex_count()),
      targets_seen_at_(sim.scene().targets.size(), -1.0),
      map_(rest_positions(sim.scene()), triangle_indices(sim.scene().mesh), sim.scene().cavity_triangle) {}

void SightTracker::observe(const Snapshot& s, const SessionScene& scene) {
  for (std::size_t i = 0; i < positions_.size(); ++i) positions_[i] = s.positions_m[i];
  const ViewCone cone{
      .tip_m = s.pose.tip_m, .dir = s.pose.view_dir, .half_fov_rad = 50.0 * M_PI / 180.0, .max_range_m = 0.045};
  map_.observe(cone, positions_);
  for (std::size_t t = 0; t < scene.targets.size(); ++t)
    if (targets_seen_at_[t] < 0 && map_.point_visible(cone, scene.targets[t].position_m, positions_))
      targets_seen_at_[t] = s.time_s;
}

void SightTracker::apply(SessionMetrics& m) const {
  m.surface_seen_fraction = map_.seen_fraction();
  for (std::size_t t = 0; t < targets_seen_at_.size() && t < m.targets.size(); ++t)
    if (targets_seen_at_[t] >= 0) m.targets[t].seen = true, m.targets[t].first_seen_s = targets_seen_at_[t];
}

std::size_t sight_slots(const Simulation& sim) {
  const Snapshot s = sim.make_snapshot();
  const std::size_t bytes =
      sizeof(Snapshot) + s.positions_m.size() * sizeof(float) + s.chips.size() * sizeof(SnapshotChip);
  return std::clamp<std::size_t>(kSightQueueBytes / std::max<std::size_t>(bytes, 1), 32, 2048);
}

SightWorker::SightWorker(SightTracker& tracker, const Simulation& sim, WhenFull when_full, int avoid_cpu,
                         std::size_t slots)
    : tracker_(tracker), scene_(sim.scene()), when_full_(when_full), queue_(sim.make_snapshot(), slots) {
  thread_ = std::thread([this, avoid_cpu] { run(avoid_cpu); });
}

SightWorker::~SightWorker() { finish(); }

void SightWorker::after_tick(const Simulation& sim) {
  if (sim.ticks() % kSightEveryTicks != 0) return;
  Snapshot* slot = queue_.claim();
  while (!slot && when_full_ == WhenFull::wait) {
    std::this_thread::sleep_for(std::chrono::microseconds(100));
    slot = queue_.claim();
  }
  if (!slot) {
    skipped_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  sim.fill_snapshot(*slot);
  queue_.commit();
}

void SightWorker::finish() {
  if (!thread_.joinable()) return;
  stop_.store(true, std::memory_order_release);
  thread_.join();
}

void SightWorker::run(int avoid_cpu) {
  keep_thread_off_cpu(avoid_cpu);
  for (;;) {
    if (const Snapshot* s = queue_.front()) {
      tracker_.observe(*s, scene_);
      queue_.release();
      observed_.fetch_add(1, std::memory_order_relaxed);
      continue;
    }
    // Stop only once the queue is empty after the stop flag: every snapshot committed before
    // finish() is observed.
    if (stop_.load(std::memory_order_acquire)) {
      if (!queue_.front()) return;
      continue;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

}  // namespace hysim::engine
