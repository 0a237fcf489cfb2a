// The mutable simulation state (MuJoCo's mjData): this tick's inputs (cavity pressure, instrument
// pose, haptic parameters), the nodes' positions and velocities, the outputs (device force, proxy,
// contacts), counters, and physics' private working data, every buffer sized once by make_state()
// from the model. step() writes only into these buffers and never allocates.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "physics/bvh.hpp"
#include "physics/model.hpp"

namespace hysim::physics {

inline constexpr std::size_t kMaxToolShapes = 8;          //!< sphere tip + shaft + loop capsules
inline constexpr std::size_t kMaxToolContacts = 2048;     //!< tool-triangle candidates kept per tick
inline constexpr std::size_t kMaxPathologyPairs = 16384;  //!< vertex-triangle candidates kept (all slices)
inline constexpr std::size_t kPathologySlices = 16;       //!< pathology nodes are re-paired one slice per tick
inline constexpr std::size_t kPairsPerSlice = kMaxPathologyPairs / kPathologySlices;
//! [m] BVH boxes are refit grown by this margin, and only again once a collision node has moved
//! farther from where they were refit: tissue creeps far less than this per tick, so most ticks
//! skip the refit; queries get a few more candidates, never fewer.
inline constexpr float kBvhMargin = 0.25e-3f;
//! [m] A slice's pathology pairs hold until some collision node has moved farther than this since the
//! pair epoch began (then a new epoch starts and each slice is re-paired at its next turn): a resting
//! scene, the common case away from the tool, re-pairs nothing. Node and face each moved at most
//! 2 kPairDrift since the slice was paired, so 4 kPairDrift of kPathologyReach is spent on staleness.
inline constexpr float kPairDrift = 0.05e-3f;

//! A capsule in the tool frame: the segment a-b swept by a ball; a sphere when a == b.
struct Capsule {
  Vec3 a_m = Vec3::Zero();  //!< first end, tool frame [m]
  Vec3 b_m = Vec3::Zero();  //!< second end, tool frame [m]
  double radius_m = 0.0;    //!< radius [m], > 0
};

//! The instrument as the device moves it (inputs of one tick).
struct ToolInput {
  bool active = false;                                            //!< false: no contact, zero device force
  std::array<Capsule, kMaxToolShapes> shapes{};                   //!< tool shapes, tool frame
  std::size_t shape_count = 0;                                    //!< used entries of shapes
  Vec3 device_position_m = Vec3::Zero();                          //!< device (tool frame origin) position [m]
  Eigen::Matrix3d device_rotation = Eigen::Matrix3d::Identity();  //!< tool frame orientation [-]
  Vec3 device_velocity_m_s = Vec3::Zero();                        //!< device velocity [m/s]
};

//! Virtual coupling and device limits, as plain numbers (the haptics module owns the device).
struct HapticParams {
  double coupling_stiffness_n_per_m = 600.0;  //!< requested coupling K [N/m]
  double coupling_damping_n_s_per_m = 0.0;    //!< virtual damper B between proxy and device [N·s/m]
  double device_damping_n_s_per_m = 0.5;      //!< device's physical damping b [N·s/m]
  double passivity_margin = 0.9;              //!< fraction of the passivity bound used [-], (0, 1]
  double max_force_n = 3.3;                   //!< device max force [N]
};

//! Outcome of one step.
enum class StepStatus : std::uint8_t { ok, restored };

//! One tool-triangle contact of this tick: where the coupling force enters the tissue.
struct ToolContact {
  std::uint32_t triangle = 0;
  float w[3] = {0, 0, 0};  //!< share of the tissue force per triangle vertex [-]
};

//! A pathology vertex against a cavity triangle (candidate found by the broad phase this tick).
struct PathologyPair {
  std::uint32_t node = 0;
  std::uint32_t triangle = 0;
};

//! An active pathology contact of this substep: pair i's vertex is `depth_m` behind its face.
struct PairContact {
  std::uint32_t pair = 0;  //!< index into StepWork::pathology_pairs
  float depth_m = 0.0f;    //!< penetration along the face normal [m], (0, kPathologyMaxDepth)
  float n[3] = {0, 0, 0};  //!< face unit normal (fluid -> tissue)
  float w[3] = {0, 0, 0};  //!< barycentric weights of the closest point on the face
};

//! Wall-clock time per phase, summed over calls [s] (filled only when step() is given a profile).
struct StepProfile {
  double springs_s = 0.0;      //!< spring and dashpot forces
  double pressure_s = 0.0;     //!< cavity pressure load
  double collisions_s = 0.0;   //!< BVH refit, broad and narrow phase, proxy, contact forces
  double integration_s = 0.0;  //!< velocity/position update, explosion check, good-state copy
  std::size_t ticks = 0;
  std::size_t substeps = 0;
};

//! Per-tick scratch of the contact phases (physics/contact.cpp), sized once by make_state() so the
//! tick never allocates. Nothing outside the contact phases reads or writes it, and nothing in it
//! means anything between ticks except the stamps: each phase leaves it as the next one expects
//! (node_weight all zero, every triangle_stamp below stamp). Sizes: c = kMaxToolContacts, n nodes,
//! t triangles.
struct ContactScratch {
  std::vector<std::uint32_t> query;  //!< one BVH query's triangles, c
  std::vector<std::uint32_t>
      candidates;  //!< the tool's broad-phase triangles this tick, c (State::tool_candidate_count used)
  std::vector<std::uint32_t> triangle_stamp;  //!< per triangle the last stamp that took it as a candidate, t
  std::uint32_t stamp = 0;                    //!< this tick's stamp (all of triangle_stamp is below it)
  std::vector<Vec3> centre_m;                 //!< per candidate: triangle centroid [m], c
  std::vector<Vec3> normal;                   //!< per candidate: unit normal, fluid -> tissue [-], c
  std::vector<double> reach_m;                //!< per candidate: centroid to farthest vertex [m], c
  std::vector<std::uint32_t> fluid_mask;      //!< per candidate: bit k set when shape k belongs on its fluid side, c
  std::vector<float> node_weight;             //!< summed contact weight per node [-], n; zero between uses
  std::vector<PairContact> pair_contacts;     //!< active pathology contacts of one substep, kMaxPathologyPairs
  std::vector<std::uint32_t>
      fused_stamp;  //!< per triangle: fused_mark when a fused neighbour of the node paired now, t
  std::vector<std::uint32_t> fused_subtree_stamp;  //!< per BVH node: fused_mark when all fused for that node, bvh
  std::vector<PathologyPair> old_pairs;            //!< one slice's pairs before it is re-paired, kPairsPerSlice
  std::uint32_t fused_mark = 0;  //!< the node being paired's mark (all of fused_stamp is at or below it)
};

//! Working data carried from tick to tick: what step() and the contact phases remember to skip work
//! (refits, re-pairing) or to undo a tick. Private to physics: callers neither read nor write it;
//! State::set_position/set_velocity keep it consistent when a node is moved by hand.
struct StepWork {
  std::vector<float> good_x;     //!< positions at the start of the tick (last good state) [m], 4n
  std::vector<float> good_v;     //!< velocities at the start of the tick [m/s], 4n
  bool forces_valid = false;     //!< State::f holds the forces at State::x (velocity Verlet reuses them)
  std::vector<Box> bvh_boxes;    //!< one box per Model::bvh node, grown by kBvhMargin at bvh_ref_x [m]
  std::vector<float> bvh_ref_x;  //!< positions of the collision nodes when the boxes were refit [m], 4n
  bool bvh_fresh = false;        //!< the boxes hold every collision node within kBvhMargin of bvh_ref_x
  std::array<PathologyPair, kMaxPathologyPairs> pathology_pairs{};  //!< slice k: [k * kPairsPerSlice, + count)
  std::array<std::size_t, kPathologySlices> slice_pair_count{};     //!< pairs held per slice
  //! [m] 4n: a wall node's position when the wall's pair epoch began, a pathology vertex's when it
  //! was last paired (drift is measured from these)
  std::vector<float> pair_ref_x;
  std::uint64_t pair_epoch = 0;                               //!< the wall's pair epochs begun so far (0: none yet)
  std::array<std::uint64_t, kPathologySlices> slice_epoch{};  //!< epoch each slice was paired in (~0: never)
  int rest_ticks = 0;                                         //!< awake ticks at rest in a row
  double rest_pressure_ref_pa = 0.0;  //!< pressure when the rest ticks began / the scene fell asleep [Pa]
};

//! Mutable state (MuJoCo's mjData), in four public parts and the private working data. Sizes:
//! n = model.node_count(); x, v and f hold 4 floats (x, y, z, 0) per node.
struct State {
  // Inputs: set by the caller before step(), read by it.
  double cavity_pressure_pa = 0.0;  //!< distension pressure on the pressure triangles [Pa]
  ToolInput tool{};                 //!< instrument pose, shapes and velocity this tick
  HapticParams haptic{};            //!< coupling and device limits

