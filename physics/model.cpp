#include "physics/model.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "physics/bvh.hpp"
#include "physics/stability.hpp"

namespace hysim::physics {

const char* to_string(Material material) {
  switch (material) {
    case Material::endometrium:
      return "endometrium";
    case Material::myometrium:
      return "myometrium";
    case Material::myoma:
      return "myoma";
    case Material::polyp:
      return "polyp";
  }
  return "unknown";
}

const char* to_string(SpringKind kind) {
  switch (kind) {
    case SpringKind::surface:
      return "surface";
    case SpringKind::surface_skeleton:
      return "surface_skeleton";
    case SpringKind::skeleton:
      return "skeleton";
    case SpringKind::surface_shear:
      return "surface_shear";
    case SpringKind::organ_edge:
      return "organ_edge";
    case SpringKind::fusion:
      return "fusion";
    case SpringKind::anchor:
      return "anchor";
  }
  return "unknown";
}

const char* to_string(Integrator integrator) {
  switch (integrator) {
    case Integrator::symplectic_euler:
      return "symplectic_euler";
    case Integrator::velocity_verlet:
      return "velocity_verlet";
  }
  return "unknown";
}

std::size_t Model::count_springs(SpringKind kind) const {
  return static_cast<std::size_t>(std::count(spring_kind.begin(), spring_kind.end(), kind));
}

double Model::step_mass(std::size_t node) const {
  const float w = step_inv_mass[node];
  return w > 0.0f ? 1.0 / static_cast<double>(w) : 0.0;
}

std::uint32_t ModelBuilder::add_node(const Vec3& position_m, double mass_kg, Material material) {
  const auto index = static_cast<std::uint32_t>(model_.node_count());
  model_.rest_position_m.insert(model_.rest_position_m.end(), {position_m.x(), position_m.y(), position_m.z()});
  model_.inv_mass_per_kg.push_back(mass_kg > 0.0 ? 1.0 / mass_kg : -1.0);  // -1 flags a bad mass
  model_.node_material.push_back(material);
  return index;
}

void ModelBuilder::fix_node(std::uint32_t node) {
  if (node < model_.node_count()) model_.inv_mass_per_kg[node] = 0.0;
}

std::uint32_t ModelBuilder::add_spring(const SpringSpec& s) {
  const auto index = static_cast<std::uint32_t>(model_.spring_count());
  model_.spring_a.push_back(s.a);
  model_.spring_b.push_back(s.b);
  model_.spring_rest_m.push_back(s.rest_length_m);
  model_.spring_k_n_per_m.push_back(s.stiffness_n_per_m);
  model_.spring_c_n_s_per_m.push_back(s.damping_n_s_per_m);
  model_.spring_kind.push_back(s.kind);
  model_.spring_material.push_back(s.material);
  return index;
}

std::uint32_t ModelBuilder::add_triangle(const TriangleSpec& t) {
  const auto index = static_cast<std::uint32_t>(model_.triangle_count());
  model_.triangles.push_back({t.a, t.b, t.c});
  model_.triangle_flags.push_back(
      static_cast<std::uint8_t>((t.pressure ? kTrianglePressure : 0) | (t.collide ? kTriangleCollide : 0)));
  model_.triangle_group.push_back(t.surface_group);
  return index;
}

namespace {

Status validate_options(const SolverOptions& o) {
  if (!(o.tick_s >= 0.25e-3 && o.tick_s <= 2.0e-3))
    return fail("solver option tick_s = " + std::to_string(o.tick_s) + " s: allowed range [0.00025, 0.002] s");
  if (o.substeps_per_tick < 1 || o.substeps_per_tick > 64)
    return fail("solver option substeps_per_tick = " + std::to_string(o.substeps_per_tick) + ": allowed range [1, 64]");
  if (!(o.safety > 0.0 && o.safety <= 1.0))
    return fail("solver option safety = " + std::to_string(o.safety) + ": allowed range (0, 1]");
  if (!(o.mass_damping_per_s >= 0.0) || !std::isfinite(o.mass_damping_per_s))
    return fail("solver option mass_damping_per_s must be finite and >= 0 1/s");
  if (!o.gravity_m_s2.allFinite()) return fail("solver option gravity_m_s2 must be finite");
  if (!(o.coupling_stiffness_n_per_m >= 0.0) || !std::isfinite(o.coupling_stiffness_n_per_m))
    return fail("solver option coupling_stiffness_n_per_m must be finite and >= 0 N/m");
  if (!(o.max_speed_m_s > 0.0) || !std::isfinite(o.max_speed_m_s))
    return fail("solver option max_speed_m_s must be finite and > 0 m/s");
  if (!(o.coupling_node_share > 0.0 && o.coupling_node_share <= 1.0))
    return fail("solver option coupling_node_share must be in (0, 1]");
  if (!std::isfinite(o.rest_pressure_pa)) return fail("solver option rest_pressure_pa must be finite");
  if (!(o.pathology_contact_n_per_m >= 0.0) || !std::isfinite(o.pathology_contact_n_per_m))
    return fail("solver option pathology_contact_n_per_m must be finite and >= 0 N/m");
  if (!(o.pathology_clearance_m >= 0.0) || !std::isfinite(o.pathology_clearance_m))
    return fail("solver option pathology_clearance_m must be finite and >= 0 m");
  if (!(o.sleep_speed_m_s >= 0.0) || !std::isfinite(o.sleep_speed_m_s))
    return fail("solver option sleep_speed_m_s must be finite and >= 0 m/s");
  if (!(o.wake_pressure_pa > 0.0) || !std::isfinite(o.wake_pressure_pa))
    return fail("solver option wake_pressure_pa must be finite and > 0 Pa");
  return {};
}

// Springs sorted by first node (then second) and packed four to a block; padding lanes have k = c = 0.
// A spring between two fixed nodes moves nothing and is left out (the outer wall's edges, a rigid
// myoma's springs in a session: about a third of a fused scene's springs).
void pack_springs(Model& m) {
  std::vector<std::uint32_t> order;
  order.reserve(m.spring_count());
  for (std::uint32_t k = 0; k < m.spring_count(); ++k)
    if (m.inv_mass_per_kg[m.spring_a[k]] > 0.0 || m.inv_mass_per_kg[m.spring_b[k]] > 0.0) order.push_back(k);
  const std::size_t s = order.size();
  m.stepped_springs = s;
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t x, std::uint32_t y) {
    const auto kx = std::minmax(m.spring_a[x], m.spring_b[x]);
    const auto ky = std::minmax(m.spring_a[y], m.spring_b[y]);
    return kx < ky;
  });
  const std::uint32_t pad_b = m.node_count() > 1 ? 1u : 0u;
  m.spring_blocks.assign((s + 3) / 4, SpringBlock{});
  for (std::size_t blk = 0; blk < m.spring_blocks.size(); ++blk) {
    SpringBlock& sb = m.spring_blocks[blk];
    for (std::size_t lane = 0; lane < 4; ++lane) {
      const std::size_t i = 4 * blk + lane;
      if (i < s) {
        const std::uint32_t sp = order[i];
        sb.a[lane] = m.spring_a[sp];
        sb.b[lane] = m.spring_b[sp];
        sb.rest[lane] = static_cast<float>(m.spring_rest_m[sp]);
        sb.k[lane] = static_cast<float>(m.spring_k_n_per_m[sp]);
        sb.c[lane] = static_cast<float>(m.spring_c_n_s_per_m[sp]);
      } else {
        sb.a[lane] = 0;
        sb.b[lane] = pad_b;
        sb.rest[lane] = sb.k[lane] = sb.c[lane] = 0.0f;
      }
    }
  }
}

