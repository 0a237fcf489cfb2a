// The read-only mass-spring model: nodes, springs and surface triangles as flat arrays (structure of
// arrays), built once per session by ModelBuilder and never resized while a simulation runs. The
// builder-order arrays are the "cold" description; build() adds the "hot" float data the solver
// streams through (springs in blocks of four, sorted for locality) and the stable-step plan.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "base/expected.hpp"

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
  std::uint32_t a = 0;             //!< first node index
  std::uint32_t b = 0;             //!< second node index
  double rest_length_m = 0.0;      //!< rest length [m]; 0 for zero-length springs
  double stiffness_n_per_m = 0.0;  //!< k [N/m], > 0
  double damping_n_s_per_m = 0.0;  //!< dashpot along the spring [N·s/m], >= 0
  SpringKind kind = SpringKind::surface;
  Material material = Material::endometrium;
};

//! One surface triangle. Its right-hand normal (b-a)x(c-a) points from the cavity fluid into the
//! tissue, so a positive cavity pressure pushes it along the normal.
struct TriangleSpec {
  std::uint32_t a = 0, b = 0, c = 0;  //!< node indices
  bool pressure = true;               //!< loaded by the cavity pressure
  bool collide = true;                //!< part of the collision surface (tool and pathology contact)
  std::uint8_t surface_group = 0;     //!< 0 = cavity wall; 1.. = one pathology each (pathology-vs-cavity contact)
};

//! Explicit integrators (both second order in space-time stability, omega*h < 2).
enum class Integrator : std::uint8_t { symplectic_euler, velocity_verlet };
const char* to_string(Integrator integrator);

//! How the model is stepped; fixed when the model is built, validated by build().
struct SolverOptions {
  double tick_s = 1.0e-3;     //!< nominal tick [s], 0.25e-3 .. 2e-3
  int substeps_per_tick = 1;  //!< substeps per tick when mass scaling is on [-], 1 .. 64
  bool mass_scaling = true;   //!< add mass where the tick/substeps step would be unstable
  double safety = 0.9;        //!< fraction of the derived critical step used [-], (0, 1]
  Integrator integrator = Integrator::symplectic_euler;
  double mass_damping_per_s = 0.0;          //!< mass-proportional damping alpha [1/s]: f = -alpha m v
  Vec3 gravity_m_s2 = Vec3::Zero();         //!< gravity [m/s^2], applied with the physical mass
  double coupling_stiffness_n_per_m = 0.0;  //!< largest haptic coupling K the contact may apply [N/m]
  //! Share of K one collision node is planned for [-], (0, 1]: rows carry K * share, and each tick
  //! limits K so that no node's summed contact weight asks for more (a patch shares the coupling).
  double coupling_node_share = 0.25;
  double rest_pressure_pa = 0.0;  //!< pressure the rest shape is in equilibrium with [Pa]; the load is p - rest
  //! Lowest pressure applied [Pa]: the model has no lining-lining contact, so below it walls would cross.
  double min_pressure_pa = -1.0e30;
  double max_speed_m_s = 20.0;             //!< a node faster than this counts as an explosion [m/s]
  double pathology_contact_n_per_m = 0.0;  //!< pathology-vs-cavity penalty stiffness [N/m]; 0 = off
  double pathology_clearance_m = 1.0e-3;   //!< pairs closer than this at rest are fused neighbours, never contacts [m]
  //! Sleep threshold [m/s]; 0 = never sleep. After kSleepTicks ticks in a row without tool contact,
  //! under a steady pressure, in which every free node moves slower than this and would gain less
  //! than this in one tick, the scene sleeps: its ticks skip the integration until the tool touches,
  //! the pressure moves by wake_pressure_pa or a node is set by hand (docs/physics.md).
  double sleep_speed_m_s = 0.0;
  double wake_pressure_pa = 1.0;  //!< pressure change [Pa] that wakes a sleeping scene, > 0
};

//! Springs as the solver streams them: four per block, float, sorted by first node.
struct SpringBlock {
  std::uint32_t a[4];  //!< first nodes
  std::uint32_t b[4];  //!< second nodes
  float rest[4];       //!< rest length [m]
  float k[4];          //!< stiffness [N/m]; 0 in padding lanes
  float c[4];          //!< dashpot [N·s/m]
};

//! One node of the bounding-volume hierarchy over collision triangles (topology fixed; boxes in State).
struct BvhNode {
  std::uint32_t first = 0;  //!< leaf: first index into Model::bvh_triangles; inner: left child
  std::uint32_t count = 0;  //!< leaf: triangle count (> 0); inner: 0 (right child = first + 1 subtree)
  std::uint32_t right = 0;  //!< inner: right child index
};

//! Stable-step facts per material region (what `hysim bench physics` reports).
struct RegionPlan {
  std::size_t nodes = 0;             //!< free nodes in the region
  double min_critical_step_s = 0.0;  //!< smallest per-node critical step, physical masses [s]
  int substeps_unscaled = 0;         //!< substeps per tick the region needs without mass scaling
  int substeps = 0;                  //!< substeps per tick it runs with
  double max_mass_factor = 1.0;      //!< largest effective/physical mass ratio [-]
  double added_mass_fraction = 0.0;  //!< added mass / physical mass of the region [-]
};

