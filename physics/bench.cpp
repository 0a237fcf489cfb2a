#include "physics/bench.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include "physics/material.hpp"
#include "physics/springs.hpp"
#include "physics/step.hpp"

namespace hysim::physics {

namespace {
using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

// Keeps the optimiser from dropping work whose result is otherwise unused.
volatile double g_sink = 0.0;
}  // namespace

Model make_speed_lattice(std::size_t springs) {
  const int n = std::max(2, static_cast<int>(std::lround(std::cbrt(static_cast<double>(springs) / 3.0))) + 1);
  const double h = 1.0e-3;
  ModelBuilder b;
  const double m = node_mass(Material::myometrium, h * h * h);
  const auto id = [&](int i, int j, int k) { return static_cast<std::uint32_t>((k * n + j) * n + i); };
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) b.add_node({h * i, h * j, h * k}, m, Material::myometrium);
  const double kk = lattice_spring_stiffness(Material::myometrium, h);
  const double c = spring_damping(Material::myometrium, kk, m, m);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const auto add = [&](std::uint32_t o) {
          b.add_spring({.a = id(i, j, k), .b = o, .rest_length_m = h, .stiffness_n_per_m = kk, .damping_n_s_per_m = c});
        };
        if (i + 1 < n) add(id(i + 1, j, k));
        if (j + 1 < n) add(id(i, j + 1, k));
        if (k + 1 < n) add(id(i, j, k + 1));
      }
  return *b.build();
}

BaselineSoa::BaselineSoa(const Model& m)
    : a(m.spring_a), b(m.spring_b), rest(m.spring_rest_m), k(m.spring_k_n_per_m), c(m.spring_c_n_s_per_m) {
  const std::size_t n = m.node_count();
  for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &fx, &fy, &fz}) v->assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    // A small deformation and motion so that every term is exercised.
    x[i] = m.rest_position_m[3 * i] * 1.01;
    y[i] = m.rest_position_m[3 * i + 1];
    z[i] = m.rest_position_m[3 * i + 2] * 0.99;
    vx[i] = 1e-3 * static_cast<double>(i % 7);
  }
}

void BaselineSoa::accumulate() {
  const std::size_t s = a.size();
  for (std::size_t e = 0; e < s; ++e) {
    const std::uint32_t i = a[e], j = b[e];
    const double dx = x[j] - x[i], dy = y[j] - y[i], dz = z[j] - z[i];
    const double len = std::sqrt(dx * dx + dy * dy + dz * dz);
    const double inv = 1.0 / len;
    const double vd = (vx[j] - vx[i]) * dx + (vy[j] - vy[i]) * dy + (vz[j] - vz[i]) * dz;
    const double f = (k[e] * (len - rest[e]) + c[e] * vd * inv) * inv;
    fx[i] += f * dx;
    fy[i] += f * dy;
    fz[i] += f * dz;
    fx[j] -= f * dx;
    fy[j] -= f * dy;
    fz[j] -= f * dz;
  }
}

LatticeSpeed measure_lattice(const Model& m, double min_seconds) {
  LatticeSpeed r;
  r.springs = m.spring_count();
  State s = make_state(m);
  for (std::size_t i = 0; i < m.node_count(); ++i) {
    s.x[4 * i] *= 1.01f;
    s.x[4 * i + 2] *= 0.99f;
    s.v[4 * i] = 1e-3f * static_cast<float>(i % 7);
  }
  BaselineSoa base(m);
  const double per_run = min_seconds / 5.0;
  const auto best_rate = [&](auto&& kernel) {
    double best = 0.0;
    for (int run = 0; run < 5; ++run) {
      std::size_t reps = 0;
      const auto t0 = Clock::now();
      double elapsed = 0.0;
      do {
        kernel();
        ++reps;
        elapsed = seconds(t0, Clock::now());
      } while (elapsed < per_run);
      best = std::max(best, static_cast<double>(reps * r.springs) / elapsed);
    }
    return best;
  };
  r.evals_per_s = best_rate([&] { accumulate_spring_forces(m, s.x.data(), s.v.data(), s.f.data()); });
  r.baseline_evals_per_s = best_rate([&] { base.accumulate(); });
  g_sink = g_sink + static_cast<double>(s.f[4]) + base.fx[1];
  return r;
}

TickTiming measure_ticks(const Model& model, const ToolPath& path, double pressure_pa, std::size_t ticks,
                         std::size_t warmup) {
  State s = make_state(model);
  s.cavity_pressure_pa = pressure_pa;
  s.tool.active = true;
  s.tool.shape_count = 2;
  const Vec3 n = path.outward.normalized();
  // Tool frame: origin at the tip sphere's centre, the shaft running back along +outward.
  s.tool.shapes[0] = {.a_m = Vec3::Zero(), .b_m = Vec3::Zero(), .radius_m = 1.5e-3};
  s.tool.device_rotation = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), n).toRotationMatrix();
  s.tool.shapes[1] = {.a_m = Vec3(0, 0, 4e-3), .b_m = Vec3(0, 0, 30e-3), .radius_m = 1.0e-3};
  std::vector<double> times;
  times.reserve(ticks);
  StepProfile profile;
  TickTiming r;
  const double dt = model.options.tick_s;
  // Pass 1 times every tick whole (no clock calls inside); pass 2 (a further ticks / 2) gives the
  // phase breakdown. Every tick is timed, so work done once every few ticks shows in the p99.
  const std::size_t profiled_ticks = ticks / 2;
  for (std::size_t t = 0; t < warmup + ticks + profiled_ticks; ++t) {
    const double time = static_cast<double>(t) * dt;
    const double press = 0.5 * path.depth_m * (1.0 - std::cos(2.0 * std::numbers::pi * time / path.period_s));
    s.tool.device_position_m = path.point_m + (1.5e-3 + 0.5e-3 - press) * n;
    s.tool.device_velocity_m_s = -n * (0.5 * path.depth_m * 2.0 * std::numbers::pi / path.period_s *
                                       std::sin(2.0 * std::numbers::pi * time / path.period_s));
    const bool timed = t >= warmup && t < warmup + ticks;
    const bool profiled = t >= warmup + ticks;
    const auto t0 = Clock::now();
    step(model, s, dt, profiled ? &profile : nullptr);
    const auto t1 = Clock::now();
    if (timed) {
      times.push_back(seconds(t0, t1) * 1e3);
      r.max_device_force_n = std::max(r.max_device_force_n, s.device_force_n.norm());
    }
  }
  std::sort(times.begin(), times.end());
  r.ticks = times.size();
  if (times.empty()) return r;
  r.median_ms = times[times.size() / 2];
  r.p99_ms = times[std::min(times.size() - 1, static_cast<std::size_t>(0.99 * static_cast<double>(times.size())))];
  double sum = 0.0;
  for (const double t : times) sum += t;
  r.mean_ms = sum / static_cast<double>(times.size());
  const double per_tick = 1e3 / static_cast<double>(profile.ticks);
  r.springs_ms = profile.springs_s * per_tick;
  r.pressure_ms = profile.pressure_s * per_tick;
  r.collisions_ms = profile.collisions_s * per_tick;
  r.integration_ms = profile.integration_s * per_tick;
  r.substeps_per_tick = static_cast<double>(profile.substeps) / static_cast<double>(profile.ticks);
  r.blowups = s.blowups;
  return r;
}

}  // namespace hysim::physics
