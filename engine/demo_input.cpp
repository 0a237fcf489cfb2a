#include "engine/demo_input.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace hysim::engine {

namespace {

constexpr double kCutSpeedMPerS = 0.015;   // loop travel while cutting (a stroke of 1.5 cm a second)
constexpr double kMoveSpeedMPerS = 0.030;  // loop travel while placing it
constexpr double kRasterStepXM = 3.0e-3;   // across the loop (4.4 mm wide)
constexpr double kRasterStepYM = 1.6e-3;   // down the loop (2.2 mm deep)
constexpr double kScanStepM = 0.25e-3;     // along a pass, planning
constexpr double kScanReachM = 0.030;      // planned either side of the raster point
constexpr double kSerosaKeepM = 3.0e-3;    // the demonstration stays this far from the serosa
constexpr double kPhaseTimeoutS = 6.0;     // a move that cannot arrive is given up
constexpr int kMaxRounds = 8;              // strips below the top a raster may reach at most
constexpr int kMaxCollectRounds = 6;
constexpr double kCheckPressurePa = 5333.0;  // 40 mmHg: the pressure a haemostasis check lowers to
constexpr int kCoagTries = 2;
constexpr double kCoagHoldS = 0.5;    // the pedal held on a bleeder (it seals in 0.3 s)
constexpr int kShaveDepth = 3;        // from this raster depth on, the base is shaved level with the wall
constexpr int kMaxFutilePasses = 12;  // passes in a row that removed nothing: the loop cannot reach the rest
constexpr double kRetreatM = 5.0e-3;
constexpr double kSimulatedChunkM = 5.0e-3;  // a planned pass is tried on a copy in sweeps this long
// A planned pass may cut off at most this share of the body as a chip (the resection takes more
// as the body coming free: engine/resection.cpp, kFreePieceFraction 0.15).
constexpr double kFreeMargin = 0.03;
constexpr double kStripDepthM = 3.0e-3;
constexpr double kPressN = 0.25;  // a sheath pressing harder than this is standing too close
constexpr double kMaxStandoffM =
    0.012;  // how deep one raster of strips goes below the top        // the scope backs off this far between passes

double clamp1(double v) { return std::clamp(v, -1.0, 1.0); }

std::uint64_t total_removed(const Resection& r) {
  std::uint64_t n = 0;
  for (const auto& b : r.bodies()) n += b.grid.removed_pathology;
  return n;
}

Vec3 tool_y(const ScopePose& pose) {
  const Vec3 z = pose.shaft_dir.normalized();
  const Vec3 y = pose.up - pose.up.dot(z) * z;
  return y.norm() > 1e-9 ? Vec3(y.normalized()) : z.unitOrthogonal();
}

}  // namespace

DemoInput::DemoInput(const Simulation& sim) : sim_(sim), trace_(std::getenv("HYSIM_DEMO_TRACE") != nullptr) {
  // Each peduncle's neck, from the body as it was before any cut.
  for (const auto& b : sim_.resection()->bodies()) necks_m_.push_back(neck_z_m(b));
}

int DemoInput::next_bleeder() const {
  const Bleeding* bleeding = sim_.bleeding();
  if (!bleeding || !sim_.resection()->config().electrode) return -1;
  const Vec3 loop = sim_.resection()->loop_pose(sim_.scope_pose_now(), sim_.scope_state().extension_m).centre_m;
  int best = -1;
  double best_d = 1e30;
  const auto bleeders = bleeding->bleeders();
  for (std::size_t i = 0; i < bleeders.size() && i < coag_tries_.size(); ++i) {
    const Bleeder& b = bleeders[i];
    if (!b.open() || b.venous_pressure_pa <= kCheckPressurePa || coag_tries_[i] >= kCoagTries) continue;
    const double d = (b.position_m - loop).norm();
    if (d < best_d) best_d = d, best = static_cast<int>(i);
  }
  return best;
}