  // Dynamic state: advanced by step(); set a node by hand only through set_position/set_velocity.
  std::vector<float> x;  //!< positions [m], 4n
  std::vector<float> v;  //!< velocities [m/s], 4n
  std::vector<float> f;  //!< forces of the last evaluation [N], 4n

  // Outputs: written by step() every tick.
  Vec3 device_force_n = Vec3::Zero();            //!< force to send to the device [N], finite and clamped
  Vec3 proxy_position_m = Vec3::Zero();          //!< god-object position of the tool frame origin [m]
  Vec3 proxy_tick_m = Vec3::Zero();              //!< proxy as placed at the start of the tick [m]
  Vec3 contact_origin_m = Vec3::Zero();          //!< weighted contact point at the start of the tick [m]
  Vec3 coupling_damping_force_n = Vec3::Zero();  //!< B (proxy velocity - device velocity) this tick [N]
  Vec3 tissue_force_n = Vec3::Zero();            //!< force the tool applies to the tissue this tick [N]
  double coupling_stiffness_used_n_per_m = 0.0;  //!< K after the passivity and model limits [N/m]
  bool proxy_valid = false;                      //!< proxy_position_m was placed (the tool is active)
  bool in_contact = false;                       //!< the tool touches tissue: tool_contacts share its force
  std::array<ToolContact, kMaxToolContacts> tool_contacts{};  //!< this tick's contact triangles
  std::size_t tool_contact_count = 0;                         //!< used entries of tool_contacts
  std::size_t tool_candidate_count = 0;                       //!< triangles the tool's broad phase kept this tick
  int proxy_sweeps = 0;                                       //!< god-object sweeps this tick
  std::size_t pathology_pair_count = 0;                       //!< pathology pairs held, summed over the slices
  //! Share of the contact loads the tissue takes (the tool's force and the pathology penalty) [-],
  //! (0, 1]: a restored tick cuts it to a quarter and each good tick grows it back by kLoadRecovery,
  //! so a load that broke a tick is applied gradually instead of failing the same way every tick
  //! (the device still feels the full coupling force).
  double contact_load_scale = 1.0;
  bool asleep = false;  //!< at rest: ticks skip the integration (SolverOptions::sleep_speed_m_s)

