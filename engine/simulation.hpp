// The deterministic core of a session: scene, physics, scope, distension and metrics advanced one
// fixed tick at a time from recorded-able inputs only (never wall-clock time), so a replay of the
// same inputs reproduces every state hash bit for bit. Sized at load; tick() never allocates.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "engine/bleeding.hpp"
#include "engine/distension.hpp"
#include "engine/fluid_monitor.hpp"
#include "engine/metrics.hpp"
#include "engine/resection.hpp"
#include "engine/scope.hpp"
#include "haptics/sample.hpp"
#include "pathology/mesh.hpp"
#include "pathology/mesh_query.hpp"
#include "physics/model.hpp"
#include "physics/state.hpp"
#include "scenarios/case.hpp"

namespace hysim::engine {

// The scope and the wall (docs/session.md, "The scope and the wall"). The commanded tip past the
// god-object proxy is how far the hand has pushed into tissue that held the tip; the coupling turns
// it into K = 600 N/m times that depth (physics::HapticParams), 2.5 N (the metric's perforation
// risk) at 4.2 mm, 3.3 N (the device limit) at 5.5 mm.
//! A rate-driven scope (keyboard, SpaceMouse, tour) is stopped this far past the proxy: 3.0 N [m].
inline constexpr double kRateWallLeadM = 5.0e-3;
//! A rate-driven scope's shaft may lie this far outside the cavity at rest (the distended cavity
//! is wider than the rest mesh, and the sheath indents the wall); a motion taking it farther stops [m].
inline constexpr double kShaftWallAllowanceM = 6.0e-3;
//! Perforation: the commanded tip held deeper than this past the proxy against the wall [m]: as
//! far as the thinnest uterine wall is thick (6-20 mm, mean 11-14 mm at the fundus), and 3.6 N of
//! coupling, past what the device can render (3.3 N).
inline constexpr double kPerforationDepthM = 6.0e-3;
//! ... for at least this long [s] (a knock or a god-object jump is no perforation).
inline constexpr double kPerforationHoldS = 0.1;
//! Scope perforations kept per session (one per push; a push ends when the depth falls below half).
inline constexpr std::size_t kMaxScopePerforations = 16;

//! A point the trainee should find (tubal ostium, pathology).
struct SceneTarget {
  std::string name;  //!< e.g. "left-ostium", "polyp-1 (fundus)"
  Vec3 position_m{0, 0, 0};
  Vec3 outward{0, 0, 0};  //!< unit axis of a pathology (into the cavity); zero for landmarks
};

//! Everything a session simulates, built once at load (engine/scene_setup.hpp).
struct SessionScene {
  pathology::TriangleMesh mesh;               //!< the fused scene [m], outward CCW, tissue labels
  std::vector<std::uint8_t> cavity_triangle;  //!< 1: triangle of the cavity surface (coverage)
  physics::Model model;                       //!< nodes [0, mesh.vertex_count()) are the mesh vertices
  std::vector<SceneTarget> targets;
  ScopeConfig scope;                   //!< fulcrum at the external os, entry axis, anterior
  std::string summary;                 //!< one line per pathology, for reports
  std::optional<Resection> resection;  //!< a resect case: its bodies, instruments and chips
};

//! Per-tick inputs, one sample per device role; exactly what a recording stores.
struct TickInputs {
  haptics::DeviceSample endoscope;   //!< drives the scope (rates or absolute pose) and the valves
  haptics::DeviceSample instrument;  //!< gripper and instrument extension (may be disconnected)
};

struct SimulationOptions {
  double tick_s = 1.0e-3;               //!< fixed tick [s], 0.25e-3 .. 2e-3
  bool scope_absolute = false;          //!< endoscope input is an absolute pose (haptic device)
  double initial_pressure_mmhg = 80.0;  //!< distension at the start [mmHg]
  double scope_radius_m = 1.75e-3;      //!< outer sheath radius (3.5 mm office hysteroscope) [m]
  double instrument_radius_m = 0.8e-3;  //!< working-channel instrument (5 Fr) [m]
  physics::HapticParams haptic{};       //!< device coupling limits (from the device spec)
  MetricsConfig metrics{};
  bool physics_sleep = true;  //!< an untouched scene at rest skips its integration (docs/physics.md, sleep)
  bool resect = false;        //!< the case's task is resection: pathologies are bodies a cut can reduce
  scenarios::Energy energy =
      scenarios::Energy::monopolar;  //!< the current the loop cuts with (the case sets it; cold: none)
  scenarios::FluidSpec fluid{};      //!< medium, mean arterial pressure, deficit limits
  std::uint64_t seed = 0;            //!< the session's seed: the bleeders a cut opens are drawn from it
  BleedingConfig bleeding{};         //!< how cut tissue bleeds and clouds the view (a resect case)
  //! What a perforation (the scope's or a cut's) does: ends the procedure, or the session goes on.
  scenarios::OnPerforation on_perforation = scenarios::OnPerforation::end;
};

//! A chip or free piece of a resection as the view draws it.
struct SnapshotChip {
  float centre_m[3] = {0.0f, 0.0f, 0.0f};  //!< [m]
  float radius_m = 0.0f;                   //!< of the sphere of its volume [m]
  bool myoma = false;                      //!< myoma tissue (else polyp)
};

//! Blood near a bleeder, as the view draws it (the densest plumes).
struct SnapshotPlume {
  float centre_m[3] = {0.0f, 0.0f, 0.0f};  //!< [m]
  float radius_m = 0.0f;                   //!< [m]
  float fraction = 0.0f;                   //!< blood volume fraction in it, over the mixed fluid [-]
};
inline constexpr std::size_t kDrawnPlumes = 8;

//! What the render thread needs of one tick: sized at load, copied without allocation.
struct Snapshot {
  std::uint64_t tick = 0;
  std::vector<float> positions_m;  //!< 3 per mesh vertex [m]
  ScopePose pose;
  double pressure_pa = 0.0;
  double force_n = 0.0;  //!< magnitude of the force on the instrument [N]
  double time_s = 0.0;
  // Resection (a resect case): what the HUD shows.
  bool resect = false;
  Instrument instrument = Instrument::loop_electrode;
  bool pedal = false;
  bool coag = false;  //!< the coagulation current is on
  bool grasp = false;
  double extension_m = 0.0;       //!< the instrument ahead of the lens [m] (every session)
  double gripper = 0.0;           //!< the instrument's jaws: 0 open .. 1 closed (every session; a resection's grasper)
  double removed_fraction = 0.0;  //!< of all the pathology, by volume [-]
  std::uint32_t chips_left = 0;
  std::vector<SnapshotChip> chips;  //!< kMaxChips for a resect case (sized at load); the first chip_count hold
  std::uint32_t chip_count = 0;
  double perforation_t_s = -1.0;      //!< when the first perforation (scope or cut) happened [s]; negative: none
  bool perforation_by_scope = false;  //!< that first perforation was the scope's (else a cut's)
  bool perforation_stop = false;      //!< a perforation ended the procedure ([task] on_perforation = "end")
  double wall_penetration_m = 0.0;    //!< commanded tip past the proxy against the wall [m] (a warning)
  // The fluid monitor: what the HUD shows of the deficit against the case's levels.
  scenarios::Medium medium = scenarios::Medium::saline;
  double deficit_ml = 0.0, warning_ml = 0.0, stop_ml = 0.0;  //!< [mL]
  bool fluid_stopped = false;                                //!< the stop level was passed
  // Bleeding (a resect case): the blood in the fluid, for the view and the HUD.
  double blood_fraction = 0.0;  //!< blood volume fraction of the mixed cavity fluid [-]
  float blood_extinction_per_m = 0.0f;
  std::array<SnapshotPlume, kDrawnPlumes> plumes{};
  std::uint32_t plume_count = 0;
  std::uint32_t bleeders_open = 0, bleeders_flowing = 0;
  double view_transmittance = 1.0;  //!< light left 10 mm along the optical axis [-]
};

class Simulation {
 public:
  Simulation(SessionScene scene, const SimulationOptions& options);

