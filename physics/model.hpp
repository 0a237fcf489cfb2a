// The read-only mass-spring model: nodes and springs as flat arrays (structure of arrays), built
// once per session by ModelBuilder and never resized while a simulation runs.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "physics/expected.hpp"

namespace hysim::physics {

using Vec3 = Eigen::Vector3d;

//! Tissue a node or spring belongs to; selects the material preset.
enum class Material : std::uint8_t { endometrium, myometrium, myoma, polyp };
inline constexpr std::size_t kMaterialCount = 4;
const char* to_string(Material material);

//! What a spring stands for; the pathology designer's three classes come first (paper section 3).
enum class SpringKind : std::uint8_t {
  surface,           //!< surface-surface grid edge
  surface_skeleton,  //!< surface point to its ring's skeleton point
  skeleton,          //!< consecutive skeleton points
  surface_shear,     //!< grid diagonal / bending spring that keeps the network well-posed
  organ_edge,        //!< edge of the organ's triangle mesh
  fusion,            //!< zero-rest-length rim connection made by fusion (paper section 4)
  anchor,            //!< ties a node to a fixed node (e.g. the outer wall)
};
inline constexpr std::size_t kSpringKindCount = 7;
const char* to_string(SpringKind kind);

//! One spring as the builder takes it.
struct SpringSpec {
  std::uint32_t a = 0;               //!< first node index
  std::uint32_t b = 0;               //!< second node index
  double rest_length_m = 0.0;        //!< rest length [m]; 0 for zero-length springs
  double stiffness_n_per_m = 0.0;    //!< k [N/m], > 0
  double damping_n_s_per_m = 0.0;    //!< dashpot along the spring [N·s/m], >= 0
  SpringKind kind = SpringKind::surface;
  Material material = Material::endometrium;
};

//! Read-only model. Sizes: n = node_count(), s = spring_count().
struct Model {
  // Nodes, n each.
  std::vector<double> rest_position_m;  //!< [m] 3n, xyz interleaved
  std::vector<double> inv_mass_per_kg;  //!< [1/kg] n; 0 marks a fixed node
  std::vector<Material> node_material;  //!< n
  // Springs, s each.
  std::vector<std::uint32_t> spring_a;     //!< s
  std::vector<std::uint32_t> spring_b;     //!< s
  std::vector<double> spring_rest_m;       //!< [m] s
  std::vector<double> spring_k_n_per_m;    //!< [N/m] s
  std::vector<double> spring_c_n_s_per_m;  //!< [N·s/m] s
  std::vector<SpringKind> spring_kind;     //!< s
  std::vector<Material> spring_material;   //!< s

  std::size_t node_count() const { return inv_mass_per_kg.size(); }
  std::size_t spring_count() const { return spring_a.size(); }
  Vec3 rest_position(std::size_t node) const {
    return {rest_position_m[3 * node], rest_position_m[3 * node + 1], rest_position_m[3 * node + 2]};
  }
  std::size_t count_springs(SpringKind kind) const;
};

//! Collects nodes and springs, then validates them into a Model.
class ModelBuilder {
 public:
  //! Adds a node at position [m] with mass [kg]; returns its index.
  std::uint32_t add_node(const Vec3& position_m, double mass_kg, Material material);
  //! Marks a node as fixed (infinite mass).
  void fix_node(std::uint32_t node);
  //! Adds a spring; returns its index.
  std::uint32_t add_spring(const SpringSpec& spring);

  std::size_t node_count() const { return model_.node_count(); }
  std::size_t spring_count() const { return model_.spring_count(); }

  //! Checks indices, finiteness and signs; the error names the first bad node or spring.
  Expected<Model> build() const;

 private:
  Model model_;
};

}  // namespace hysim::physics