DemoInput::Aim DemoInput::standing_off(const Aim& aim) const {
  const double room = sim_.scene().scope.max_extension_m - 1e-3 - aim.extension_m;
  const double off = std::clamp(standoff_m_, 0.0, std::max(0.0, room));
  Aim a = aim;
  a.insertion_m -= off;
  a.extension_m += off;
  return a;
}

DemoInput::Aim DemoInput::aim_at(const Vec3& target_m, double extension_m, double ahead_m) const {
  const ScopeConfig& c = sim_.scene().scope;
  const ResectionConfig& rc = sim_.resection()->config();
  const Vec3 a = c.entry_axis.normalized();
  const Vec3 n = (c.anterior - c.anterior.dot(a) * a).normalized();
  const Vec3 l = a.cross(n);
  Vec3 s = (target_m - c.fulcrum_m).normalized();
  Aim aim;
  Vec3 y = Vec3::Zero();
  for (int it = 0; it < 6; ++it) {
    aim.pitch_rad = std::asin(std::clamp(s.dot(n), -1.0, 1.0));
    aim.yaw_rad = std::atan2(s.dot(l), s.dot(a));
    ScopeState st = sim_.scope_state();
    st.pitch_rad = aim.pitch_rad;
    st.yaw_rad = aim.yaw_rad;
    y = tool_y(scope_pose(c, st));
    s = (target_m - c.fulcrum_m + rc.channel_offset_m * y).normalized();
  }
  aim.extension_m = extension_m;
  const double along = (target_m - c.fulcrum_m + rc.channel_offset_m * y).dot(s);
  aim.insertion_m = along - extension_m - ahead_m;
  return aim;
}

bool DemoInput::drive_to(const Aim& aim, haptics::DeviceSample& e, double tolerance_scale) const {
  const ScopeConfig& c = sim_.scene().scope;
  const ScopeState& st = sim_.scope_state();
  const double dt = sim_.options().tick_s;
  const double dp = aim.pitch_rad - st.pitch_rad, dy = aim.yaw_rad - st.yaw_rad;
  const double di = aim.insertion_m - st.insertion_m;
  e.translation_rate[1] = clamp1(0.25 * dp / (c.tilt_speed_rad_per_s * dt));
  e.translation_rate[0] = clamp1(0.25 * dy / (c.tilt_speed_rad_per_s * dt));
  e.translation_rate[2] = clamp1(0.25 * di / (c.insertion_speed_m_per_s * dt));
  return std::abs(dp) < 2e-4 * tolerance_scale && std::abs(dy) < 2e-4 * tolerance_scale &&
         std::abs(di) < 0.1e-3 * tolerance_scale;
}

double DemoInput::neck_z_m(const CutBody& b) const {
  // The thinnest layer between the base and the widest layer: the peduncle's narrowest point.
  const auto& g = b.grid;
  int widest = g.base_layer;
  for (int k = g.base_layer; k < g.nz; ++k)
    if (g.layer_pathology[static_cast<std::size_t>(k)] > g.layer_pathology[static_cast<std::size_t>(widest)])
      widest = k;
  int neck = g.base_layer;
  for (int k = g.base_layer; k <= widest; ++k)
    if (g.layer_pathology[static_cast<std::size_t>(k)] <= g.layer_pathology[static_cast<std::size_t>(neck)]) neck = k;
  return g.spec.min_local_m.z() + (neck + 1) * g.spec.cell_m;
}

bool DemoInput::cuts_off_a_piece(const CutBody& b, const physics::LoopPose& near_local,
                                 const physics::LoopPose& far_local) {
  // The pass run on a copy of the grid (the copy reuses its storage), as the resection sweeps it.
  scratch_ = b.grid;
  const Vec3 span = far_local.centre_m - near_local.centre_m;
  const int chunks = 1 + static_cast<int>(span.norm() / kSimulatedChunkM);
  physics::LoopPose from = near_local;
  for (int c = 1; c <= chunks; ++c) {
    physics::LoopPose to = near_local;
    to.centre_m = near_local.centre_m + span * (static_cast<double>(c) / chunks);
    physics::sweep_loop(scratch_, from, to, physics::CutTarget::pathology_only);
    from = to;
  }
  const int k = physics::severed_layer(scratch_, scratch_.base_layer);
  if (k < 0) return false;
  std::uint64_t below = 0;
  for (int j = 0; j <= k; ++j) below += scratch_.layer_pathology[static_cast<std::size_t>(j)];
  const double free_cells =
      static_cast<double>(scratch_.pathology_cells - scratch_.removed_pathology) - static_cast<double>(below);
  return free_cells >= kFreeMargin * scratch_.pathology_cells;
}