  //! One tick: inputs -> scope state -> tool contact and physics step -> distension -> metrics.
  void tick(const TickInputs& inputs);

  //! 64-bit hash of the whole simulation state (physics x, v; scope; distension; tick count).
  std::uint64_t state_hash() const;
  //! Copies the current state into a preallocated snapshot.
  void fill_snapshot(Snapshot& snapshot) const;
  Snapshot make_snapshot() const;

  //! Force for the device [N]: finite, limited by the passivity bound and max force (physics).
  Vec3 device_force_n() const { return state_.device_force_n; }
  std::uint64_t ticks() const { return ticks_; }
  double time_s() const { return static_cast<double>(ticks_) * options_.tick_s; }
  const SessionScene& scene() const { return scene_; }
  const physics::State& state() const { return state_; }
  const ScopeState& scope_state() const { return scope_state_; }
  const ScopePose& scope_pose_now() const { return pose_; }
  const Distension& distension() const { return distension_; }
  const FluidMonitor& fluid_monitor() const { return fluid_monitor_; }
  //! The procedure has ended by a rule of the case (the fluid deficit passed its stop level, or a
  //! perforation with [task] on_perforation = "end").
  bool stopped() const { return fluid_monitor_.stop() || perforation_stop(); }
  //! A perforation ended the procedure.
  bool perforation_stop() const {
    return options_.on_perforation == scenarios::OnPerforation::end && perforation_t_s() >= 0.0;
  }
  //! When the scope was pushed through the wall [s], in order (kPerforationDepthM, kPerforationHoldS).
  std::span<const double> scope_perforations_t_s() const {
    return {scope_perforation_t_s_.data(), scope_perforations_};
  }
  //! When the first perforation, the scope's or a cut's, happened [s]; negative: none.
  double perforation_t_s() const;
  //! How far the commanded tip is past the proxy against the wall this tick [m]; 0 off the wall.
  double wall_penetration_m() const { return wall_penetration_m_; }
  //! The bleeding of a resect case; null otherwise.
  const Bleeding* bleeding() const { return bleeding_ ? &*bleeding_ : nullptr; }
  const MetricsRecorder& metrics() const { return metrics_; }
  //! The resection of a resect case; null otherwise.
  const Resection* resection() const { return scene_.resection ? &*scene_.resection : nullptr; }
  MetricsRecorder& metrics() { return metrics_; }
  const SimulationOptions& options() const { return options_; }

