#include "physics/step.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>

#include "physics/contact.hpp"
#include "physics/springs.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace hysim::physics {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point& t) {
  const auto now = Clock::now();
  const double s = std::chrono::duration<double>(now - t).count();
  t = now;
  return s;
}

// Pressure p on each triangle: p * area * unit normal = p/2 (b-a)x(c-a), a third to each vertex.
void accumulate_pressure(const Model& m, State& s) {
  // The rest shape is the cavity distended at rest_pressure_pa: only the difference loads it.
  const double p = std::max(s.cavity_pressure_pa, m.options.min_pressure_pa);
  const float p6 = static_cast<float>((p - m.options.rest_pressure_pa) / 6.0);
  if (p6 == 0.0f) return;
  const float* x = s.x.data();
  float* f = s.f.data();
#if defined(__SSE2__)
  // (x, y, z, 0) rows: the cross product by shuffles, the three adds as whole rows.
  const __m128 scale = _mm_set1_ps(p6);
  for (const std::uint32_t t : m.loaded_triangles) {
    const auto& tri = m.triangles[t];
    const __m128 a = _mm_loadu_ps(x + 4 * std::size_t{tri[0]});
    const __m128 e1 = _mm_sub_ps(_mm_loadu_ps(x + 4 * std::size_t{tri[1]}), a);
    const __m128 e2 = _mm_sub_ps(_mm_loadu_ps(x + 4 * std::size_t{tri[2]}), a);
    const __m128 e1_yzx = _mm_shuffle_ps(e1, e1, _MM_SHUFFLE(3, 0, 2, 1));
    const __m128 e2_yzx = _mm_shuffle_ps(e2, e2, _MM_SHUFFLE(3, 0, 2, 1));
    const __m128 c = _mm_sub_ps(_mm_mul_ps(e1, e2_yzx), _mm_mul_ps(e1_yzx, e2));  // (e1 x e2) as zxy
    const __m128 n = _mm_mul_ps(scale, _mm_shuffle_ps(c, c, _MM_SHUFFLE(3, 0, 2, 1)));
    for (const std::uint32_t v : tri) {
      float* fv = f + 4 * std::size_t{v};
      _mm_storeu_ps(fv, _mm_add_ps(_mm_loadu_ps(fv), n));
    }
  }
#else
  for (const std::uint32_t t : m.loaded_triangles) {
    const auto& tri = m.triangles[t];
    const float* a = x + 4 * std::size_t{tri[0]};
    const float* b = x + 4 * std::size_t{tri[1]};
    const float* c = x + 4 * std::size_t{tri[2]};
    const float e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const float e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const float n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
    for (const std::uint32_t v : tri)
      for (std::size_t k = 0; k < 3; ++k) f[4 * std::size_t{v} + k] += p6 * n[k];
  }
#endif
}

// v += h a, a = f/m_eff + g m_phys/m_eff - alpha v, over the free nodes only (fixed ones keep v = 0);
// returns false on a bad node.
bool kick(const Model& m, State& s, float h) {
  const float alpha = static_cast<float>(m.options.mass_damping_per_s);
  const float g[4] = {static_cast<float>(m.options.gravity_m_s2.x()), static_cast<float>(m.options.gravity_m_s2.y()),
                      static_cast<float>(m.options.gravity_m_s2.z()), 0.0f};
  const float vmax2 = static_cast<float>(m.options.max_speed_m_s * m.options.max_speed_m_s);
  float* v = s.v.data();
  const float* f = s.f.data();
  bool ok = true;
  for (const auto& [begin, end] : m.free_runs) {
#if defined(__SSE2__)
    const __m128 gv = _mm_loadu_ps(g), hv = _mm_set1_ps(h), av = _mm_set1_ps(alpha);
    for (std::size_t i = begin; i < end; ++i) {
      const __m128 w = _mm_set1_ps(m.step_inv_mass[i]), gs = _mm_set1_ps(m.gravity_scale[i]);
      __m128 vi = _mm_loadu_ps(v + 4 * i);
      const __m128 acc =
          _mm_sub_ps(_mm_add_ps(_mm_mul_ps(_mm_loadu_ps(f + 4 * i), w), _mm_mul_ps(gv, gs)), _mm_mul_ps(av, vi));
      vi = _mm_add_ps(vi, _mm_mul_ps(hv, acc));
      _mm_storeu_ps(v + 4 * i, vi);
    }
#else
    for (std::size_t i = begin; i < end; ++i)
      for (std::size_t k = 0; k < 3; ++k) {
        const std::size_t j = 4 * i + k;
        v[j] += h * (f[j] * m.step_inv_mass[i] + g[k] * m.gravity_scale[i] - alpha * v[j]);
      }
#endif
    for (std::size_t i = begin; i < end; ++i) {
      const float vv = v[4 * i] * v[4 * i] + v[4 * i + 1] * v[4 * i + 1] + v[4 * i + 2] * v[4 * i + 2];
      ok &= vv <= vmax2;  // false for NaN too
    }
  }
  return ok;
}

