// Measuring the solver: spring evaluations per second on lattices (hysim's loop and the plain SoA
// double loop it is compared with) and the per-tick time of any model, by phase. Used by
// `hysim bench physics` and the Google Benchmark suite; never by tests (which assert no times).
#pragma once

#include <cstddef>
#include <vector>

#include "physics/model.hpp"
#include "physics/state.hpp"

namespace hysim::physics {

//! A cubic lattice of about `springs` axis springs (n^3 nodes, 3 n^2 (n - 1) springs), myometrium.
Model make_speed_lattice(std::size_t springs);

struct LatticeSpeed {
  std::size_t springs = 0;
  double evals_per_s = 0.0;           //!< hysim's loop (float, SSE2 blocks of four, sorted)
  double baseline_evals_per_s = 0.0;  //!< plain structure-of-arrays double loop, same springs
};
//! Best of five runs of at least min_seconds / 5 each, for both loops.
LatticeSpeed measure_lattice(const Model& lattice, double min_seconds);

//! The plain SoA double loop: separate x, y, z, vx, vy, vz, fx, fy, fz arrays, one spring at a time.
struct BaselineSoa {
  std::vector<std::uint32_t> a, b;
  std::vector<double> rest, k, c, x, y, z, vx, vy, vz, fx, fy, fz;
  explicit BaselineSoa(const Model& model);
  void accumulate();
};

//! Per-tick wall time of a model under a probing tool [ms].
struct TickTiming {
  std::size_t ticks = 0;
  double median_ms = 0.0, p99_ms = 0.0, mean_ms = 0.0;
  double springs_ms = 0.0, pressure_ms = 0.0, collisions_ms = 0.0, integration_ms = 0.0;  //!< mean per tick
  double substeps_per_tick = 0.0;
  std::uint64_t blowups = 0;
  double max_device_force_n = 0.0;
};

//! Where the tool goes: it presses `depth` into the surface at `point` along -outward, cyclically.
struct ToolPath {
  Vec3 point_m = Vec3::Zero();
  Vec3 outward = Vec3::UnitZ();
  double depth_m = 2.0e-3;
  double period_s = 1.0;
};

//! Runs `warmup` then `ticks` ticks of the model's nominal tick with the cavity at pressure_pa and a
//! scope (1.5 mm tip sphere, 1 mm shaft capsule) following the path; every other tick is timed whole,
//! the others by phase.
TickTiming measure_ticks(const Model& model, const ToolPath& path, double pressure_pa, std::size_t ticks,
                         std::size_t warmup);

}  // namespace hysim::physics