double DemoInput::keep_z_m(const CutBody& b) const {
  // Where the loop may go: off the wall, and above a peduncle until the head above it is gone.
  if (b.type == pathology::PathologyType::polyp && !b.pedunculated) return 0.0;
  if (!b.pedunculated) return -1e9;
  const auto& g = b.grid;
  const double keep = necks_m_[static_cast<std::size_t>(&b - sim_.resection()->bodies().data())] + 1.0e-3;
  std::uint64_t above = 0;
  for (int k = 0; k < g.nz; ++k)
    if (g.spec.min_local_m.z() + k * g.spec.cell_m >= keep) above += g.layer_pathology[static_cast<std::size_t>(k)];
  // With the head gone, the peduncle goes too, down to the wall (no pass may cut off a piece).
  return !stalk_phase_ && static_cast<double>(above) > 0.03 * g.pathology_cells ? keep : 0.25e-3;
}

bool DemoInput::plan_pass(const CutBody& b, Pass& pass) {
  const Resection& r = *sim_.resection();
  const ResectionConfig& rc = r.config();
  const ScopeConfig& sc = sim_.scene().scope;
  const auto& g = b.grid;
  double z_keep = keep_z_m(b);
  if (futile_passes_ > kMaxFutilePasses) {
    // The loop cannot reach what this raster planned: on to a new raster.
    futile_passes_ = 0;
    raster_index_ = raster_count_;
  }
  for (int round = 0; round < kMaxRounds + 2; ++round) {
    if (raster_index_ >= raster_count_) {
      // A raster that took little (under 1 % of the pathology) lets the next reach one strip deeper.
      if (raster_count_ > 0 && g.removed_pathology - raster_removed_start_ < g.pathology_cells / 100) ++depth_;
      if (depth_ > kMaxRounds) {
        if (!b.pedunculated || stalk_phase_) return false;
        // The head is gone as far as the loop takes it above the neck: now the peduncle.
        stalk_phase_ = true;
        depth_ = 0;
        z_keep = keep_z_m(b);
      }
      raster_removed_start_ = g.removed_pathology;
      int highest = -1;
      for (int k = 0; k < g.nz; ++k)
        if (g.layer_pathology[static_cast<std::size_t>(k)] > 0) highest = k;
      const double top_z_m = g.spec.min_local_m.z() + (highest + 1) * g.spec.cell_m;
      // A new raster over what is left: centred on it, across the shaft aimed at its centre.
      Vec3 sum = Vec3::Zero();
      std::uint64_t n = 0;
      for (int k = 0; k < g.nz; ++k)
        for (int j = 0; j < g.ny; ++j)
          for (int i = 0; i < g.nx; ++i) {
            const std::size_t idx = g.index(i, j, k);
            if (g.tissue(idx) == physics::CutTissue::pathology && g.solid(idx)) sum += g.local_centre(i, j, k), ++n;
          }
      if (n < 4) return false;
      raster_centre_m_ = b.to_current(g.to_world(sum / static_cast<double>(n)));
      const Aim centre = aim_at(raster_centre_m_, 0.005, rc.loop_ahead_m);
      ScopeState st = sim_.scope_state();
      st.pitch_rad = centre.pitch_rad;
      st.yaw_rad = centre.yaw_rad;
      const ScopePose pose = scope_pose(sc, st);
      raster_y_ = tool_y(pose);
      raster_x_ = raster_y_.cross(pose.shaft_dir.normalized());
      // Strips from the top down: a raster reaches at most (1 + depth_) strips below the top of
      // what is left. A pass runs along the shaft, so where the shaft runs along the body's axis
      // (a fundal myoma seen end on) one pass goes through it and a strip is as deep as the body.
      const Vec3 axis = b.rotation() * g.spec.axes.col(2);
      const double end_on = std::abs(axis.dot(pose.shaft_dir.normalized()));
      const double strip_m = kStripDepthM + end_on * (top_z_m - g.spec.min_local_m.z());
      floor_z_m_ = highest < 0 ? 0.0 : top_z_m - strip_m * (1 + depth_);
      if (trace_)
        std::fprintf(stderr,
                     "demo plan: new raster, %llu cells left, depth %d, end-on %.2f, floor %.2f mm, keep %.2f mm\n",
                     static_cast<unsigned long long>(n), depth_, end_on, floor_z_m_ * 1e3, z_keep * 1e3);
      double half = 0.0;
      for (int k = 0; k < g.nz; ++k)
        for (int j = 0; j < g.ny; ++j)
          for (int i = 0; i < g.nx; ++i) {
            const std::size_t idx = g.index(i, j, k);
            if (g.tissue(idx) != physics::CutTissue::pathology || !g.solid(idx)) continue;
            const Vec3 d = b.to_current(g.to_world(g.local_centre(i, j, k))) - raster_centre_m_;
            half = std::max({half, std::abs(d.dot(raster_x_)), std::abs(d.dot(raster_y_))});
          }
      raster_half_m_ = half + 1.0e-3;
      raster_columns_ = 1 + static_cast<int>(2 * raster_half_m_ / kRasterStepXM);
      const int rows = 2 + static_cast<int>((2 * raster_half_m_ + rc.loop_radius_m) / kRasterStepYM);
      raster_count_ = raster_columns_ * rows;
      raster_index_ = 0;
    }
    for (; raster_index_ < raster_count_; ++raster_index_) {
      // Top down: rows from the top of the image (the loop cuts below its centre), across each row.
      const int row = raster_index_ / raster_columns_, col = raster_index_ % raster_columns_;
      const double v = raster_half_m_ + rc.loop_radius_m - row * kRasterStepYM;
      const double u = -raster_half_m_ + col * kRasterStepXM;
      const Vec3 p = raster_centre_m_ + u * raster_x_ + v * raster_y_;
      const Aim at = aim_at(p, 0.005, rc.loop_ahead_m);
      ScopeState st = sim_.scope_state();
      st.pitch_rad = at.pitch_rad;
      st.yaw_rad = at.yaw_rad;
      st.insertion_m = 0.0;
      st.extension_m = 0.0;
      const ScopePose base = scope_pose(sc, st);
      const physics::LoopPose origin = r.loop_pose(base, 0.0);  // loop at extension 0, insertion 0
      const Vec3 s = base.shaft_dir.normalized();
      const double lambda_p = (p - origin.centre_m).dot(s);
      // The loop at lam along the shaft from its origin, in the grid frame.
      const auto local_at = [&](double lam) {
        physics::LoopPose local = origin;
        local.centre_m = g.to_local(b.to_rest(origin.centre_m + lam * s));
        local.normal = g.spec.axes.transpose() * (b.rotation().transpose() * origin.normal);
        local.down = g.spec.axes.transpose() * (b.rotation().transpose() * origin.down);
        return local;
      };
      // The loop keeps to the myoma (at most a quarter of its cut in the wall) until only what
      // sits on the wall is left (deep rasters): that is shaved level with it, as much wall as
      // myoma in a pass, the serosa still kept at kSerosaKeepM.
      const std::uint32_t wall_share = depth_ < kShaveDepth ? 3 : 1;
      double first = -1.0, last = -1.0;
      std::uint32_t cells = 0;
      for (double lam = std::max(0.0, lambda_p - kScanReachM); lam <= lambda_p + kScanReachM; lam += kScanStepM) {
        const physics::LoopCount count = physics::count_under_loop(g, local_at(lam));
        const bool safe = wall_share * count.wall <= count.pathology && count.min_serosa_distance_m > kSerosaKeepM &&
                          count.min_z_m >= std::max(z_keep, floor_z_m_);
        if (count.pathology > 0 && safe) {
          if (first < 0) first = lam;
          last = lam;
          cells += count.pathology;
        } else if (first >= 0 && !safe) {
          break;
        }
      }
      if (first < 0 || cells < 8) continue;
      // A pass that would cut off a piece of the body (a layer emptied under tissue) is shortened
      // from its far end until it does not.
      if (cuts_off_a_piece(b, local_at(first), local_at(last))) {
        // Bisected to 0.5 mm: the longest pass from `first` that cuts off nothing.
        double ok = first - 1.0, bad = last;
        if (!cuts_off_a_piece(b, local_at(first), local_at(first))) ok = first;
        while (ok >= first && bad - ok > 0.5e-3) {
          const double mid = 0.5 * (ok + bad);
          (cuts_off_a_piece(b, local_at(first), local_at(mid)) ? bad : ok) = mid;
        }
        if (ok < first) continue;
        last = ok;
      }
      // Start a millimetre before the tissue, the loop 3 mm out of the sheath.
      pass.start = at;
      pass.start.extension_m = 0.003;
      pass.start.insertion_m = first - 1.0e-3 - pass.start.extension_m;
      pass.far_extension_m = std::min(last - pass.start.insertion_m, sc.max_extension_m - 0.5e-3);
      ++raster_index_;
      return true;
    }
  }
  return false;
}

