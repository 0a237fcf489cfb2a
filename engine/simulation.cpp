#include "engine/simulation.hpp"

#include <cmath>
#include <cstring>

#include "base/checksum.hpp"
#include "physics/step.hpp"

namespace hysim::engine {

std::vector<std::string> target_names(const SessionScene& scene) {
  std::vector<std::string> names;
  for (const auto& t : scene.targets) names.push_back(t.name);
  return names;
}

Simulation::Simulation(SessionScene scene, const SimulationOptions& options)
    : scene_(std::move(scene)),
      options_(options),
      state_(physics::make_state(scene_.model)),
      distension_(
          [&] {
            DistensionConfig d;
            d.mean_arterial_pressure_pa = physics::mmhg_to_pa(options.fluid.mean_arterial_pressure_mmhg);
            return d;
          }(),
          physics::mmhg_to_pa(options.initial_pressure_mmhg)),
      fluid_monitor_(options.fluid),
      metrics_(
          [&] {
            MetricsConfig m = options.metrics;
            m.tick_s = options.tick_s;
            return m;
          }(),
          target_names(scene_)) {
  if (scene_.resection) bleeding_.emplace(options_.bleeding, options_.seed);
  state_.haptic = options_.haptic;
  state_.cavity_pressure_pa = distension_.pressure_pa();
  // The scope starts at the isthmus (past the internal os), looking up the axis.
  scope_state_.insertion_m = scene_.scope.start_insertion_m;
  clamp_state(scene_.scope, scope_state_);
  pose_ = scope_pose(scene_.scope, scope_state_);
  previous_tip_m_ = pose_.tip_m;
  if (!options_.scope_absolute) rest_cavity_.emplace(scene_.mesh);
}

void Simulation::tick(const TickInputs& in) {
  const double dt = options_.tick_s;
  // Scope: rates (keyboard, SpaceMouse, tour) or an absolute pose (haptic device).
  if (in.endoscope.connected) {
    if (options_.scope_absolute)
      apply_absolute(scene_.scope, scope_state_, in.endoscope);
    else {
      const ScopeState before = scope_state_;
      apply_rates(scene_.scope, scope_state_, in.endoscope, dt);
      stop_at_wall(before);
    }
  }
  // The instrument's controls: its own device, or the endoscope's when one device serves both.
  const haptics::DeviceSample& controls = in.instrument.connected ? in.instrument : in.endoscope;
  if (scene_.resection) {
    // Resection: the gripper axis is the instrument's extension, 0 retracted .. 1 fully out.
    if (controls.connected && std::isfinite(controls.gripper))
      scope_state_.extension_m = std::clamp(controls.gripper, 0.0, 1.0) * scene_.scope.max_extension_m;
    scope_state_.gripper = 0.0;
    clamp_state(scene_.scope, scope_state_);
  } else if (in.instrument.connected) {
    if (std::isfinite(in.instrument.gripper)) scope_state_.gripper = std::clamp(in.instrument.gripper, 0.0, 1.0);
    const double z = in.instrument.position_m[2];
    if (std::isfinite(z)) scope_state_.extension_m = z;
    clamp_state(scene_.scope, scope_state_);
  }
  const ScopePose commanded = scope_pose(scene_.scope, scope_state_);
  ResectionTickInput cut_in;
  if (scene_.resection) {
    cut_in.buttons = controls.buttons;
    cut_in.controls = controls.connected;
    cut_in.pose = pose_;  // where the last tick placed the scope
    cut_in.insertion_m = scope_state_.insertion_m;
    cut_in.extension_m = scope_state_.extension_m;
    cut_in.outflow = in.endoscope.connected ? in.endoscope.outflow : 0.0;
    cut_in.t_s = time_s();
    cut_in.dt_s = dt;
    scene_.resection->before_step(cut_in, scene_.model, state_);
  }

  // The tool: the sheath's tip ball and the instrument ahead of the lens, in the tool frame (origin
  // at the lens, z along the shaft). The shaft behind the tip does not collide: the cervix holds it
  // as the fulcrum at the external os, and a straight rigid shaft in a tilted cavity that cannot
  // straighten pressed the walls at the 3.3 N limit through a whole tour (docs/session.md).
  physics::ToolInput& tool = state_.tool;
  tool.active = true;
  tool.shape_count = 0;
  tool.shapes[tool.shape_count++] = {Vec3::Zero(), Vec3::Zero(), options_.scope_radius_m};
  if (scene_.resection)
    tool.shape_count += static_cast<std::size_t>(
        scene_.resection->instrument_shapes(scope_state_.extension_m, tool.shapes.data() + tool.shape_count,
                                            static_cast<int>(tool.shapes.size() - tool.shape_count)));
  else if (scope_state_.extension_m > 1e-4)
    tool.shapes[tool.shape_count++] = {Vec3::Zero(), Vec3(0, 0, scope_state_.extension_m),
                                       options_.instrument_radius_m};
  const Vec3 z = commanded.shaft_dir, y = (commanded.up - commanded.up.dot(z) * z).normalized(), x = y.cross(z);
  tool.device_rotation.col(0) = x;
  tool.device_rotation.col(1) = y;
  tool.device_rotation.col(2) = z;
  tool.device_velocity_m_s = (commanded.tip_m - previous_tip_m_) / dt;
  tool.device_position_m = commanded.tip_m;
  previous_tip_m_ = commanded.tip_m;

  // Distension from the valves, then the physics tick under that pressure.
  const double inflow = in.endoscope.connected ? in.endoscope.inflow : 0.0;
  const double outflow = in.endoscope.connected ? in.endoscope.outflow : 0.0;
  const Resection* cutting = resection();
  const BloodSource blood = bleeding_ ? bleeding_->source(distension_.pressure_pa()) : BloodSource{};
  distension_.tick(inflow, outflow, dt, cutting ? cutting->opened_area_m2() : 0.0,
                   (cutting && cutting->perforations() > 0) || scope_perforations_ > 0, blood);
  if (bleeding_) bleeding_->flow(distension_, dt);
  state_.cavity_pressure_pa = distension_.pressure_pa();
  const physics::StepStatus stepped = physics::step(scene_.model, state_, dt);
  if (scene_.resection && stepped == physics::StepStatus::ok) add_held_force();

  // The camera rides on the god-object proxy: where the tissue stops the scope's tip, the view stops
  // too (the commanded pose may be inside the wall, which shows black backfaces). Where nothing
  // stops the tip, the proxy follows the commanded pose (docs/session.md, Design decisions).
  // A proxy that lost the wall holds the camera where the wall last held the tip.
  bool wall = false;
  for (std::size_t i = 0; i < state_.tool_contact_count; ++i)
    if (scene_.model.triangle_group[state_.tool_contacts[i].triangle] == 0) wall = true;
  hold_lost_wall(commanded, wall);
  pose_ = commanded;
  if (popped_)
    pose_.tip_m = held_m_;
  else if (state_.proxy_valid && state_.proxy_position_m.allFinite())
    pose_.tip_m = state_.proxy_position_m;
  if (scene_.resection) {
    cut_in.pose = pose_;
    scene_.resection->after_step(cut_in, state_);
    bleed(cut_in);
  }

  // Metrics: force on the wall (group 0) counts toward perforation risk; pushed on, it perforates.
  observe_wall(commanded, wall);
  metrics_.observe({.scope_tip_m = pose_.tip_m,
                    .view_dir = pose_.view_dir,
                    .image_up = pose_.up,
                    .anterior = scene_.scope.anterior,
                    .contact_force_n = state_.in_contact ? state_.device_force_n.norm() : 0.0,
                    .wall_contact = wall,
                    .inflow_m3_per_s = distension_.inflow_m3_per_s(),
                    .pressure_pa = distension_.pressure_pa(),
                    .removed_m3 = scene_.resection ? scene_.resection->removed_volume_m3() : 0.0,
                    .deficit_m3 = distension_.totals().deficit_m3()});
  ++ticks_;
  fluid_monitor_.observe(distension_, time_s());
}

void Simulation::stop_at_wall(const ScopeState& before) {
  if (!state_.proxy_valid || !state_.proxy_position_m.allFinite()) return;
  // The tip: a hand that pushes on is held on the sphere of kRateWallLeadM about the proxy, so it
  // can slide along the wall and back off but not go deeper (in free space the proxy is the last
  // tick's tip, a tick's motion away).
  const Vec3 tip = scope_pose(scene_.scope, scope_state_).tip_m;
  const Vec3 lead = tip - state_.proxy_position_m;
  if (lead.norm() > kRateWallLeadM)
    aim_tip(scene_.scope, scope_state_, state_.proxy_position_m + lead * (kRateWallLeadM / lead.norm()));
  const bool moved = scope_state_.insertion_m != before.insertion_m || scope_state_.pitch_rad != before.pitch_rad ||
                     scope_state_.yaw_rad != before.yaw_rad;
  if (!moved) return;
  const auto undo = [&] {
    scope_state_.insertion_m = before.insertion_m;
    scope_state_.pitch_rad = before.pitch_rad;
    scope_state_.yaw_rad = before.yaw_rad;
  };
  // A wedged tip (the god-object could not settle: it does not fit where it is pushed) goes no farther.
  if (wedged_ && (scope_pose(scene_.scope, scope_state_).tip_m - state_.proxy_position_m).norm() >
                     (scope_pose(scene_.scope, before).tip_m - state_.proxy_position_m).norm()) {
    undo();
    return;
  }
  // The shaft: a motion that takes it farther outside the cavity does not happen (roll, instrument
  // and gripper still do).
  if (!rest_cavity_) return;
  const double excess = shaft_excess_m(scope_state_);
  if (excess > 0.0 && excess > shaft_excess_m(before)) undo();
}

void Simulation::hold_lost_wall(const ScopePose& commanded, bool wall_contact) {
  // The god-object keeps its last place while it cannot settle (a tip wedged where it does not fit);
  // the tissue can close over that place, and once it settles the proxy takes the tissue's side and
  // follows the hand through the wall (docs/session.md, "The scope and the wall"). Seen here: the tool
  // touched tissue last tick and does not now, while the tip is still past where the wall held it.
  const Vec3& tip = commanded.tip_m;
  const double past = (tip - held_m_).dot(push_dir_);
  if (popped_) {
    if (past <= 0.0) popped_ = false;  // back on the fluid side of where the wall held it
  } else if (was_contact_ && !state_.in_contact && push_dir_.squaredNorm() > 0.0 &&
             past > 0.5 * options_.scope_radius_m) {
    popped_ = true;
  }
  // Where the wall held the tip: the last settled proxy in contact (a wedged one keeps a stale place).
  wedged_ = state_.proxy_unsettled != unsettled_seen_;
  unsettled_seen_ = state_.proxy_unsettled;
  if (state_.in_contact && !popped_ && !wedged_ && state_.proxy_valid && state_.proxy_position_m.allFinite()) {
    held_m_ = state_.proxy_position_m;
    held_wall_ = wall_contact;
    const Vec3 d = tip - held_m_;
    push_dir_ = d.norm() > 1e-6 ? Vec3(d / d.norm()) : Vec3::Zero();
  }
  was_contact_ = state_.in_contact;
  if (!popped_ || options_.scope_absolute) return;
  // A rate-driven scope goes back in front of the wall (a sheath radius short of where it held) and
  // the god-object starts afresh from there, on the fluid side.
  aim_tip(scene_.scope, scope_state_, held_m_ - options_.scope_radius_m * push_dir_);
  previous_tip_m_ = scope_pose(scene_.scope, scope_state_).tip_m;
  state_.proxy_valid = false;
}

double Simulation::shaft_excess_m(const ScopeState& s) const {
  // Four points of the shaft between the internal os and a sheath radius behind the tip (the tip
  // itself is the proxy's), against the cavity at rest: no allocation, four closest-point queries.
  const ScopeConfig& c = scene_.scope;
  const double from = std::max(0.0, c.start_insertion_m - kStartPastInternalOsM);
  const double to = s.insertion_m - options_.scope_radius_m;
  if (!(to > from)) return 0.0;
  const Vec3 dir = scope_pose(c, s).shaft_dir;
  double worst = 0.0;
  for (int k = 1; k <= 4; ++k) {
    const Vec3 x = c.fulcrum_m + (from + (to - from) * k / 4.0) * dir;
    worst = std::max(worst, rest_cavity_->closest(x).signed_distance_m - kShaftWallAllowanceM);
  }
  return worst;
}

void Simulation::observe_wall(const ScopePose& commanded, bool wall_contact) {
  // The commanded tip past the held proxy, against the wall only (a pathology pushed aside is not
  // the wall giving way). Deeper than kPerforationDepthM for kPerforationHoldS: a perforation, once
  // per push (re-armed when the depth falls below half of it).
  // A proxy that lost the wall: the depth past where the wall held it.
  const double depth = popped_ ? std::max(0.0, (commanded.tip_m - held_m_).dot(push_dir_))
                               : (commanded.tip_m - state_.proxy_position_m).norm();
  const bool against = popped_ ? held_wall_ : wall_contact && state_.proxy_valid;
  wall_penetration_m_ = against && std::isfinite(depth) ? depth : 0.0;
  if (wall_penetration_m_ <= kPerforationDepthM) {
    deep_ticks_ = 0;
    if (wall_penetration_m_ < 0.5 * kPerforationDepthM) deep_armed_ = true;
    return;
  }
  const auto hold_ticks = static_cast<std::uint64_t>(std::ceil(kPerforationHoldS / options_.tick_s - 1e-9));
  if (!deep_armed_ || ++deep_ticks_ < hold_ticks) return;
  deep_armed_ = false;
  if (scope_perforations_ < kMaxScopePerforations) scope_perforation_t_s_[scope_perforations_++] = time_s();
}

double Simulation::perforation_t_s() const {
  double first = scope_perforations_ > 0 ? scope_perforation_t_s_[0] : -1.0;
  if (const Resection* r = resection())
    for (const Complication& c : r->complications())
      if (c.kind == ComplicationKind::perforation) {
        if (first < 0.0 || c.t_s < first) first = c.t_s;
        break;
      }
  return first;
}

void Simulation::bleed(const ResectionTickInput& in) {
  // The bleeders this tick's cuts opened, what the coagulating loop sealed, and the view's clouding.
  const Resection& r = *scene_.resection;
  bleeding_->open(r.wounds(), in.t_s);
  if (r.coagulating()) {
    const physics::LoopPose loop = r.loop_pose(in.pose, in.extension_m);
    bleeding_->coagulate(loop.centre_m, loop.radius_m, in.dt_s, in.t_s);
  }
  bleeding_->observe_view(pose_.tip_m, pose_.view_dir, in.dt_s);
}

void Simulation::add_held_force() {
  // What the grasper holds on its base pulls the device back, within the device's limit like the
  // contact force; a tick the physics undid sends nothing (checked by the caller).
  const Vec3 held = scene_.resection->held_force_n();
  if (!held.allFinite() || held.squaredNorm() == 0.0) return;
  Vec3 f = state_.device_force_n + held;
  const double fmax = std::max(0.0, state_.haptic.max_force_n);
  if (f.norm() > fmax) f *= fmax / f.norm();
  state_.device_force_n = f;
}

std::uint64_t Simulation::state_hash() const {
  // Physics first (the bulk), then the small state, folded in order.
  const auto bytes = [](const auto& v) { return std::as_bytes(std::span(v.data(), v.size())); };
  std::uint64_t h = base::state_hash(bytes(state_.x));
  const std::uint64_t hv = base::state_hash(bytes(state_.v));
  const double small[] = {scope_state_.insertion_m,  scope_state_.pitch_rad,      scope_state_.yaw_rad,
                          scope_state_.roll_rad,     scope_state_.extension_m,    scope_state_.gripper,
                          distension_.pressure_pa(), static_cast<double>(ticks_), state_.device_force_n.x(),
                          state_.device_force_n.y(), state_.device_force_n.z(),   static_cast<double>(h),
                          static_cast<double>(hv)};
  std::uint64_t words[2] = {h, hv};
  std::byte buf[sizeof small + sizeof words];
  std::memcpy(buf, small, sizeof small);
  std::memcpy(buf + sizeof small, words, sizeof words);
  const std::uint64_t whole = base::state_hash(std::span<const std::byte>(buf, sizeof buf));
  if (!scene_.resection) return whole;
  const std::uint64_t cut = scene_.resection->hash(whole);
  return bleeding_ ? bleeding_->hash(cut) : cut;
}

void Simulation::fill_snapshot(Snapshot& s) const {
  const std::size_t n = scene_.mesh.vertex_count();
  for (std::size_t i = 0; i < n && 3 * i + 2 < s.positions_m.size(); ++i) {
    s.positions_m[3 * i] = state_.x[4 * i];
    s.positions_m[3 * i + 1] = state_.x[4 * i + 1];
    s.positions_m[3 * i + 2] = state_.x[4 * i + 2];
  }
  s.tick = ticks_;
  s.pose = pose_;
  s.pressure_pa = distension_.pressure_pa();
  s.force_n = state_.device_force_n.norm();
  s.time_s = time_s();
  s.medium = fluid_monitor_.spec().medium;
  s.deficit_ml = distension_.totals().deficit_m3() * 1e6;
  s.warning_ml = fluid_monitor_.spec().warning_ml;
  s.stop_ml = fluid_monitor_.spec().stop_ml;
  s.fluid_stopped = fluid_monitor_.stop();
  s.extension_m = scope_state_.extension_m;
  s.gripper = scope_state_.gripper;
  s.perforation_t_s = perforation_t_s();
  s.perforation_by_scope = scope_perforations_ > 0 && scope_perforation_t_s_[0] == s.perforation_t_s;
  s.perforation_stop = perforation_stop();
  s.wall_penetration_m = wall_penetration_m_;
  if (const Resection* r = resection()) {
    s.resect = true;
    s.instrument = r->instrument();
    s.pedal = r->pedal();
    s.coag = r->coagulating();
    s.grasp = r->grasp_closed();
    s.gripper = s.grasp ? 1.0 : 0.0;
    double all = 0.0, removed = 0.0;
    for (const auto& b : r->bodies()) {
      all += b.grid.pathology_cells * b.grid.cell_volume_m3();
      removed += b.grid.pathology_cells * b.grid.cell_volume_m3() - b.residual_base_m3();
    }
    s.removed_fraction = all > 0 ? removed / all : 0.0;
    s.chips_left = r->chips_left();
    // The chips in the fluid (a strip has no body of its own: it is drawn as the first body's tissue).
    const auto chips = r->chips();
    s.chip_count = 0;
    for (const Chip& c : chips) {
      if (s.chip_count >= s.chips.size()) break;
      const std::size_t body = c.piece_of == kStripChip ? 0 : c.piece_of;
      SnapshotChip& out = s.chips[s.chip_count++];
      for (int k = 0; k < 3; ++k) out.centre_m[k] = static_cast<float>(c.position_m[k]);
      out.radius_m = static_cast<float>(c.radius_m);
      out.myoma = body < r->bodies().size() && r->bodies()[body].type == pathology::PathologyType::myoma;
    }
    fill_blood(s);
  }
}

void Simulation::fill_blood(Snapshot& s) const {
  const Bleeding& b = *bleeding_;
  s.blood_fraction = b.mixed_fraction();
  s.blood_extinction_per_m = static_cast<float>(b.config().blood_extinction_per_m);
  s.bleeders_open = b.opened() - b.stopped();
  s.bleeders_flowing = b.flowing();
  s.view_transmittance = b.view_transmittance(pose_.tip_m, pose_.view_dir);
  // The densest plumes, densest first (a selection over at most kMaxBleeders, no allocation).
  s.plume_count = 0;
  const auto bleeders = b.bleeders();
  for (std::size_t i = 0; i < bleeders.size(); ++i) {
    const float f = static_cast<float>(b.plume_fraction(i));
    if (!(f > 1e-6f)) continue;
    const std::size_t n = s.plume_count;
    if (n == kDrawnPlumes && s.plumes[n - 1].fraction >= f) continue;
    std::size_t at = std::min(n, kDrawnPlumes - 1);  // the slot to fill (the last one drops when full)
    for (; at > 0 && s.plumes[at - 1].fraction < f; --at) s.plumes[at] = s.plumes[at - 1];
    SnapshotPlume& p = s.plumes[at];
    for (int k = 0; k < 3; ++k) p.centre_m[k] = static_cast<float>(bleeders[i].position_m[k]);
    p.radius_m = static_cast<float>(b.config().plume_radius_m);
    p.fraction = f;
    if (n < kDrawnPlumes) ++s.plume_count;
  }
}

Snapshot Simulation::make_snapshot() const {
  Snapshot s;
  s.positions_m.assign(3 * scene_.mesh.vertex_count(), 0.0f);
  if (scene_.resection) s.chips.assign(kMaxChips, SnapshotChip{});
  fill_snapshot(s);
  return s;
}

}  // namespace hysim::engine