void index_triangles(Model& m) {
  const std::size_t n = m.node_count();
  m.pressure_triangles.clear();
  m.loaded_triangles.clear();
  m.collide_nodes.clear();
  m.moving_collide_nodes.clear();
  m.node_group.assign(n, 0);
  std::vector<char> seen(n, 0);
  const auto free = [&](std::uint32_t v) { return m.inv_mass_per_kg[v] > 0.0; };
  for (std::size_t t = 0; t < m.triangle_count(); ++t) {
    const auto& tri = m.triangles[t];
    if (m.triangle_flags[t] & kTrianglePressure) {
      m.pressure_triangles.push_back(static_cast<std::uint32_t>(t));
      // A load on three fixed nodes moves nothing.
      if (free(tri[0]) || free(tri[1]) || free(tri[2])) m.loaded_triangles.push_back(static_cast<std::uint32_t>(t));
    }
    if (!(m.triangle_flags[t] & kTriangleCollide)) continue;
    for (const std::uint32_t v : tri) {
      if (!seen[v]) {
        m.collide_nodes.push_back(v);
        if (free(v)) m.moving_collide_nodes.push_back(v);
      }
      seen[v] = 1;
      if (m.triangle_group[t] != 0) m.node_group[v] = m.triangle_group[t];
    }
  }
}

