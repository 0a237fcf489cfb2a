#include "engine/resection.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>

#include "base/checksum.hpp"
#include "engine/report.hpp"

namespace hysim::engine {

using Eigen::Matrix3d;
using Eigen::Vector3d;

const char* to_string(Instrument instrument) {
  switch (instrument) {
    case Instrument::loop_electrode:
      return "loop electrode";
    case Instrument::cold_loop:
      return "cold loop";
    case Instrument::grasper:
      return "grasper";
  }
  return "loop electrode";
}

const char* to_string(ComplicationKind kind) {
  switch (kind) {
    case ComplicationKind::perforation:
      return "perforation";
    case ComplicationKind::myoma_detached:
      return "myoma_detached";
  }
  return "perforation";
}

const char* to_string(VascularTissue tissue) {
  switch (tissue) {
    case VascularTissue::endometrium:
      return "endometrium";
    case VascularTissue::myometrium:
      return "myometrium";
    case VascularTissue::stalk:
      return "stalk";
  }
  return "endometrium";
}

namespace {

constexpr double kTissueDensityKgM3 = 1050.0;  // physics/material.hpp: 1030-1100 kg/m^3
// A piece cut off a body is the body coming free (for a myoma a complication: seed paper, Table 1)
// when it holds at least this share of the body's volume at load. The paper's warning is the myoma
// left whole and floating; a smaller fragment cut off near the end is a chip of the stroke, grasped
// out like the strips.
constexpr double kFreePieceFraction = 0.15;

Matrix3d rotation_of(const Vector3d& r) {
  const double a = r.norm();
  if (a < 1e-12) return Matrix3d::Identity();
  return Eigen::AngleAxisd(a, r / a).toRotationMatrix();
}

// The tool frame of a scope pose: x right, y the (rolled) image up across the shaft, z the shaft.
Matrix3d tool_frame(const ScopePose& pose) {
  const Vector3d z = pose.shaft_dir.normalized();
  Vector3d y = pose.up - pose.up.dot(z) * z;
  y = y.norm() > 1e-9 ? y.normalized() : z.unitOrthogonal();
  Matrix3d r;
  r.col(0) = y.cross(z);
  r.col(1) = y;
  r.col(2) = z;
  return r;
}

// Least-squares sphere through points (algebraic fit: |x|^2 = 2 c.x + d, r^2 = d + |c|^2).
bool fit_sphere(const std::vector<Vector3d>& pts, Vector3d& centre, double& radius) {
  if (pts.size() < 4) return false;
  Eigen::Matrix4d a = Eigen::Matrix4d::Zero();
  Eigen::Vector4d b = Eigen::Vector4d::Zero();
  for (const Vector3d& p : pts) {
    const Eigen::Vector4d row(2 * p.x(), 2 * p.y(), 2 * p.z(), 1.0);
    a += row * row.transpose();
    b += row * p.squaredNorm();
  }
  const Eigen::Vector4d s = a.ldlt().solve(b);
  centre = s.head<3>();
  const double r2 = s[3] + centre.squaredNorm();
  if (!(r2 > 0) || !centre.allFinite()) return false;
  radius = std::sqrt(r2);
  return true;
}

// Removes the body's pathology cells above layer k (they leave as a piece or a chip); adds their
// current world centres to sum and returns how many there were.
std::uint32_t take_above(CutBody& b, int k, Vector3d& sum) {
  std::uint32_t cells = 0;
  for (int kk = k + 1; kk < b.grid.nz; ++kk)
    for (int j = 0; j < b.grid.ny; ++j)
      for (int i = 0; i < b.grid.nx; ++i) {
        const std::size_t idx = b.grid.index(i, j, kk);
        if (b.grid.tissue(idx) != physics::CutTissue::pathology || !b.grid.solid(idx)) continue;
        b.grid.remove(idx, kk);
        ++cells;
        sum += b.to_current(b.grid.to_world(b.grid.local_centre(i, j, kk)));
      }
  return cells;
}

// Semi-implicit (backward Euler) step of a damped spring body: stable for any stiffness.
void spring_step(Vector3d& x, Vector3d& v, const Vector3d& force, double mass, double k, double c, double h) {
  v = (v + h * (force - k * x) / mass) / (1.0 + h * c / mass + h * h * k / mass);
  x += h * v;
}

}  // namespace

double CutBody::removed_fraction() const {
  if (grid.pathology_cells == 0) return 0.0;
  return static_cast<double>(grid.removed_pathology) / grid.pathology_cells;
}

double CutBody::residual_base_m3() const {
  // What is left on the wall (a free piece's cells left the grid with it).
  return static_cast<double>(grid.pathology_cells - grid.removed_pathology) * grid.cell_volume_m3();
}

double CutBody::residual_height_m() const {
  const int last = attached ? grid.nz - 1 : severed_k;
  for (int k = last; k >= 0; --k)
    if (grid.layer_pathology[static_cast<std::size_t>(k)] > 0)
      return std::max(0.0, grid.spec.min_local_m.z() + (k + 1) * grid.spec.cell_m);
  return 0.0;
}

Matrix3d CutBody::rotation() const { return rotation_of(rotation_rad); }
Vector3d CutBody::to_current(const Vector3d& rest_m) const {
  return pivot_m + offset_m + rotation() * (rest_m - pivot_m);
}
Vector3d CutBody::to_rest(const Vector3d& world_m) const {
  return pivot_m + rotation().transpose() * (world_m - pivot_m - offset_m);
}

Expected<Resection> Resection::build(const pathology::TriangleMesh& mesh, const physics::Model& model,
                                     const std::vector<pathology::FusedPathology>& pathologies,
                                     const std::vector<std::string>& names, double internal_os_insertion_m,
                                     const ResectionConfig& config) {
  Resection r;
  r.config_ = config;
  if (!config.electrode) r.instrument_ = Instrument::cold_loop;
  r.internal_os_insertion_m_ = internal_os_insertion_m;
  for (std::size_t k = 0; k < pathologies.size(); ++k) {
    const auto& p = pathologies[k];
    CutBody b;
    b.type = p.type;
    b.name = k < names.size() ? names[k] : "pathology " + std::to_string(k + 1);
    const bool myoma = p.type == pathology::PathologyType::myoma;
    b.figo = myoma ? pathology::figo_type(p.params.myoma) : -1;
    b.pedunculated = myoma ? b.figo == 0 : p.params.polyp.base == pathology::PolypBase::pedunculated;
    b.target_fraction = b.figo == 2 ? 0.80 : 0.95;
    b.first_vertex = p.first_vertex;
    b.vertex_count = p.vertex_count;
    b.surface_group = static_cast<std::uint8_t>(std::min<std::size_t>(k + 1, 255));
    b.pivot_m = p.origin_m;
    if (p.first_vertex + p.vertex_count > mesh.vertex_count() || p.vertex_count < 4)
      return fail(ErrorKind::internal, b.name + ": its surface is not in the scene mesh");

    // The grid frame: origin at the base point, z along the axis into the cavity.
    physics::CutGridSpec spec;
    const Vector3d ez = p.axis.normalized(), ex = ez.unitOrthogonal(), ey = ez.cross(ex);
    spec.axes.col(0) = ex;
    spec.axes.col(1) = ey;
    spec.axes.col(2) = ez;
    spec.origin_m = p.origin_m;
    spec.cell_m = config.cell_m;
    double lateral = 0.0, top = 0.0, bottom = 0.0;
    std::vector<Vector3d> local(p.vertex_count);
    for (std::uint32_t i = 0; i < p.vertex_count; ++i) {
      const Vector3d l = spec.axes.transpose() * (mesh.vertices_m[p.first_vertex + i] - p.origin_m);
      local[i] = l;
      lateral = std::max(lateral, std::hypot(l.x(), l.y()));
      top = std::max(top, l.z());
      bottom = std::min(bottom, l.z());
    }
    b.height_m = top;
    // Deep enough to hold the wall under it (12 mm by default, up to 25 mm) and the myoma's
    // intramural part; wide enough for the loop to cut round its base.
    const double depth = std::max(0.025, -bottom + (myoma ? p.params.myoma.diameter_m : 0.0) + 0.003);
    spec.min_local_m = Vector3d(-lateral - 0.004, -lateral - 0.004, -depth);
    spec.max_local_m = Vector3d(lateral + 0.004, lateral + 0.004, top + 0.002);

    // Which tissue cell is the pathology: the myoma is the sphere its surface lies on (fitted to its
    // upper part, so a FIGO 0 stalk does not pull the fit), grown by its bumps; above the base
    // plane, a cell nearer to this pathology's surface than to any other surface is its too.
    Vector3d centre = Vector3d::Zero();
    double radius = 0.0, bump = 0.0;
    if (myoma) {
      std::vector<Vector3d> upper;
      for (std::uint32_t i = 0; i < p.vertex_count; ++i)
        if (local[i].z() >= top - 0.75 * p.params.myoma.diameter_m)
          upper.push_back(mesh.vertices_m[p.first_vertex + i]);
      if (!fit_sphere(upper, centre, radius)) return fail(ErrorKind::internal, b.name + ": no sphere fits its surface");
      for (const Vector3d& q : upper) bump = std::max(bump, std::abs((q - centre).norm() - radius));
      bump = std::min(bump, 1.5e-3);
    }
    std::vector<Vector3d> near_m;
    std::vector<std::uint8_t> near_own;
    for (std::uint32_t v = 0; v < mesh.vertex_count(); ++v) {
      if (!mesh.tissue.empty() && mesh.tissue[v] == physics::Material::myometrium) continue;
      const Vector3d l = spec.axes.transpose() * (mesh.vertices_m[v] - p.origin_m);
      if ((l.array() < spec.min_local_m.array() - 0.003).any() || (l.array() > spec.max_local_m.array() + 0.003).any())
        continue;
      near_m.push_back(mesh.vertices_m[v]);
      near_own.push_back(v >= p.first_vertex && v < p.first_vertex + p.vertex_count ? 1 : 0);
    }
    const double reach = lateral + 0.001;
    const physics::CutClassifier classify = [&](const Vector3d& w) {
      if (myoma && (w - centre).norm() <= radius + bump) return physics::CutTissue::pathology;
      const Vector3d l = spec.axes.transpose() * (w - p.origin_m);
      if (l.z() < 0.0 || std::hypot(l.x(), l.y()) > reach) return physics::CutTissue::wall;
      double best = std::numeric_limits<double>::infinity();
      std::uint8_t own = 0;
      for (std::size_t i = 0; i < near_m.size(); ++i) {
        const double d = (near_m[i] - w).squaredNorm();
        if (d < best) best = d, own = near_own[i];
      }
      return own ? physics::CutTissue::pathology : physics::CutTissue::wall;
    };
    auto grid = physics::build_cut_grid(spec, mesh.vertices_m, mesh.triangles, classify);
    if (!grid) return prefixed(b.name + ": its cut volume cannot be built: ", grid.error());
    b.grid = std::move(*grid);
    if (b.grid.pathology_cells == 0)
      return fail(b.name + ": its cut volume holds no tissue (allowed: a pathology of at least one 0.5 mm cell)");
    b.vertex_local_m = std::move(local);
    b.vertex_exposed.assign(p.vertex_count, 0);
    b.vertex_anchored.assign(p.vertex_count, 0);
    const auto mine = [&](std::uint32_t v) { return v >= p.first_vertex && v < p.first_vertex + p.vertex_count; };
    const auto wall = [&](std::uint32_t v) { return v < mesh.vertex_count() && !mine(v); };
    for (std::size_t sp = 0; sp < model.spring_count(); ++sp) {
      const std::uint32_t a = model.spring_a[sp], c = model.spring_b[sp];
      if (mine(a) && wall(c)) b.vertex_anchored[a - p.first_vertex] = 1;
      if (mine(c) && wall(a)) b.vertex_anchored[c - p.first_vertex] = 1;
    }
    const double volume = b.grid.pathology_cells * b.grid.cell_volume_m3();
    b.mass_kg = kTissueDensityKgM3 * volume;
    const double r_eq = std::cbrt(3.0 * volume / (4.0 * std::numbers::pi));
    b.inertia_kg_m2 = 0.4 * b.mass_kg * r_eq * r_eq + b.mass_kg * r_eq * r_eq;  // about the base: centre ~r away
    b.base_stiffness_n_per_m = myoma ? config.myoma_base_stiffness_n_per_m : config.polyp_base_stiffness_n_per_m;
    r.bodies_.push_back(std::move(b));
  }
  r.dirty_.assign(r.bodies_.size(), 0);
  return r;
}

physics::LoopPose Resection::loop_pose(const ScopePose& pose, double extension_m) const {
  const Matrix3d r = tool_frame(pose);
  physics::LoopPose loop;
  loop.centre_m = pose.tip_m + r * Vector3d(0, -config_.channel_offset_m, extension_m + config_.loop_ahead_m);
  loop.normal = r.col(2);
  loop.down = -r.col(1);
  loop.radius_m = config_.loop_radius_m;
  loop.wire_m = config_.wire_radius_m;
  return loop;
}

Vector3d Resection::jaw_point(const ScopePose& pose, double extension_m) const {
  return pose.tip_m + tool_frame(pose) * Vector3d(0, -config_.channel_offset_m, extension_m + config_.jaw_length_m);
}

int Resection::instrument_shapes(double extension_m, physics::Capsule* out, int capacity) const {
  if (capacity < 1 || extension_m < 0.5e-3) return 0;
  const double y = -config_.channel_offset_m, z = extension_m;
  switch (instrument_) {
    case Instrument::loop_electrode:
    case Instrument::cold_loop: {
      if (cutting()) return 0;  // the current cuts its way: nothing of the loop pushes
      // The wire arc as the chord across its lower part.
      const double r = config_.loop_radius_m, c = 0.7 * r;
      out[0] = {Vector3d(-c, y - c, z + config_.loop_ahead_m), Vector3d(c, y - c, z + config_.loop_ahead_m), 0.5e-3};
      return 1;
    }
    case Instrument::grasper:
      out[0] = {Vector3d(0, y, z), Vector3d(0, y, z + config_.jaw_length_m), 0.6e-3};
      return 1;
  }
  return 0;
}

void Resection::read_controls(const ResectionTickInput& in) {
  if (!in.controls) {
    // The instrument device is lost: the current stops at once; the jaws and the switch keep
    // their last state (a grasper does not open by itself).
    pedal_ = false;
    coag_ = false;
    return;
  }
  const bool switch_now = (in.buttons & kSwitchBit) != 0;
  if (switch_now && !switch_down_) {
    instrument_ = static_cast<Instrument>((static_cast<int>(instrument_) + 1) % kInstrumentCount);
    if (instrument_ == Instrument::loop_electrode && !config_.electrode) instrument_ = Instrument::cold_loop;
    for (std::size_t c = 0; c < chip_count_; ++c) chips_[c].grasped = false;
    for (auto& b : bodies_) b.grasped = false;
  }
  switch_down_ = switch_now;
  pedal_ = (in.buttons & kCutPedalBit) != 0;
  grasp_ = (in.buttons & kGraspBit) != 0;
  coag_ = config_.electrode && (in.buttons & kCoagPedalBit) != 0;
}

void Resection::before_step(const ResectionTickInput& in, const physics::Model& model, physics::State& state) {
  read_controls(in);
  move_bodies(in, model, state);
  place_surfaces(state);
}

void Resection::move_bodies(const ResectionTickInput& in, const physics::Model& model, const physics::State& state) {
  const double h = in.dt_s;
  const Vector3d jaw = jaw_point(in.pose, in.extension_m);
  held_force_n_.setZero();
  for (std::size_t k = 0; k < bodies_.size(); ++k) {
    CutBody& b = bodies_[k];
    if (!b.attached) continue;
    // The tool's last push on this body: its share of the contact weights.
    double share = 0.0;
    for (std::size_t i = 0; i < state.tool_contact_count; ++i) {
      const auto& c = state.tool_contacts[i];
      if (c.triangle < model.triangle_group.size() && model.triangle_group[c.triangle] == b.surface_group)
        share += static_cast<double>(c.w[0]) + c.w[1] + c.w[2];
    }
    Vector3d force = state.in_contact ? Vector3d(share * state.tissue_force_n) : Vector3d::Zero();
    Vector3d at = state.contact_origin_m;
    if (!b.attached) continue;  // its free piece is a chip; the wound bed stays at rest
    const Vector3d grasp_world = b.to_current(b.grid.to_world(b.grasp_local_m));
    if (b.grasped) {
      const Vector3d pull = config_.grasp_stiffness_n_per_m * (jaw - grasp_world);
      force += pull;
      held_force_n_ -= pull;
      at = grasp_world;
    }
    const Vector3d before = b.offset_m, turned = b.rotation_rad;
    const Vector3d lever = at - (b.pivot_m + b.offset_m);
    const Vector3d torque = share > 0.0 || b.grasped ? Vector3d(lever.cross(force)) : Vector3d::Zero();
    const double k_lin = b.base_stiffness_n_per_m, c_lin = 2.0 * std::sqrt(k_lin * b.mass_kg);
    const double r2 = b.inertia_kg_m2 / b.mass_kg;
    const double k_rot = k_lin * r2, c_rot = 2.0 * std::sqrt(k_rot * b.inertia_kg_m2);
    spring_step(b.offset_m, b.velocity_m_s, force, b.mass_kg, k_lin, c_lin, h);
    spring_step(b.rotation_rad, b.angular_velocity_rad_s, torque, b.inertia_kg_m2, k_rot, c_rot, h);
    if ((b.offset_m - before).squaredNorm() > 1e-18 || (b.rotation_rad - turned).squaredNorm() > 1e-18) dirty_[k] = 1;
  }
}

void Resection::place_surfaces(physics::State& state) {
  for (std::size_t k = 0; k < bodies_.size(); ++k) {
    if (!dirty_[k]) continue;
    dirty_[k] = 0;
    const CutBody& b = bodies_[k];
    for (std::uint32_t i = 0; i < b.vertex_count; ++i)
      state.set_position(b.first_vertex + i, b.to_current(b.grid.to_world(b.vertex_local_m[i])));
  }
}

void Resection::after_step(const ResectionTickInput& in, physics::State& state) {
  const physics::LoopPose loop = loop_pose(in.pose, in.extension_m);
  wound_count_ = 0;
  if (cutting()) {
    cut(in);
  } else if (stroke_cells_ > 0 || stroke_perforated_) {
    end_stroke(in.t_s);
  }
  have_loop_ = cutting();
  last_loop_ = loop;
  grasp_and_extract(in);
  drift_chips(in);
  place_surfaces(state);
  check_complete(in.t_s);
}

void Resection::cut(const ResectionTickInput& in) {
  const physics::LoopPose now = loop_pose(in.pose, in.extension_m);
  const physics::LoopPose from = have_loop_ ? last_loop_ : now;
  for (std::size_t k = 0; k < bodies_.size(); ++k) {
    CutBody& b = bodies_[k];
    if (!b.attached) continue;  // the wound bed of a piece come free is not cut further
    const auto in_grid = [&](const physics::LoopPose& w, bool body_frame) {
      physics::LoopPose l = w;
      const Vector3d c = body_frame ? b.to_rest(w.centre_m) : w.centre_m;
      const Matrix3d rot_t = body_frame ? Matrix3d(b.rotation().transpose()) : Matrix3d(Matrix3d::Identity());
      l.centre_m = b.grid.to_local(c);
      l.normal = b.grid.spec.axes.transpose() * (rot_t * w.normal);
      l.down = b.grid.spec.axes.transpose() * (rot_t * w.down);
      return l;
    };
    // Quick reject: the loop nowhere near this body's box.
    const Vector3d c_local = b.grid.to_local(b.to_rest(now.centre_m));
    const double margin = now.radius_m + 2 * b.grid.spec.cell_m;
    if ((c_local.array() < b.grid.spec.min_local_m.array() - margin).any() ||
        (c_local.array() > b.grid.spec.max_local_m.array() + margin).any())
      continue;
    const physics::CutSweep mine =
        physics::sweep_loop(b.grid, in_grid(from, true), in_grid(now, true), physics::CutTarget::pathology_only);
    const physics::CutSweep wall =
        physics::sweep_loop(b.grid, in_grid(from, false), in_grid(now, false), physics::CutTarget::wall_only);
    if (mine.total() == 0 && wall.total() == 0) continue;
    stroke_cells_ += mine.total() + wall.total();
    // The chip forms where the cut was (world): body cells move with the body, wall cells stay.
    stroke_sum_m_ += static_cast<double>(mine.total()) *
                     b.to_current(b.grid.to_world(mine.centroid_sum_local_m / std::max(1u, mine.total())));
    if (wall.total() > 0)
      stroke_sum_m_ += static_cast<double>(wall.total()) * b.grid.to_world(wall.centroid_sum_local_m / wall.total());
    if (wall.min_serosa_distance_m < config_.serosa_margin_m && !stroke_perforated_) {
      stroke_perforated_ = true;
      ++perforations_;
      note(ComplicationKind::perforation, in.t_s, k);
    }
    if (mine.total() > 0) add_wound(b, mine, false);
    if (wall.total() > 0) add_wound(b, wall, true);
    if (mine.total() > 0) expose_vertices(b, mine);
    if (wall.total() > 0) expose_vertices(b, wall);
    dirty_[k] = 1;
    check_severed(b, in.t_s);
  }
}

void Resection::add_wound(const CutBody& b, const physics::CutSweep& sweep, bool wall) {
  // Which vessels the cells cut were in: the wall under a myoma is its myometrial bed, under a
  // polyp the endometrium it grows from; a myoma's own tissue is poorly vascular and opens none; a
  // polyp is endometrium, its lowest part (stalk_fraction of its height) the stalk's vessels.
  const bool myoma = b.type == pathology::PathologyType::myoma;
  if (!wall && myoma) return;
  const std::uint32_t cells = wall ? sweep.wall : sweep.pathology;
  const Vector3d local = sweep.centroid_sum_local_m / std::max(1u, sweep.total());
  VascularTissue tissue = VascularTissue::endometrium;
  if (wall)
    tissue = myoma ? VascularTissue::myometrium : VascularTissue::endometrium;
  else if (local.z() < config_.stalk_fraction * b.height_m)
    tissue = VascularTissue::stalk;
  const Vector3d world = b.grid.to_world(local);
  const CutWound w{wall ? world : b.to_current(world), tissue, cells * b.grid.cell_volume_m3()};
  if (wound_count_ < kMaxWoundsPerTick)
    wounds_[wound_count_++] = w;
  else
    wounds_[kMaxWoundsPerTick - 1].volume_m3 += w.volume_m3;
}

void Resection::expose_vertices(CutBody& b, const physics::CutSweep& sweep) {
  const double h = b.grid.spec.cell_m;
  const Vector3d lo = b.grid.local_centre(sweep.lo[0], sweep.lo[1], sweep.lo[2]) - Vector3d::Constant(2.5 * h);
  const Vector3d hi = b.grid.local_centre(sweep.hi[0], sweep.hi[1], sweep.hi[2]) + Vector3d::Constant(2.5 * h);
  for (std::uint32_t i = 0; i < b.vertex_count; ++i) {
    Vector3d& v = b.vertex_local_m[i];
    if (b.vertex_anchored[i] || (v.array() < lo.array()).any() || (v.array() > hi.array()).any()) continue;
    // A surface point keeps a tissue cell within a cell and a half; one that lost it moves onto
    // the nearest tissue left, half a cell out from that cell's centre (the new surface).
    const auto near = physics::nearest_solid(b.grid, v, 2);
    if (near && (*near - v).norm() <= 1.5 * h) continue;
    const auto far = physics::nearest_solid(b.grid, v, 24);
    if (!far) continue;
    const Vector3d out = v - *far;
    v = *far + (out.norm() > 1e-12 ? Vector3d(out.normalized() * 0.5 * h) : Vector3d::Zero());
    b.vertex_exposed[i] = 1;
  }
}

void Resection::check_severed(CutBody& b, double t_s) {
  if (!b.attached) return;
  const int k = physics::severed_layer(b.grid, b.grid.base_layer);
  if (k < 0) return;
  std::uint64_t below = 0;
  for (int j = 0; j <= k; ++j) below += b.grid.layer_pathology[static_cast<std::size_t>(j)];
  const double free_cells =
      static_cast<double>(b.grid.pathology_cells - b.grid.removed_pathology) - static_cast<double>(below);
  if (free_cells < kFreePieceFraction * b.grid.pathology_cells) {
    // A small piece cut off is a chip of this stroke; the body stays on its base.
    stroke_cells_ += take_above(b, k, stroke_sum_m_);
    return;
  }
  detach(b, k, t_s, false);
}

void Resection::detach(CutBody& b, int k, double t_s, bool held) {
  const auto index = static_cast<std::size_t>(&b - bodies_.data());
  // The free part leaves the grid as one piece, floating where it was.
  Vector3d sum = Vector3d::Zero();
  const std::uint32_t cells = take_above(b, k, sum);
  b.attached = false;
  b.grasped = false;
  b.peduncle_cut = true;
  b.detached_t_s = t_s;
  b.severed_k = k;
  if (cells > 0) {
    const double volume = cells * b.grid.cell_volume_m3();
    const Chip piece{sum / cells, volume, std::cbrt(3.0 * volume / (4.0 * std::numbers::pi)), held,
                     static_cast<std::uint8_t>(std::min<std::size_t>(index, 254))};
    if (chip_count_ < kMaxChips)
      chips_[chip_count_++] = piece;
    else
      chips_[kMaxChips - 1] = piece;
  }
  settle_surface(b);
  // A myoma cut off its base floats and can be resected no further (seed paper, Table 1).
  if (b.type == pathology::PathologyType::myoma) note(ComplicationKind::myoma_detached, t_s, index);
}

void Resection::settle_surface(CutBody& b) {
  b.offset_m.setZero();
  b.rotation_rad.setZero();
  b.velocity_m_s.setZero();
  b.angular_velocity_rad_s.setZero();
  physics::CutSweep all;
  all.lo = {0, 0, 0};
  all.hi = {b.grid.nx - 1, b.grid.ny - 1, b.grid.nz - 1};
  expose_vertices(b, all);
  dirty_[static_cast<std::size_t>(&b - bodies_.data())] = 1;
}

void Resection::end_stroke(double t_s) {
  (void)t_s;
  if (stroke_cells_ > 0) {
    ++cuts_;
    const double volume = stroke_cells_ * (bodies_.empty() ? 0.0 : bodies_[0].grid.cell_volume_m3());
    const Chip chip{stroke_sum_m_ / stroke_cells_, volume, std::cbrt(3.0 * volume / (4.0 * std::numbers::pi)), false,
                    kStripChip};
    if (chip_count_ < kMaxChips) {
      chips_[chip_count_++] = chip;
    } else {
      chips_[kMaxChips - 1].volume_m3 += volume;  // the cavity holds more chips than counted apart
    }
  }
  stroke_cells_ = 0;
  stroke_sum_m_.setZero();
  stroke_perforated_ = false;
}

void Resection::grasp_and_extract(const ResectionTickInput& in) {
  const bool holding = instrument_ == Instrument::grasper && grasp_;
  const Vector3d jaw = jaw_point(in.pose, in.extension_m);
  if (!holding) {
    for (std::size_t c = 0; c < chip_count_; ++c) chips_[c].grasped = false;
    for (auto& b : bodies_) b.grasped = false;
    return;
  }
  bool any = false;
  for (std::size_t c = 0; c < chip_count_; ++c) any = any || chips_[c].grasped;
  for (const auto& b : bodies_) any = any || b.grasped;
  if (!any) {
    // Closing: the jaws take every chip within reach of its surface, or else the nearest body.
    for (std::size_t c = 0; c < chip_count_; ++c)
      if ((chips_[c].position_m - jaw).norm() - chips_[c].radius_m <= config_.grasp_reach_m)
        chips_[c].grasped = any = true;
    if (!any) {
      double best = config_.grasp_reach_m;
      CutBody* take = nullptr;
      for (auto& b : bodies_) {
        if (!b.attached) continue;
        for (std::uint32_t i = 0; i < b.vertex_count; ++i) {
          const double d = (b.to_current(b.grid.to_world(b.vertex_local_m[i])) - jaw).norm();
          if (d < best) best = d, take = &b;
        }
      }
      if (take) {
        take->grasped = true;
        take->grasp_local_m = take->grid.to_local(take->to_rest(jaw));
      }
    }
  }
  for (std::size_t c = 0; c < chip_count_; ++c)
    if (chips_[c].grasped) chips_[c].position_m = jaw;
  // A grasped polyp pulled off its base tears there (extrusion), leaving its lowest layer; the
  // torn polyp stays in the jaws.
  for (auto& b : bodies_) {
    if (!b.grasped || !b.attached || b.type != pathology::PathologyType::polyp) continue;
    if (b.base_stiffness_n_per_m * b.offset_m.norm() < config_.polyp_tear_force_n) continue;
    detach(b, b.grid.base_layer, in.t_s, true);
    chips_[chip_count_ - 1].position_m = jaw;
  }
  // Out through the cervix: what the jaws hold once the tip is back in the canal.
  if (in.insertion_m >= internal_os_insertion_m_) return;
  for (std::size_t c = 0; c < chip_count_;) {
    if (chips_[c].grasped) {
      if (chips_[c].piece_of < bodies_.size())
        bodies_[chips_[c].piece_of].out = true;
      else
        ++chips_out_;
      chips_[c] = chips_[--chip_count_];
    } else {
      ++c;
    }
  }
}

void Resection::drift_chips(const ResectionTickInput& in) {
  const Vector3d target = in.pose.tip_m + config_.chip_hold_off_m * in.pose.shaft_dir;
  const double step = config_.chip_drift_m_per_s * std::clamp(in.outflow, 0.0, 1.0) * in.dt_s;
  for (std::size_t c = 0; c < chip_count_; ++c) {
    Chip& chip = chips_[c];
    if (chip.grasped) continue;
    const Vector3d d = target - chip.position_m;
    const double dist = d.norm();
    chip.position_m = dist > step ? Vector3d(chip.position_m + d * (step / dist)) : target;
  }
}

void Resection::note(ComplicationKind kind, double t_s, std::size_t body) {
  if (complication_count_ < kMaxComplications)
    complications_[complication_count_++] = {kind, t_s, static_cast<std::uint8_t>(std::min<std::size_t>(body, 255))};
}

std::uint32_t Resection::chips_left() const { return static_cast<std::uint32_t>(chip_count_); }

double Resection::opened_area_m2() const {
  double area = 0.0;
  for (const auto& b : bodies_) area += b.grid.removed_wall * b.grid.spec.cell_m * b.grid.spec.cell_m;
  return area;
}

double Resection::healthy_removed_m3() const {
  double v = 0.0;
  for (const auto& b : bodies_) v += b.grid.removed_wall * b.grid.cell_volume_m3();
  return v;
}

double Resection::removed_volume_m3() const {
  double v = 0.0;
  for (const auto& b : bodies_) v += b.grid.pathology_cells * b.grid.cell_volume_m3() - b.residual_base_m3();
  return v;
}

void Resection::check_complete(double t_s) {
  if (complete_t_s_ >= 0.0 || bodies_.empty() || chips_left() > 0) return;
  for (const auto& b : bodies_)
    if (b.removed_fraction() < b.target_fraction) return;
  complete_t_s_ = t_s;
}

void Resection::fill_report(ResectionReport& r, std::vector<ReportedComplication>& complications,
                            double end_t_s) const {
  for (const auto& b : bodies_)
    r.pathologies.push_back({.name = b.name,
                             .myoma = b.type == pathology::PathologyType::myoma,
                             .volume_m3 = b.grid.pathology_cells * b.grid.cell_volume_m3(),
                             .removed_fraction = b.removed_fraction(),
                             .target_fraction = b.target_fraction,
                             .residual_base_m3 = b.residual_base_m3(),
                             .residual_height_m = b.residual_height_m(),
                             .peduncle_cut = b.peduncle_cut,
                             .taken_out = b.out});
  r.healthy_removed_m3 = healthy_removed_m3();
  // A stroke still in progress (the pedal held to the end) is a cut whose strip is in the cavity.
  const bool open_stroke = stroke_cells_ > 0;
  r.cuts = cuts_ + (open_stroke ? 1u : 0u);
  r.chips_left = chips_left() + (open_stroke ? 1u : 0u);
  r.chips_out = chips_out_;
  r.perforations = perforations_;
  if (complete_t_s_ >= 0.0) r.time_to_complete_s = complete_t_s_;
  for (std::size_t c = 0; c < complication_count_; ++c)
    complications.push_back({to_string(complications_[c].kind), complications_[c].t_s});
  if (r.chips_left > 0) complications.push_back({"chips_left", end_t_s});
}

std::uint64_t Resection::hash(std::uint64_t seed) const {
  std::uint64_t h = seed;
  const auto fold = [&h](std::span<const std::byte> bytes) {
    const std::uint64_t x = base::state_hash(bytes);
    std::byte both[16];
    std::memcpy(both, &h, 8);
    std::memcpy(both + 8, &x, 8);
    h = base::state_hash(std::span<const std::byte>(both, 16));
  };
  for (const auto& b : bodies_) {
    // The grid by what was removed from it (kept as cells go, so no scan of the grid here).
    const std::uint64_t removed[] = {b.grid.removed_hash, b.grid.removed_pathology, b.grid.removed_wall};
    fold(std::as_bytes(std::span(removed)));
    const double s[] = {b.offset_m.x(),     b.offset_m.y(),
                        b.offset_m.z(),     b.rotation_rad.x(),
                        b.rotation_rad.y(), b.rotation_rad.z(),
                        b.velocity_m_s.x(), b.velocity_m_s.y(),
                        b.velocity_m_s.z(), static_cast<double>(b.attached + 2 * b.grasped + 4 * b.out)};
    fold(std::as_bytes(std::span(s)));
  }
  for (std::size_t c = 0; c < chip_count_; ++c) {
    const double s[] = {chips_[c].position_m.x(), chips_[c].position_m.y(), chips_[c].position_m.z(),
                        chips_[c].volume_m3, static_cast<double>(chips_[c].grasped)};
    fold(std::as_bytes(std::span(s)));
  }
  const std::uint32_t counters[] = {
      static_cast<std::uint32_t>(instrument_), pedal_ + (coag_ ? 2u : 0u), grasp_, cuts_, perforations_, chips_out_,
      static_cast<std::uint32_t>(chip_count_)};
  fold(std::as_bytes(std::span(counters)));
  return h;
}

}  // namespace hysim::engine
