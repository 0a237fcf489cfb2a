#include "physics/model.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <string>

#include "physics/bvh.hpp"
#include "physics/geometry.hpp"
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

// Each free pathology collision node's fused neighbours: the wall triangles within the clearance at
// rest, by the same closest-point test the pairing applies (so pairing reads a list instead of
// repeating it every re-pairing). Candidates come from the BVH over the rest shape, its boxes grown
// by far more than float rounding, so none is missed. Also the largest BVH subtrees whose every wall
// triangle is fused with the node or has it as a corner: pairing never looks into them.
void index_fused_neighbours(Model& m) {
  const std::size_t n = m.node_count();
  m.fused_begin.assign(n + 1, 0);
  m.fused_triangles.clear();
  m.fused_subtree_begin.assign(n + 1, 0);
  m.fused_subtrees.clear();
  if (m.bvh.empty()) return;
  std::vector<float> rest_x(4 * n, 0.0f);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = 0; k < 3; ++k) rest_x[4 * i + k] = static_cast<float>(m.rest_position_m[3 * i + k]);
  std::vector<Box> boxes(m.bvh.size());
  constexpr float kRoundingMargin = 1e-5f;  // [m], float rounding of positions is ~1e-8 m
  refit_bvh(m, rest_x.data(), kRoundingMargin, boxes);
  constexpr std::uint32_t kNone = ~std::uint32_t{0};
  std::vector<std::uint32_t> parent(m.bvh.size(), kNone), leaf_of(m.triangle_count(), kNone);
  for (std::uint32_t i = 0; i < m.bvh.size(); ++i) {
    const BvhNode& bn = m.bvh[i];
    if (bn.count == 0) {
      parent[bn.first] = parent[bn.right] = i;
    } else {
      for (std::uint32_t k = bn.first; k < bn.first + bn.count; ++k) leaf_of[m.bvh_triangles[k]] = i;
    }
  }
  const double clearance = m.options.pathology_clearance_m;
  std::vector<std::uint32_t> found(m.triangle_count());
  std::vector<std::uint32_t> mine, skipped, nodes;
  std::vector<std::uint32_t> triangle_mark(m.triangle_count(), kNone), node_mark(m.bvh.size(), kNone);
  std::vector<char> rejectable(m.bvh.size(), 0);
  for (std::uint32_t v = 0; v < n; ++v) {
    m.fused_begin[v] = static_cast<std::uint32_t>(m.fused_triangles.size());
    m.fused_subtree_begin[v] = static_cast<std::uint32_t>(m.fused_subtrees.size());
    if (m.node_group[v] == 0 || !(m.inv_mass_per_kg[v] > 0.0)) continue;
    const Vec3 r = m.rest_position(v);
    Box q;
    for (int k = 0; k < 3; ++k) {
      q.lo[k] = static_cast<float>(r[k] - clearance);
      q.hi[k] = static_cast<float>(r[k] + clearance);
    }
    const std::size_t count = std::min(query_bvh(m, boxes, q, found, true), found.size());
    mine.clear();
    skipped.clear();
    for (std::size_t c = 0; c < count; ++c) {
      const std::uint32_t t = found[c];
      const auto& tri = m.triangles[t];
      if (m.triangle_group[t] != 0) continue;
      if (tri[0] == v || tri[1] == v || tri[2] == v) {
        skipped.push_back(t);
        continue;
      }
      const TrianglePoint p =
          closest_on_triangle(r, m.rest_position(tri[0]), m.rest_position(tri[1]), m.rest_position(tri[2]));
      if ((p.point - r).norm() < clearance) mine.push_back(t), skipped.push_back(t);
    }
    std::sort(mine.begin(), mine.end());
    m.fused_triangles.insert(m.fused_triangles.end(), mine.begin(), mine.end());
    // The subtrees pairing can pass over: leaves holding nothing but skipped (or pathology)
    // triangles, then their ancestors whose two children both qualify (children after parents in
    // preorder, so a descending sweep sees them first).
    for (const std::uint32_t t : skipped) triangle_mark[t] = v;
    nodes.clear();
    for (const std::uint32_t t : skipped) {
      for (std::uint32_t i = leaf_of[t]; i != kNone && node_mark[i] != v; i = parent[i]) {
        node_mark[i] = v;
        nodes.push_back(i);
      }
    }
    std::sort(nodes.begin(), nodes.end(), std::greater<>());
    for (const std::uint32_t i : nodes) {
      const BvhNode& bn = m.bvh[i];
      bool all = true;
      if (bn.count > 0) {
        for (std::uint32_t k = bn.first; k < bn.first + bn.count; ++k) {
          const std::uint32_t t = m.bvh_triangles[k];
          all &= m.triangle_group[t] != 0 || triangle_mark[t] == v;
        }
      } else {
        for (const std::uint32_t c : {bn.first, bn.right})
          all &= node_mark[c] == v ? rejectable[c] != 0 : m.bvh_has_wall[c] == 0;
      }
      rejectable[i] = all ? 1 : 0;
    }
    for (const std::uint32_t i : nodes)
      if (rejectable[i] && (parent[i] == kNone || !rejectable[parent[i]])) m.fused_subtrees.push_back(i);
  }
  m.fused_begin[n] = static_cast<std::uint32_t>(m.fused_triangles.size());
  m.fused_subtree_begin[n] = static_cast<std::uint32_t>(m.fused_subtrees.size());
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
  index_fused_neighbours(m);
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