TickInputs DemoInput::next(std::uint64_t, double t_s) {
  const Resection& r = *sim_.resection();
  const ResectionConfig& rc = r.config();
  const ScopeConfig& sc = sim_.scene().scope;
  const double dt = sim_.options().tick_s;
  TickInputs in;
  haptics::DeviceSample& e = in.endoscope;
  e.connected = true;
  e.time_s = t_s;
  e.inflow = 1.0;
  e.outflow = 1.0;  // continuous flow: the outflow draws chips to the sheath
  haptics::DeviceSample& tool = in.instrument;
  tool.connected = true;
  tool.time_s = t_s;
  std::uint32_t buttons = 0;
  const double canal_m = sc.start_insertion_m - kStartPastInternalOsM;
  const auto start = [&](Phase p) {
    if (trace_)
      std::fprintf(
          stderr,
          "demo %.3f s: phase %d -> %d (instrument %d, body %zu, removed %.4f, chips %u, path %.1f mm, force %.2f N)\n",
          t_s, static_cast<int>(phase_), static_cast<int>(p), static_cast<int>(r.instrument()), body_,
          body_ < r.bodies().size() ? r.bodies()[body_].removed_fraction() : 1.0, r.chips_left(),
          sim_.metrics().metrics().scope_path_length_m * 1e3, sim_.state().device_force_n.norm());
    phase_ = p;
    phase_start_s_ = t_s;
  };
  const auto timed_out = [&] { return t_s - phase_start_s_ > kPhaseTimeoutS; };
  const auto move_extension = [&](double target, double speed) {
    const double step = speed * dt;
    extension_m_ += std::clamp(target - extension_m_, -step, step);
    return std::abs(target - extension_m_) < 1e-6;
  };
  const auto& bodies = r.bodies();
  // The sheath pressing on tissue means the plan put the scope too close: stand it off (the scope
  // back, the instrument further out by as much, so the loop keeps its line), and ease back when free.
  if (sim_.state().in_contact && sim_.state().device_force_n.norm() > kPressN)
    standoff_m_ = std::min(standoff_m_ + 0.02e-3, kMaxStandoffM);
  else
    standoff_m_ = std::max(0.0, standoff_m_ - 0.002e-3);
  switch (phase_) {
    case Phase::choose: {
      if (body_ >= bodies.size()) {
        if (r.chips_left() > 0 && collect_rounds_ < kMaxCollectRounds) {
          wanted_ = Instrument::grasper;
          after_ = Phase::settle;
          start(Phase::switch_to);
        } else if ((bleeder_ = next_bleeder()) >= 0) {
          // Haemostasis: the loop electrode onto the bleeder, then the coagulation pedal.
          if (r.instrument() != Instrument::loop_electrode) {
            wanted_ = Instrument::loop_electrode;
            after_ = Phase::choose;
            start(Phase::switch_to);
            break;
          }
          ++coag_tries_[static_cast<std::size_t>(bleeder_)];
          pass_.start = aim_at(sim_.bleeding()->bleeders()[static_cast<std::size_t>(bleeder_)].position_m, 0.004,
                               rc.loop_ahead_m);
          after_ = Phase::coagulate;
          back_ = {sim_.scope_state().pitch_rad, sim_.scope_state().yaw_rad,
                   std::min(sim_.scope_state().insertion_m, pass_.start.insertion_m) - kRetreatM, 0.0};
          start(Phase::retreat);
        } else {
          start(Phase::done);
        }
        break;
      }
      const CutBody& b = bodies[body_];
      if (!b.attached || (b.removed_fraction() >= b.target_fraction && r.chips_left() == 0)) {
        ++body_;
        raster_count_ = raster_index_ = depth_ = futile_passes_ = 0;
        stalk_phase_ = false;
        collect_rounds_ = 0;
        break;
      }
      if (b.attached && b.type == pathology::PathologyType::polyp && b.pedunculated) {
        // A pedunculated polyp: grasped at its head and pulled until its base tears, then taken out.
        if (r.instrument() != Instrument::grasper) {
          wanted_ = Instrument::grasper;
          after_ = Phase::choose;
          start(Phase::switch_to);
          break;
        }
        Vec3 head = b.to_current(b.grid.to_world(b.vertex_local_m[0]));
        double best = -1e30;
        for (std::uint32_t i = 0; i < b.vertex_count; ++i)
          if (b.vertex_local_m[i].z() > best)
            best = b.vertex_local_m[i].z(), head = b.to_current(b.grid.to_world(b.vertex_local_m[i]));
        work_aim_ = aim_at(head, 0.004, rc.jaw_length_m);
        pass_.start = work_aim_;
        after_ = Phase::grasp;
        start(Phase::move);
        break;
      }
      const bool done_cutting = b.removed_fraction() >= std::min(0.995, b.target_fraction + 0.03);
      Pass next_pass;
      if (!done_cutting && plan_pass(b, next_pass)) {
        if (r.instrument() != Instrument::loop_electrode) {
          wanted_ = Instrument::loop_electrode;
          after_ = Phase::choose;
          raster_index_ = std::max(0, raster_index_ - 1);
          start(Phase::switch_to);
          break;
        }
        pass_ = next_pass;
        work_aim_ = pass_.start;
        after_ = Phase::cut_in;
        back_ = {sim_.scope_state().pitch_rad, sim_.scope_state().yaw_rad,
                 std::min(sim_.scope_state().insertion_m, pass_.start.insertion_m) - kRetreatM, 0.0};
        removed_before_ = total_removed(r);
        start(Phase::retreat);
        break;
      }
      // Nothing more to cut here: collect the chips.
      if (r.chips_left() > 0 && collect_rounds_ < kMaxCollectRounds) {
        wanted_ = Instrument::grasper;
        after_ = Phase::settle;
        start(Phase::switch_to);
      } else {
        ++body_;
        raster_count_ = raster_index_ = depth_ = futile_passes_ = 0;
        stalk_phase_ = false;
        collect_rounds_ = 0;
      }
      break;
    }
    case Phase::switch_to:
      if (r.instrument() == wanted_) {
        pressing_ = false;
        start(after_);
      } else {
        pressing_ = !pressing_;  // one tick down, one up: each press is one switch
        if (pressing_) buttons |= kSwitchBit;
      }
      break;
    case Phase::retreat: {
      // Loop in and the scope back before going across, so the loop never drags through tissue.
      const bool in_sheath = move_extension(0.0, kMoveSpeedMPerS);
      if (in_sheath && drive_to(back_, e, 4.0))
        start(Phase::approach);
      else if (timed_out())
        start(Phase::approach);
      break;
    }
    case Phase::approach: {
      Aim across = standing_off(pass_.start);
      across.insertion_m -= kRetreatM;
      if (drive_to(across, e, 2.0) || timed_out()) start(Phase::move);
      break;
    }
    case Phase::move: {
      const Aim aim = standing_off(pass_.start);
      const bool there = drive_to(aim, e);
      const bool out = move_extension(aim.extension_m, kMoveSpeedMPerS);
      if (there && out)
        start(after_);
      else if (timed_out())
        start(Phase::choose);
      break;
    }
    case Phase::cut_in:
      buttons |= kCutPedalBit;
      drive_to(standing_off(pass_.start), e);
      if (move_extension(std::min(pass_.far_extension_m + standoff_m_, sc.max_extension_m), kCutSpeedMPerS))
        start(Phase::cut_out);
      break;
    case Phase::cut_out:
      buttons |= kCutPedalBit;
      drive_to(standing_off(pass_.start), e);
      if (move_extension(standing_off(pass_.start).extension_m, kCutSpeedMPerS)) {
        // A pass that removed nothing does not count as progress (the raster gives up after a few).
        if (total_removed(r) > removed_before_)
          futile_passes_ = 0;
        else
          ++futile_passes_;
        start(Phase::choose);
      }
      break;
    case Phase::coagulate:
      buttons |= kCoagPedalBit;
      drive_to(standing_off(pass_.start), e);
      if (t_s - phase_start_s_ > kCoagHoldS) start(Phase::choose);
      break;
    case Phase::settle: {
      // Still, the jaws where the outflow gathers the chips (ahead of the sheath, below its axis).
      const double jaw_ext = std::max(0.0, rc.chip_hold_off_m - rc.jaw_length_m);
      move_extension(jaw_ext, kMoveSpeedMPerS);
      if (t_s - phase_start_s_ > 2.5) {
        work_aim_ = {sim_.scope_state().pitch_rad, sim_.scope_state().yaw_rad, sim_.scope_state().insertion_m, jaw_ext};
        ++collect_rounds_;
        start(Phase::grasp);
      }
      break;
    }
    case Phase::grasp:
      buttons |= kGraspBit;
      if (t_s - phase_start_s_ > 0.1) {
        const bool polyp_on_base = body_ < bodies.size() && bodies[body_].grasped && bodies[body_].attached;
        start(polyp_on_base ? Phase::pull : Phase::withdraw);
      }
      break;
    case Phase::pull:
      buttons |= kGraspBit;
      e.translation_rate[2] = -0.15;  // 3 mm a second back along the shaft
      if (body_ >= bodies.size() || !bodies[body_].attached || timed_out()) start(Phase::withdraw);
      break;
    case Phase::withdraw:
      buttons |= kGraspBit;
      e.translation_rate[2] = -1.0;
      if (sim_.scope_state().insertion_m < canal_m - 3e-3 || timed_out()) start(Phase::release);
      break;
    case Phase::release:
      if (t_s - phase_start_s_ > 0.05) {
        pass_.start = work_aim_;
        after_ = Phase::choose;
        start(Phase::move);
      }
      break;
    case Phase::done:
      if (done_s_ < 0 && trace_)
        for (const auto& b : bodies) {
          std::fprintf(stderr, "demo left (layer z mm: cells):");
          for (int k = 0; k < b.grid.nz; ++k)
            if (b.grid.layer_pathology[static_cast<std::size_t>(k)] > 0)
              std::fprintf(stderr, " %.1f:%u", (b.grid.spec.min_local_m.z() + (k + 0.5) * b.grid.spec.cell_m) * 1e3,
                           static_cast<unsigned>(b.grid.layer_pathology[static_cast<std::size_t>(k)]));
          std::fprintf(stderr, " (base layer %d, neck %.1f mm)\n", b.grid.base_layer,
                       necks_m_[static_cast<std::size_t>(&b - bodies.data())] * 1e3);
        }
      if (done_s_ < 0) done_s_ = t_s;
      if (t_s - done_s_ > 1.0) finished_ = true;
      break;
  }
  tool.buttons = buttons;
  tool.gripper = std::clamp(extension_m_ / sc.max_extension_m, 0.0, 1.0);
  return in;
}

}  // namespace hysim::engine