// x += h v over the free nodes (fixed nodes have v = 0 and stay put).
void drift(const Model& m, State& s, float h) {
  float* x = s.x.data();
  const float* v = s.v.data();
  for (const auto& [begin, end] : m.free_runs)
    for (std::size_t j = 4 * std::size_t{begin}; j < 4 * std::size_t{end}; ++j) x[j] += h * v[j];
}

// The free nodes' 4-float rows of one state array into another.
void copy_free(const Model& m, const float* from, float* to) {
  for (const auto& [begin, end] : m.free_runs)
    std::memcpy(to + 4 * std::size_t{begin}, from + 4 * std::size_t{begin},
                4 * std::size_t{end - begin} * sizeof(float));
}

bool substep(const Model& m, State& s, float h, StepProfile* prof, Clock::time_point& t) {
  bool ok = true;
  const auto forces = [&] {
    std::fill(s.f.begin(), s.f.end(), 0.0f);
    accumulate_spring_forces(m, s.x.data(), s.v.data(), s.f.data());
    if (prof) prof->springs_s += seconds_since(t);
    accumulate_pressure(m, s);
    if (prof) prof->pressure_s += seconds_since(t);
    accumulate_contact_forces(m, s);
    if (prof) prof->collisions_s += seconds_since(t);
  };
  if (m.options.integrator == Integrator::velocity_verlet) {
    if (!s.work.forces_valid) forces();
    ok &= kick(m, s, 0.5f * h);
    drift(m, s, h);
    if (prof) prof->integration_s += seconds_since(t);
    forces();
    ok &= kick(m, s, 0.5f * h);
    s.work.forces_valid = true;
  } else {
    forces();
    ok &= kick(m, s, h);
    drift(m, s, h);
    s.work.forces_valid = false;
  }
  if (prof) {
    prof->integration_s += seconds_since(t);
    ++prof->substeps;
  }
  return ok;
}

// True when every free node is slower than the sleep speed and would gain less than it in a tick of
// dt at the forces in f (velocity Verlet keeps them at x; symplectic Euler's are a substep old).
bool at_rest(const Model& m, const State& s, double dt) {
  const float vs2 = static_cast<float>(m.options.sleep_speed_m_s * m.options.sleep_speed_m_s);
  const float h = static_cast<float>(dt), alpha = static_cast<float>(m.options.mass_damping_per_s);
  const float g[3] = {static_cast<float>(m.options.gravity_m_s2.x()), static_cast<float>(m.options.gravity_m_s2.y()),
                      static_cast<float>(m.options.gravity_m_s2.z())};
  const float* v = s.v.data();
  const float* f = s.f.data();
  bool rest = true;
  for (const auto& [begin, end] : m.free_runs)
    for (std::size_t i = begin; i < end; ++i) {
      float v2 = 0.0f, dv2 = 0.0f;
      for (std::size_t k = 0; k < 3; ++k) {
        const float vk = v[4 * i + k];
        const float dv = h * (f[4 * i + k] * m.step_inv_mass[i] + g[k] * m.gravity_scale[i] - alpha * vk);
        v2 += vk * vk;
        dv2 += dv * dv;
      }
      rest &= v2 <= vs2 && dv2 <= vs2;  // false for NaN too
    }
  return rest;
}

// The pressure has left the band of wake_pressure_pa around where the rest began (NaN counts as moved).
bool pressure_moved(const Model& m, const State& s) {
  return !(std::abs(s.cavity_pressure_pa - s.work.rest_pressure_ref_pa) <= m.options.wake_pressure_pa);
}

// After an awake tick: count it at rest or not; after kSleepTicks at rest under a steady pressure,
// stop the free nodes and sleep (the boxes refit to where they stopped).
void update_sleep(const Model& m, State& s, double dt) {
  if (!(m.options.sleep_speed_m_s > 0.0) || s.in_contact || !at_rest(m, s, dt)) {
    s.work.rest_ticks = 0;
    return;
  }
  if (s.work.rest_ticks == 0) s.work.rest_pressure_ref_pa = s.cavity_pressure_pa;
  if (pressure_moved(m, s)) {
    s.work.rest_ticks = 0;
    return;
  }
  if (++s.work.rest_ticks < kSleepTicks) return;
  std::fill(s.v.begin(), s.v.end(), 0.0f);
  s.work.forces_valid = false;  // the dashpots' share of f changed with v
  s.asleep = true;
  ++s.sleeps;
  maintain_bvh(m, s);
}

}  // namespace

