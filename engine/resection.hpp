// Operative hysteroscopy in a session: the instruments of the working channel (loop electrode,
// cold loop, grasper), every pathology as a body a cut can reduce (its tissue in a cut grid, held to
// the wall by its base, free once cut off), the chips the loop makes, and what the report says of
// it. Sized at load; tick() allocates nothing. docs/resection.md.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "base/expected.hpp"
#include "engine/scope.hpp"
#include "haptics/sample.hpp"
#include "pathology/designer.hpp"
#include "pathology/fusion.hpp"
#include "pathology/mesh.hpp"
#include "physics/cut_volume.hpp"
#include "physics/model.hpp"
#include "physics/state.hpp"

namespace hysim::engine {

//! The instrument on the working channel; the switch button cycles them in this order.
enum class Instrument : std::uint8_t { loop_electrode, cold_loop, grasper };
inline constexpr int kInstrumentCount = 3;
const char* to_string(Instrument instrument);

//! Instrument controls in a device sample (docs/haptics.md): gripper = extension 0..1.
inline constexpr std::uint32_t kCutPedalBit = 1u << 2;
inline constexpr std::uint32_t kGraspBit = 1u << 3;
inline constexpr std::uint32_t kSwitchBit = 1u << 4;
//! The coagulation pedal: the loop electrode's coagulating current (seals bleeders, cuts nothing).
inline constexpr std::uint32_t kCoagPedalBit = 1u << 5;

//! The tissue a cut opened vessels in (engine/bleeding.hpp says how each bleeds).
enum class VascularTissue : std::uint8_t { endometrium, myometrium, stalk };
inline constexpr std::size_t kVascularTissueCount = 3;
const char* to_string(VascularTissue tissue);
//! What one tick's cut of one body reached of a vascular tissue.
struct CutWound {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  //!< centre of the cells cut [m]
  VascularTissue tissue = VascularTissue::endometrium;
  double volume_m3 = 0.0;
};
inline constexpr std::size_t kMaxWoundsPerTick = 16;

struct ResectionConfig {
  double loop_radius_m = 2.2e-3;                 //!< wire loop radius (a 4.4 mm loop, as drawn) [m]
  double wire_radius_m = 0.18e-3;                //!< [m]
  double channel_offset_m = 2.4e-3;              //!< working channel below the shaft axis (image down) [m]
  double loop_ahead_m = 3.0e-3;                  //!< loop centre ahead of the instrument stem's end [m]
  double cell_m = 0.5e-3;                        //!< cut grid cell [m]
  double serosa_margin_m = 1.0e-3;               //!< a cut this close to the serosa is a perforation [m]
  double grasp_reach_m = 3.0e-3;                 //!< the grasper takes what is this close to its jaws [m]
  double jaw_length_m = 2.8e-3;                  //!< grasper jaws ahead of the stem's end [m]
  double chip_drift_m_per_s = 0.010;             //!< chip speed toward the sheath at full outflow [m/s]
  double chip_hold_off_m = 4.0e-3;               //!< chips gather this far ahead of the sheath [m]
  double polyp_tear_force_n = 1.5;               //!< pull at which a grasped polyp's base tears [N]
  double grasp_stiffness_n_per_m = 400.0;        //!< grasper to the grasped point [N/m]
  double myoma_base_stiffness_n_per_m = 2000.0;  //!< myoma held by its base: 0.5 mm a newton [N/m]
  double polyp_base_stiffness_n_per_m = 1000.0;  //!< a polyp gives 1 mm a newton on its stalk [N/m]
  double fluid_drag_n_s_per_m = 0.05;            //!< a free body's drag in the distension fluid [N·s/m]
  double stalk_fraction = 0.3;                   //!< a polyp's tissue this low (of its height) is its stalk [-]
  bool electrode = true;  //!< the case has current (monopolar or bipolar); false: the cold loop and grasper only
};

//! One pathology as a body that can be cut (the myoma or polyp of the scene, by index).
struct CutBody {
  pathology::PathologyType type = pathology::PathologyType::myoma;
  int figo = 0;                   //!< myoma FIGO type (0, 1, 2); -1 for a polyp
  bool pedunculated = false;      //!< on a stalk (FIGO 0 myoma or pedunculated polyp)
  std::string name;               //!< "myoma 1 (fundus)"
  physics::CutGrid grid;          //!< its tissue and the wall under it, frame at its base point
  double target_fraction = 0.95;  //!< removed fraction that completes it (FIGO 2: 0.80)
  double height_m = 0.0;          //!< top of its tissue above the base plane at load (grid frame z) [m]
  // Its surface: mesh vertices [first, first + count) with their positions in the grid frame at
  // rest (moved onto what remains when a cut exposes them).
  std::uint32_t first_vertex = 0, vertex_count = 0;
  std::vector<Eigen::Vector3d> vertex_local_m;
  std::vector<std::uint8_t> vertex_exposed;   //!< 1: moved by a cut
  std::vector<std::uint8_t> vertex_anchored;  //!< 1: sprung to the wall (its rim): never moved by a cut
  std::uint8_t surface_group = 0;             //!< physics triangle group of its surface
  // Body state: rotation vector and offset about its base point (rest: zero).
  Eigen::Vector3d pivot_m = Eigen::Vector3d::Zero();  //!< base point (world, at rest) [m]
  Eigen::Vector3d offset_m = Eigen::Vector3d::Zero(), velocity_m_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d rotation_rad = Eigen::Vector3d::Zero(), angular_velocity_rad_s = Eigen::Vector3d::Zero();
  double mass_kg = 1e-3, inertia_kg_m2 = 1e-9, base_stiffness_n_per_m = 1000.0;
  bool attached = true;                                     //!< held by its base (else its free piece is a Chip)
  bool grasped = false;                                     //!< held in the grasper while still on its base
  bool out = false;                                         //!< its free piece was taken out through the cervix
  bool peduncle_cut = false;                                //!< cut off (or torn) from its base
  double detached_t_s = -1.0;                               //!< when it came free [s]
  int severed_k = -1;                                       //!< the grid layer it came free at
  Eigen::Vector3d grasp_local_m = Eigen::Vector3d::Zero();  //!< grasped point, grid frame
  double removed_fraction() const;
  double residual_base_m3() const;
  //! How far what is left on the wall stands above the base plane (the stalk left) [m].
  double residual_height_m() const;
  //! Rest-world position of a current world point, and the reverse.
  Eigen::Vector3d to_rest(const Eigen::Vector3d& world_m) const;
  Eigen::Vector3d to_current(const Eigen::Vector3d& rest_m) const;
  Eigen::Matrix3d rotation() const;
};

//! A strip cut off by the loop, or a whole piece of a pathology come free of its base (a polyp
//! cut or torn off, a myoma cut through its peduncle), floating in the distension fluid.
struct Chip {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  //!< its centre [m]
  double volume_m3 = 0.0;
  double radius_m = 0.0;  //!< of the sphere of its volume [m]
  bool grasped = false;
  std::uint8_t piece_of = 0xff;  //!< the body it is the free piece of; 0xff: a strip
};
inline constexpr std::uint8_t kStripChip = 0xff;
inline constexpr std::size_t kMaxChips = 512;

enum class ComplicationKind : std::uint8_t { perforation, myoma_detached };
const char* to_string(ComplicationKind kind);
struct Complication {
  ComplicationKind kind = ComplicationKind::perforation;
  double t_s = 0.0;
  std::uint8_t body = 0;
};
inline constexpr std::size_t kMaxComplications = 64;

//! What the session's tick gives the resection each tick.
struct ResectionReport;
struct ReportedComplication;

struct ResectionTickInput {
  std::uint32_t buttons = 0;  //!< instrument buttons (kCutPedalBit, kGraspBit, kSwitchBit)
  bool controls = false;      //!< the instrument sample carried controls this tick
  ScopePose pose;             //!< the scope as placed (the proxy), this tick
  double insertion_m = 0.0;   //!< tip depth past the fulcrum [m]
  double extension_m = 0.0;   //!< instrument ahead of the lens [m]
  double outflow = 0.0;       //!< outflow valve 0..1
  double t_s = 0.0;
  double dt_s = 1e-3;
};

//! The session's resection: bodies, instruments, chips, counters. Everything sized at load.
class Resection {
 public:
  //! Builds a body for every pathology of the scene; the mesh and model are the session's. An
  //! error (bad_input) names a pathology whose cut volume cannot be built.
  static Expected<Resection> build(const pathology::TriangleMesh& mesh, const physics::Model& model,
                                   const std::vector<pathology::FusedPathology>& pathologies,
                                   const std::vector<std::string>& names, double internal_os_insertion_m,
                                   const ResectionConfig& config = {});