  // Counters: totals since make_state().
  double time_s = 0.0;                    //!< simulated time [s]
  std::uint64_t ticks = 0;                //!< step() calls that advanced
  std::uint64_t blowups = 0;              //!< explosions detected and undone
  std::uint64_t dropped_contacts = 0;     //!< candidates beyond the fixed capacities
  std::uint64_t proxy_unsettled = 0;      //!< ticks whose god-object did not settle (kept the last proxy)
  std::uint64_t bvh_refits = 0;           //!< BVH refits (most ticks need none)
  std::uint64_t pair_slice_updates = 0;   //!< pathology slices re-paired (none while nothing moves)
  std::uint64_t pair_vertex_updates = 0;  //!< pathology vertices re-paired (those that moved, or all in a wall epoch)
  std::uint64_t asleep_ticks = 0;         //!< ticks spent asleep
  std::uint64_t sleeps = 0;               //!< times the scene fell asleep

  // Private working data: physics' own (see StepWork and ContactScratch).
  StepWork work;
  ContactScratch scratch;

  std::size_t node_count() const { return x.size() / 4; }
  Vec3 position(std::size_t i) const { return {x[4 * i], x[4 * i + 1], x[4 * i + 2]}; }
  Vec3 velocity(std::size_t i) const { return {v[4 * i], v[4 * i + 1], v[4 * i + 2]}; }
  void set_position(std::size_t i, const Vec3& p);
  void set_velocity(std::size_t i, const Vec3& u);
  //! Ends a sleep, or a run of rest ticks toward one.
  void wake() {
    asleep = false;
    work.rest_ticks = 0;
  }
};

//! A state at the model's rest shape, at rest, with every buffer sized for the session.
State make_state(const Model& model);

}  // namespace hysim::physics