void compute_forces(const Model& m, State& s) {
  std::fill(s.f.begin(), s.f.end(), 0.0f);
  accumulate_spring_forces(m, s.x.data(), s.v.data(), s.f.data());
  accumulate_pressure(m, s);
  accumulate_contact_forces(m, s);
}

bool advance(const Model& m, State& s, double h, std::size_t count) {
  Clock::time_point t{};
  bool ok = true;
  for (std::size_t i = 0; i < count; ++i) ok &= substep(m, s, static_cast<float>(h), nullptr, t);
  s.time_s += h * static_cast<double>(count);
  return ok;
}

StepStatus step(const Model& m, State& s, double dt, StepProfile* prof) {
  Clock::time_point t = prof ? Clock::now() : Clock::time_point{};
  const std::size_t n = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(dt / m.substep_s - 1e-9)));
  const float h = static_cast<float>(dt / static_cast<double>(n));
  // Asleep, the pressure moved or a node was set by hand (set_position clears bvh_fresh).
  if (s.asleep && (!s.work.bvh_fresh || pressure_moved(m, s))) s.wake();
  // Asleep, nothing has moved since the boxes were refit: only the tool is placed, and a touch wakes.
  bool tool_placed = false;
  if (s.asleep) {
    tool_placed = true;
    update_tool_contact(m, s, dt);
    if (prof) prof->collisions_s += seconds_since(t);
    if (!s.in_contact) {
      s.time_s += dt;
      ++s.ticks;
      ++s.asleep_ticks;
      if (prof) ++prof->ticks;
      return StepStatus::ok;
    }
    s.wake();
  }
  // Last good state: the start of this tick (only free nodes change within a tick).
  copy_free(m, s.x.data(), s.work.good_x.data());
  copy_free(m, s.v.data(), s.work.good_v.data());
  if (prof) prof->integration_s += seconds_since(t);
  maintain_bvh(m, s);  // once: both contact searches query the same boxes
  // Woken by a touch above: the tool is already placed (nothing has moved since).
  if (!tool_placed) update_tool_contact(m, s, dt);
  update_pathology_pairs(m, s);
  if (prof) prof->collisions_s += seconds_since(t);

  bool ok = true;
  for (std::size_t i = 0; i < n && ok; ++i) ok = substep(m, s, h, prof, t);
  if (prof) ++prof->ticks;
  if (!ok) {
    // Undo the tick: nothing of it reaches the device.
    copy_free(m, s.work.good_x.data(), s.x.data());
    // At rest: a tick that failed from this state with these velocities would fail again.
    std::fill(s.v.begin(), s.v.end(), 0.0f);
    s.work.forces_valid = false;
    s.device_force_n.setZero();
    s.tissue_force_n.setZero();
    s.tool_contact_count = 0;
    s.proxy_valid = false;
    s.work.rest_ticks = 0;
    s.contact_load_scale = std::max(kMinLoadScale, 0.25 * s.contact_load_scale);
    ++s.blowups;
    return StepStatus::restored;
  }
  s.contact_load_scale = std::min(1.0, kLoadRecovery * s.contact_load_scale);
  update_sleep(m, s, dt);
  s.time_s += dt;
  ++s.ticks;
  return StepStatus::ok;
}

double energy(const Model& m, const State& s) {
  double e = 0.0;
  for (std::size_t i = 0; i < m.node_count(); ++i) {
    if (m.inv_mass_per_kg[i] <= 0.0) continue;
    e += 0.5 * m.step_mass(i) * s.velocity(i).squaredNorm();
    e -= m.options.gravity_m_s2.dot(s.position(i)) / m.inv_mass_per_kg[i];
  }
  for (std::size_t k = 0; k < m.spring_count(); ++k) {
    const double stretch = (s.position(m.spring_b[k]) - s.position(m.spring_a[k])).norm() - m.spring_rest_m[k];
    e += 0.5 * m.spring_k_n_per_m[k] * stretch * stretch;
  }
  return e;
}

Vec3 momentum(const Model& m, const State& s) {
  Vec3 p = Vec3::Zero();
  for (std::size_t i = 0; i < m.node_count(); ++i) p += m.step_mass(i) * s.velocity(i);
  return p;
}

double enclosed_volume(const Model& m, const State& s) {
  double v = 0.0;
  for (const std::uint32_t t : m.pressure_triangles) {
    const auto& tri = m.triangles[t];
    v += s.position(tri[0]).dot(s.position(tri[1]).cross(s.position(tri[2])));
  }
  return v / 6.0;
}

}  // namespace hysim::physics