  //! Moves the bodies under the last tick's contact and the grasper, and puts their surfaces in
  //! the physics state (before physics::step).
  void before_step(const ResectionTickInput& in, const physics::Model& model, physics::State& state);
  //! Cuts, grasps and counts with the scope as placed by this tick's step.
  void after_step(const ResectionTickInput& in, physics::State& state);

  //! The tool shapes of the instrument, in the tool frame (x right, y up, z along the shaft), for
  //! the physics contact: the stem, and the loop or the jaws unless the current cuts.
  int instrument_shapes(double extension_m, physics::Capsule* out, int capacity) const;

  //! The loop electrode's pose (world) for a scope pose and extension.
  physics::LoopPose loop_pose(const ScopePose& pose, double extension_m) const;
  Eigen::Vector3d jaw_point(const ScopePose& pose, double extension_m) const;

  Instrument instrument() const { return instrument_; }
  bool pedal() const { return pedal_; }
  bool grasp_closed() const { return grasp_; }
  bool cutting() const { return pedal_ && instrument_ == Instrument::loop_electrode; }
  //! The coagulation pedal on the loop electrode (and not the cut pedal): current that seals.
  bool coagulating() const { return coag_ && !pedal_ && instrument_ == Instrument::loop_electrode; }
  //! The vascular tissue this tick's cuts reached (engine/bleeding.hpp opens bleeders on them).
  std::span<const CutWound> wounds() const { return {wounds_.data(), wound_count_}; }
  const std::vector<CutBody>& bodies() const { return bodies_; }
  std::span<const Chip> chips() const { return {chips_.data(), chip_count_}; }
  std::span<const Complication> complications() const { return {complications_.data(), complication_count_}; }
  std::uint32_t cuts() const { return cuts_; }
  std::uint32_t perforations() const { return perforations_; }
  std::uint32_t chips_out() const { return chips_out_; }
  //! Chips and free pieces still in the cavity.
  std::uint32_t chips_left() const;
  double healthy_removed_m3() const;
  //! Area of the wound in the wall, where venous sinuses are open: one cell face per wall cell cut
  //! away, so it grows with the breadth and the depth of the breach [m^2].
  double opened_area_m2() const;
  double removed_volume_m3() const;
  double time_to_complete_s() const { return complete_t_s_; }
  const ResectionConfig& config() const { return config_; }
  //! The pull on the instrument (and so on the device) of what the grasper holds on its base: a
  //! polyp being extruded, until it tears [N]. Zero when nothing is held on a base.
  const Eigen::Vector3d& held_force_n() const { return held_force_n_; }
  //! The report's resection section and complications (chips left at the end count as one).
  void fill_report(ResectionReport& report, std::vector<ReportedComplication>& complications, double end_t_s) const;
  //! Folds the resection state into a hash (cells, bodies, chips, instrument, counters).
  std::uint64_t hash(std::uint64_t seed) const;

