#include "physics/model.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace hysim::physics {

const char* to_string(Material material) {
  switch (material) {
    case Material::endometrium: return "endometrium";
    case Material::myometrium: return "myometrium";
    case Material::myoma: return "myoma";
    case Material::polyp: return "polyp";
  }
  return "unknown";
}

const char* to_string(SpringKind kind) {
  switch (kind) {
    case SpringKind::surface: return "surface";
    case SpringKind::surface_skeleton: return "surface_skeleton";
    case SpringKind::skeleton: return "skeleton";
    case SpringKind::surface_shear: return "surface_shear";
    case SpringKind::organ_edge: return "organ_edge";
    case SpringKind::fusion: return "fusion";
    case SpringKind::anchor: return "anchor";
  }
  return "unknown";
}

std::size_t Model::count_springs(SpringKind kind) const {
  return static_cast<std::size_t>(std::count(spring_kind.begin(), spring_kind.end(), kind));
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

Expected<Model> ModelBuilder::build() const {
  const std::size_t n = model_.node_count();
  for (std::size_t i = 0; i < n; ++i) {
    if (!(model_.inv_mass_per_kg[i] >= 0.0) || !std::isfinite(model_.inv_mass_per_kg[i]))
      return fail("node " + std::to_string(i) + ": mass must be finite and > 0 kg");
    for (int c = 0; c < 3; ++c)
      if (!std::isfinite(model_.rest_position_m[3 * i + c]))
        return fail("node " + std::to_string(i) + ": position is not finite");
  }
  for (std::size_t s = 0; s < model_.spring_count(); ++s) {
    const auto name = "spring " + std::to_string(s) + " (" + to_string(model_.spring_kind[s]) + ")";
    if (model_.spring_a[s] >= n || model_.spring_b[s] >= n)
      return fail(name + ": node index out of range [0, " + std::to_string(n) + ")");
    if (model_.spring_a[s] == model_.spring_b[s]) return fail(name + ": connects node to itself");
    if (!(model_.spring_rest_m[s] >= 0.0) || !std::isfinite(model_.spring_rest_m[s]))
      return fail(name + ": rest length must be finite and >= 0 m");
    if (!(model_.spring_k_n_per_m[s] > 0.0) || !std::isfinite(model_.spring_k_n_per_m[s]))
      return fail(name + ": stiffness must be finite and > 0 N/m");
    if (!(model_.spring_c_n_s_per_m[s] >= 0.0) || !std::isfinite(model_.spring_c_n_s_per_m[s]))
      return fail(name + ": damping must be finite and >= 0 N·s/m");
  }
  return model_;
}

}  // namespace hysim::physics
