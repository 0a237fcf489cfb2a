#include "physics/stability.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace hysim::physics {

double critical_step(double mass_kg, const NodeRow& row, double alpha_per_s) {
  const double a = row.stiffness_n_per_m / mass_kg;                // omega^2 bound [1/s^2]
  const double b = row.damping_n_s_per_m / mass_kg + alpha_per_s;  // damping rate bound [1/s]
  if (a <= 0.0) return b > 0.0 ? 2.0 / b : std::numeric_limits<double>::infinity();
  return (-b + std::sqrt(b * b + 4.0 * a)) / a;
}

double stable_mass(double h_s, const NodeRow& row, double alpha_per_s) {
  // R h^2 / m + 2 h C / m + 2 h alpha < 4  <=>  m > (R h^2 + 2 h C) / (4 - 2 h alpha).
  return (row.stiffness_n_per_m * h_s * h_s + 2.0 * h_s * row.damping_n_s_per_m) / (4.0 - 2.0 * h_s * alpha_per_s);
}

namespace {

std::vector<NodeRow> gershgorin_rows(const Model& m) {
  const SolverOptions& o = m.options;
  std::vector<NodeRow> rows(m.node_count());
  for (std::size_t s = 0; s < m.spring_count(); ++s) {
    const std::uint32_t a = m.spring_a[s], b = m.spring_b[s];
    const double k = m.spring_k_n_per_m[s], c = m.spring_c_n_s_per_m[s];
    const bool a_free = m.inv_mass_per_kg[a] > 0.0, b_free = m.inv_mass_per_kg[b] > 0.0;
    rows[a].stiffness_n_per_m += k * (b_free ? 2.0 : 1.0);
    rows[a].damping_n_s_per_m += c * (b_free ? 2.0 : 1.0);
    rows[b].stiffness_n_per_m += k * (a_free ? 2.0 : 1.0);
    rows[b].damping_n_s_per_m += c * (a_free ? 2.0 : 1.0);
  }
  // Contact: the haptic coupling (re-evaluated every substep; a node takes at most its planned share
  // of K, see update_tool_contact) and the pathology penalty both act as stiffness on the collision nodes.
  const double contact = o.coupling_stiffness_n_per_m * o.coupling_node_share + o.pathology_contact_n_per_m;
  for (const std::uint32_t v : m.collide_nodes) rows[v].stiffness_n_per_m += contact;
  return rows;
}

}  // namespace

double critical_step(const Model& model) {
  double h = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < model.node_count(); ++i)
    if (model.inv_mass_per_kg[i] > 0.0) h = std::min(h, model.critical_step_s[i]);
  return h;
}

Status plan_steps(Model& m) {
  const SolverOptions& o = m.options;
  const std::size_t n = m.node_count();
  const std::vector<NodeRow> rows = gershgorin_rows(m);
  m.critical_step_s.assign(n, std::numeric_limits<double>::infinity());
  m.step_inv_mass.assign(n, 0.0f);
  m.gravity_scale.assign(n, 0.0f);
  for (std::size_t i = 0; i < n; ++i)
    if (m.inv_mass_per_kg[i] > 0.0)
      m.critical_step_s[i] = critical_step(1.0 / m.inv_mass_per_kg[i], rows[i], o.mass_damping_per_s);
  const double h_min = critical_step(m);

  std::vector<double> mass(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) mass[i] = m.inv_mass_per_kg[i] > 0.0 ? 1.0 / m.inv_mass_per_kg[i] : 0.0;
  if (o.mass_scaling) {
    // Selective mass scaling: every node runs at tick/substeps; nodes too stiff for it get mass.
    m.substeps_per_tick = o.substeps_per_tick;
    m.substep_s = o.tick_s / o.substeps_per_tick;
    const double h_design = m.substep_s / o.safety;
    if (2.0 * h_design * o.mass_damping_per_s >= 4.0)
      return fail("solver option mass_damping_per_s = " + std::to_string(o.mass_damping_per_s) + " 1/s: must be < " +
                  std::to_string(2.0 / h_design) + " 1/s at this substep");
    for (std::size_t i = 0; i < n; ++i)
      if (mass[i] > 0.0) mass[i] = std::max(mass[i], stable_mass(h_design, rows[i], o.mass_damping_per_s));
  } else {
    // Uniform substepping: the whole model runs at safety * the smallest critical step.
    const double h = o.safety * h_min;
    const double steps = std::isfinite(h) ? std::ceil(o.tick_s / h * (1.0 - 1e-12)) : 1.0;
    if (steps > 100000.0)
      return fail("model needs " + std::to_string(steps) + " substeps per tick without mass scaling (critical step " +
                  std::to_string(h_min) + " s): allowed at most 100000");
    m.substeps_per_tick = std::max(1, static_cast<int>(steps));
    m.substep_s = std::isfinite(h) ? h : o.tick_s;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (mass[i] <= 0.0) continue;
    m.step_inv_mass[i] = static_cast<float>(1.0 / mass[i]);
    m.gravity_scale[i] = static_cast<float>(1.0 / (m.inv_mass_per_kg[i] * mass[i]));
  }

  // Per-region report.
  m.regions = {};
  std::array<double, kMaterialCount> phys{}, added{};
  for (auto& r : m.regions) r.min_critical_step_s = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    if (m.inv_mass_per_kg[i] <= 0.0) continue;
    const auto k = static_cast<std::size_t>(m.node_material[i]);
    RegionPlan& r = m.regions[k];
    const double mp = 1.0 / m.inv_mass_per_kg[i];
    ++r.nodes;
    r.min_critical_step_s = std::min(r.min_critical_step_s, m.critical_step_s[i]);
    r.max_mass_factor = std::max(r.max_mass_factor, mass[i] / mp);
    phys[k] += mp;
    added[k] += mass[i] - mp;
  }
  for (std::size_t k = 0; k < kMaterialCount; ++k) {
    RegionPlan& r = m.regions[k];
    if (r.nodes == 0) continue;
    r.substeps_unscaled = static_cast<int>(std::ceil(o.tick_s / (o.safety * r.min_critical_step_s) * (1.0 - 1e-12)));
    r.substeps = m.substeps_per_tick;
    r.added_mass_fraction = added[k] / phys[k];
  }
  return {};
}

}  // namespace hysim::physics