 private:
  //! Adds the pull of what the grasper holds on its base to the device force (see Resection::held_force_n).
  void add_held_force();
  //! A rate-driven scope stopped by the wall: the tip kept within kRateWallLeadM of the proxy, and a
  //! motion that takes the shaft farther outside the cavity undone (`before`: the state a tick ago).
  void stop_at_wall(const ScopeState& before);
  //! How far the shaft between the internal os and the tip lies outside the rest cavity past
  //! kShaftWallAllowanceM [m]; 0 inside.
  double shaft_excess_m(const ScopeState& s) const;
  //! The proxy that lost the wall: a god-object that let go of a wall it was pressed against while the
  //! tip is still past where the wall held it. Latched until the tip comes back; a rate-driven scope
  //! is put back in front of the wall at once.
  void hold_lost_wall(const ScopePose& commanded, bool wall_contact);
  //! The commanded tip's depth past the proxy against the wall, and a perforation when it is held.
  void observe_wall(const ScopePose& commanded, bool wall_contact);
  void bleed(const ResectionTickInput& in);
  void fill_blood(Snapshot& s) const;
  SessionScene scene_;
  SimulationOptions options_;
  physics::State state_;
  ScopeState scope_state_;
  ScopePose pose_;
  Distension distension_;
  FluidMonitor fluid_monitor_;
  std::optional<Bleeding> bleeding_;
  MetricsRecorder metrics_;
  Vec3 previous_tip_m_{0, 0, 0};
  bool was_contact_ = false;                         //!< the tool touched tissue last tick
  bool wedged_ = false;                              //!< the god-object did not settle last tick (it kept its place)
  std::uint64_t unsettled_seen_ = 0;                 //!< physics::State::proxy_unsettled as of the last tick
  bool popped_ = false;                              //!< the proxy lost the wall and the tip is still past it
  bool held_wall_ = false;                           //!< held_m_ was against the wall (not a pathology)
  Vec3 held_m_{0, 0, 0};                             //!< the proxy at the last tick the tissue held the tip [m]
  Vec3 push_dir_{0, 0, 0};                           //!< unit, from held_m_ to the commanded tip then (into the tissue)
  std::optional<pathology::MeshQuery> rest_cavity_;  //!< a rate-driven session's scene at rest (the shaft's test)
  double wall_penetration_m_ = 0.0;
  std::uint64_t deep_ticks_ = 0;  //!< consecutive ticks deeper than kPerforationDepthM
  bool deep_armed_ = true;        //!< a new push may perforate (the depth fell below half since the last)
  std::array<double, kMaxScopePerforations> scope_perforation_t_s_{};
  std::size_t scope_perforations_ = 0;
  std::uint64_t ticks_ = 0;
};

//! Names of the scene's targets, for the metrics recorder.
std::vector<std::string> target_names(const SessionScene& scene);

}  // namespace hysim::engine