 private:
  void read_controls(const ResectionTickInput& in);
  void move_bodies(const ResectionTickInput& in, const physics::Model& model, const physics::State& state);
  void place_surfaces(physics::State& state);
  void cut(const ResectionTickInput& in);
  void expose_vertices(CutBody& body, const physics::CutSweep& sweep);
  void check_severed(CutBody& body, double t_s);
  //! The body comes free above layer k: that part becomes a floating piece (in the jaws when
  //! `held`), the surface settles onto the wound bed.
  void detach(CutBody& body, int k, double t_s, bool held);
  void settle_surface(CutBody& body);
  void end_stroke(double t_s);
  void grasp_and_extract(const ResectionTickInput& in);
  void drift_chips(const ResectionTickInput& in);
  void note(ComplicationKind kind, double t_s, std::size_t body);
  void add_wound(const CutBody& body, const physics::CutSweep& sweep, bool wall);
  void check_complete(double t_s);

  ResectionConfig config_;
  std::vector<CutBody> bodies_;
  std::array<Chip, kMaxChips> chips_{};
  std::size_t chip_count_ = 0;
  std::array<Complication, kMaxComplications> complications_{};
  std::size_t complication_count_ = 0;
  Instrument instrument_ = Instrument::loop_electrode;
  bool pedal_ = false, grasp_ = false, switch_down_ = false, coag_ = false;
  std::array<CutWound, kMaxWoundsPerTick> wounds_{};
  std::size_t wound_count_ = 0;
  bool have_loop_ = false;
  physics::LoopPose last_loop_;
  // The stroke in progress (pedal held): what it removed, for its chip.
  std::uint32_t stroke_cells_ = 0;
  Eigen::Vector3d stroke_sum_m_ = Eigen::Vector3d::Zero();
  bool stroke_perforated_ = false;
  std::uint32_t cuts_ = 0, perforations_ = 0, chips_out_ = 0;
  double internal_os_insertion_m_ = 0.03;
  double complete_t_s_ = -1.0;
  std::vector<std::uint8_t> dirty_;                         //!< per body: its surface must be put in the state
  Eigen::Vector3d held_force_n_ = Eigen::Vector3d::Zero();  //!< see held_force_n()
};

}  // namespace hysim::engine