// The hot data and the step plan, derived from a validated cold description.
Expected<Model> finish(Model m, const SolverOptions& options) {
  m.options = options;
  pack_springs(m);
  m.free_runs.clear();
  for (std::uint32_t i = 0; i < m.node_count();) {
    if (!(m.inv_mass_per_kg[i] > 0.0)) {
      ++i;
      continue;
    }
    std::uint32_t end = i;
    while (end < m.node_count() && m.inv_mass_per_kg[end] > 0.0) ++end;
    m.free_runs.push_back({i, end});
    i = end;
  }
  index_triangles(m);
  build_bvh(m);
  if (auto ok = plan_steps(m); !ok) return ok.error();
  return m;
}

}  // namespace

Expected<Model> ModelBuilder::build() const& { return build(SolverOptions{}); }

Expected<Model> ModelBuilder::build(const SolverOptions& options) const& {
  if (auto ok = validate(options); !ok) return ok.error();
  return finish(model_, options);
}

Expected<Model> ModelBuilder::build(const SolverOptions& options) && {
  if (auto ok = validate(options); !ok) return ok.error();
  return finish(std::move(model_), options);
}

Status ModelBuilder::validate(const SolverOptions& options) const {
  const std::size_t n = model_.node_count();
  for (std::size_t i = 0; i < n; ++i) {
    if (!(model_.inv_mass_per_kg[i] >= 0.0) || !std::isfinite(model_.inv_mass_per_kg[i]))
      return fail("node " + std::to_string(i) + ": mass must be finite and > 0 kg");
    for (int c = 0; c < 3; ++c)
      if (!std::isfinite(model_.rest_position_m[3 * i + c]))
        return fail("node " + std::to_string(i) + ": position is not finite");
  }
  for (std::size_t s = 0; s < model_.spring_count(); ++s) {
    // The name only on failure: building it for every valid spring cost milliseconds per scene.
    const auto name = [&] { return "spring " + std::to_string(s) + " (" + to_string(model_.spring_kind[s]) + ")"; };
    if (model_.spring_a[s] >= n || model_.spring_b[s] >= n)
      return fail(name() + ": node index out of range [0, " + std::to_string(n) + ")");
    if (model_.spring_a[s] == model_.spring_b[s]) return fail(name() + ": connects node to itself");
    if (!(model_.spring_rest_m[s] >= 0.0) || !std::isfinite(model_.spring_rest_m[s]))
      return fail(name() + ": rest length must be finite and >= 0 m");
    if (!(model_.spring_k_n_per_m[s] > 0.0) || !std::isfinite(model_.spring_k_n_per_m[s]))
      return fail(name() + ": stiffness must be finite and > 0 N/m");
    if (!(model_.spring_c_n_s_per_m[s] >= 0.0) || !std::isfinite(model_.spring_c_n_s_per_m[s]))
      return fail(name() + ": damping must be finite and >= 0 N·s/m");
  }
  for (std::size_t t = 0; t < model_.triangle_count(); ++t) {
    const auto& tri = model_.triangles[t];
    const auto name = [&] { return "triangle " + std::to_string(t); };
    for (const std::uint32_t v : tri)
      if (v >= n) return fail(name() + ": node index out of range [0, " + std::to_string(n) + ")");
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) return fail(name() + ": repeats a node");
  }
  return validate_options(options);
}

}  // namespace hysim::physics