//! Read-only model. Sizes: n = node_count(), s = spring_count(), t = triangle_count().
struct Model {
  // Nodes, n each (builder order, double: the cold description).
  std::vector<double> rest_position_m;  //!< [m] 3n, xyz interleaved
  std::vector<double> inv_mass_per_kg;  //!< [1/kg] n; 0 marks a fixed node (physical mass)
  std::vector<Material> node_material;  //!< n
  // Springs, s each (builder order).
  std::vector<std::uint32_t> spring_a;     //!< s
  std::vector<std::uint32_t> spring_b;     //!< s
  std::vector<double> spring_rest_m;       //!< [m] s
  std::vector<double> spring_k_n_per_m;    //!< [N/m] s
  std::vector<double> spring_c_n_s_per_m;  //!< [N·s/m] s
  std::vector<SpringKind> spring_kind;     //!< s
  std::vector<Material> spring_material;   //!< s
  // Triangles, t each.
  std::vector<std::array<std::uint32_t, 3>> triangles;  //!< t, normal points into the tissue
  std::vector<std::uint8_t> triangle_flags;             //!< t, bit 0 pressure, bit 1 collide
  std::vector<std::uint8_t> triangle_group;             //!< t, surface group

  // Derived by build(): the hot data and the step plan.
  SolverOptions options;
  std::vector<SpringBlock> spring_blocks;  //!< ceil(stepped_springs/4)
  std::size_t stepped_springs = 0;         //!< springs in the blocks: all but those between two fixed nodes
  //! [begin, end) runs of free nodes: integration skips the fixed ones (outer wall, ground nodes).
  std::vector<std::array<std::uint32_t, 2>> free_runs;
  std::vector<float> step_inv_mass;                 //!< [1/kg] n, effective (mass-scaled) inverse mass
  std::vector<float> gravity_scale;                 //!< [-] n, physical/effective mass (0 when fixed)
  std::vector<double> critical_step_s;              //!< [s] n, per-node Gershgorin bound, physical mass
  std::vector<std::uint32_t> pressure_triangles;    //!< indices of pressure-loaded triangles
  std::vector<std::uint32_t> loaded_triangles;      //!< pressure triangles with a free node: the step loads only these
  std::vector<std::uint32_t> collide_nodes;         //!< nodes of collision triangles
  std::vector<std::uint32_t> moving_collide_nodes;  //!< the free ones: only these can leave the BVH margin
  std::vector<std::uint8_t> node_group;             //!< n, 0 or the pathology group of a collision node
  std::vector<BvhNode> bvh;                         //!< BVH over collision triangles, root at 0
  std::vector<std::uint32_t> bvh_triangles;         //!< triangle indices in leaf order
  std::vector<std::uint8_t> bvh_has_wall;           //!< per BVH node: 1 if its subtree holds a group-0 triangle
  //! Fused neighbours: for each free pathology collision node, the wall (group 0) triangles closer
  //! than options.pathology_clearance_m at rest, which never pair with it (sorted). Node v's are
  //! fused_triangles[fused_begin[v], fused_begin[v + 1]); fused_begin has n + 1 entries.
  std::vector<std::uint32_t> fused_begin;
  std::vector<std::uint32_t> fused_triangles;
  //! Per node the BVH subtrees holding no wall triangle but its fused neighbours and its own faces:
  //! fused_subtrees[fused_subtree_begin[v], fused_subtree_begin[v + 1]); n + 1 entries.
  std::vector<std::uint32_t> fused_subtree_begin;
  std::vector<std::uint32_t> fused_subtrees;
  double substep_s = 0.0;     //!< largest stable substep [s]
  int substeps_per_tick = 1;  //!< substeps in one nominal tick
  std::array<RegionPlan, kMaterialCount> regions{};

  std::size_t node_count() const { return inv_mass_per_kg.size(); }
  std::size_t spring_count() const { return spring_a.size(); }
  std::size_t triangle_count() const { return triangles.size(); }
  Vec3 rest_position(std::size_t node) const {
    return {rest_position_m[3 * node], rest_position_m[3 * node + 1], rest_position_m[3 * node + 2]};
  }
  std::size_t count_springs(SpringKind kind) const;
  //! Effective (possibly mass-scaled) mass of a node [kg]; 0 for fixed nodes.
  double step_mass(std::size_t node) const;
};

inline constexpr std::uint8_t kTrianglePressure = 1;
inline constexpr std::uint8_t kTriangleCollide = 2;

//! Collects nodes, springs and triangles, then validates them into a Model.
class ModelBuilder {
 public:
  //! Adds a node at position [m] with mass [kg]; returns its index.
  std::uint32_t add_node(const Vec3& position_m, double mass_kg, Material material);
  //! Marks a node as fixed (infinite mass).
  void fix_node(std::uint32_t node);
  //! Adds a spring; returns its index.
  std::uint32_t add_spring(const SpringSpec& spring);
  //! Adds a surface triangle (pressure and/or collision); returns its index.
  std::uint32_t add_triangle(const TriangleSpec& triangle);

  std::size_t node_count() const { return model_.node_count(); }
  std::size_t spring_count() const { return model_.spring_count(); }
  std::size_t triangle_count() const { return model_.triangle_count(); }

  //! Checks indices, finiteness and signs; the error names the first bad node, spring, triangle or option.
  Expected<Model> build() const&;
  Expected<Model> build(const SolverOptions& options) const&;
  //! The same, moving the builder's arrays into the model instead of copying them.
  Expected<Model> build(const SolverOptions& options) &&;

 private:
  Status validate(const SolverOptions& options) const;
  Model model_;
};

}  // namespace hysim::physics
