// Resection in a session scene, against known answers: no removal without the pedal or with the
// cold loop; a peduncle cut frees the myoma, whose piece then drifts with the outflow; a FIGO 1
// myoma cut level with the wall leaves the wall intact; a cut 1 mm past the serosa is a perforation
// and one 2 mm short is not; a grasped polyp tears off at the stated force; a polyp cut across its
// stalk leaves exactly the cells below the cut; a demonstration with cutting replays bit for bit.
#include "engine/resection.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/bench_cases.hpp"
#include "engine/input.hpp"
#include "engine/scene_setup.hpp"
#include "engine/session.hpp"
#include "engine/session_load.hpp"
#include "engine/support/resect_scene.hpp"
#include "haptics/scripted_device.hpp"
#include "scenarios/case.hpp"

namespace hysim::engine {
namespace {

namespace fs = std::filesystem;
using Eigen::Vector3d;

constexpr const char* kFigo0 = R"(format = 1
title = "t"
briefing = "b"
[task]
kind = "resect"
[organ]
ap_depth_mm = 20
[[pathology]]
type = "myoma"
figo = 0
location = "fundus"
diameter_mm = 14
stalk_width_mm = 5
stalk_length_mm = 4
)";

// The FIGO 1 case is the resection bench scene (engine/bench_cases.hpp).
const char* const kFigo1 = kResectBenchCase;

constexpr const char* kPolyp = testing::kPedunculatedPolypCase;

// A scope pose that puts the loop centre at c, the shaft along n and the wire arc on the side d.
ResectionTickInput loop_at(const Resection& r, const Vector3d& c, const Vector3d& n, const Vector3d& d,
                           std::uint32_t buttons, double t_s) {
  ResectionTickInput in;
  in.controls = true;
  in.buttons = buttons;
  in.pose.shaft_dir = n.normalized();
  in.pose.up = -d.normalized();
  in.extension_m = 0.0;
  in.pose.tip_m = c - r.config().channel_offset_m * d.normalized() - r.config().loop_ahead_m * n.normalized();
  in.insertion_m = 0.05;  // well inside the cavity
  in.t_s = t_s;
  return in;
}

// Draws the loop from a to b in steps of 0.05 mm (50 mm/s at 1 kHz), then lets the pedal go.
const physics::Model kNoModel{};

// One tick of the resection as the session runs it: controls and bodies, then the cut.
void tick(Resection& r, physics::State& st, const ResectionTickInput& in) {
  r.before_step(in, kNoModel, st);
  r.after_step(in, st);
}

void stroke(Resection& r, physics::State& st, const Vector3d& a, const Vector3d& b, const Vector3d& n,
            const Vector3d& d, std::uint32_t buttons, double& t) {
  const int steps = std::max(1, static_cast<int>((b - a).norm() / 0.05e-3));
  for (int i = 0; i <= steps; ++i, t += 1e-3)
    tick(r, st, loop_at(r, a + (b - a) * (static_cast<double>(i) / steps), n, d, buttons, t));
  tick(r, st, loop_at(r, b, n, d, 0, t));
}

// Presses the switch once (one tick down, one up).
void switch_instrument(Resection& r, physics::State& st, double& t) {
  const Vector3d far(1, 1, 1);
  tick(r, st, loop_at(r, far, Vector3d::UnitZ(), -Vector3d::UnitY(), kSwitchBit, t));
  tick(r, st, loop_at(r, far, Vector3d::UnitZ(), -Vector3d::UnitY(), 0, t));
}

Vector3d frame_point(const CutBody& b, double x, double y, double z) { return b.grid.to_world(Vector3d(x, y, z)); }

TEST(Resection, TheLoopCutsOnlyWithThePedalAndTheCurrent) {
  SessionScene scene = testing::resect_scene(kFigo0);
  Resection& r = *scene.resection;
  physics::State st = physics::make_state(scene.model);
  const CutBody& b = r.bodies()[0];
  const double top = b.grid.spec.max_local_m.z() - 2e-3;
  // Across the top of the head, the wire arc below the centre (toward the base).
  const Vector3d a = frame_point(b, -0.015, 0, top - 0.5e-3), e = frame_point(b, 0.015, 0, top - 0.5e-3);
  const Vector3d n = b.grid.spec.axes.col(0), d = -b.grid.spec.axes.col(2);
  double t = 0;
  stroke(r, st, a, e, n, d, 0, t);
  EXPECT_EQ(b.grid.removed_pathology, 0u) << "no pedal";
  switch_instrument(r, st, t);
  ASSERT_EQ(r.instrument(), Instrument::cold_loop);
  stroke(r, st, a, e, n, d, kCutPedalBit, t);
  EXPECT_EQ(b.grid.removed_pathology, 0u) << "cold loop";
  EXPECT_EQ(r.cuts(), 0u);
  switch_instrument(r, st, t);
  switch_instrument(r, st, t);
  ASSERT_EQ(r.instrument(), Instrument::loop_electrode);
  stroke(r, st, a, e, n, d, kCutPedalBit, t);
  EXPECT_GT(b.grid.removed_pathology, 100u);
  EXPECT_EQ(b.grid.removed_wall, 0u);
  EXPECT_EQ(r.cuts(), 1u);
  ASSERT_EQ(r.chips().size(), 1u);
  EXPECT_NEAR(r.chips()[0].volume_m3, b.grid.removed_pathology * b.grid.cell_volume_m3(), 1e-15);
  EXPECT_TRUE(b.attached);
  EXPECT_TRUE(r.complications().empty());
}

TEST(Resection, CuttingThePeduncleFreesTheMyomaWhichDriftsWithTheOutflow) {
  SessionScene scene = testing::resect_scene(kFigo0);
  ResectionConfig wide;
  Resection& r = *scene.resection;
  physics::State st = physics::make_state(scene.model);
  const CutBody& b = r.bodies()[0];
  // Through the peduncle, three layers above the base (at their cell centres), the loop held
  // level with the base: sideways strokes of the arc (down = sideways) remove that layer.
  const Vector3d n = b.grid.spec.axes.col(2), d = b.grid.spec.axes.col(0);
  const double z = b.grid.local_centre(0, 0, b.grid.base_layer + 3).z();
  ASSERT_GT(z, 0.0);
  double t = 0;
  for (double y = -4e-3; y <= 4e-3; y += 0.5e-3)
    stroke(r, st, frame_point(b, -6e-3, y, z), frame_point(b, 6e-3, y, z), n, d, kCutPedalBit, t);
  ASSERT_FALSE(b.attached);
  EXPECT_TRUE(b.peduncle_cut);
  ASSERT_EQ(r.complications().size(), 1u);
  EXPECT_EQ(r.complications()[0].kind, ComplicationKind::myoma_detached);
  // The free myoma is one piece, most of its volume, and drifts toward the sheath with the outflow:
  // 10 mm/s at full outflow, so 100 ticks move it 1 mm.
  const Chip* piece = nullptr;
  for (const Chip& c : r.chips())
    if (c.piece_of == 0) piece = &c;
  ASSERT_NE(piece, nullptr);
  EXPECT_GT(piece->volume_m3, 0.5 * b.grid.pathology_cells * b.grid.cell_volume_m3());
  const Vector3d before = piece->position_m;
  const Vector3d tip = before + Vector3d(0, 0, -0.03);
  for (int i = 0; i < 100; ++i, t += 1e-3) {
    ResectionTickInput in = loop_at(r, tip + Vector3d(0, 0, 0.004), Vector3d::UnitZ(), -Vector3d::UnitY(), 0, t);
    in.pose.tip_m = tip;
    in.outflow = 1.0;
    tick(r, st, in);
  }
  EXPECT_NEAR((piece->position_m - before).norm(), 1.0e-3, 1e-9);
  EXPECT_LT((piece->position_m - tip).norm(), (before - tip).norm());
}

TEST(Resection, AFigo1MyomaCutLevelWithTheWallLeavesTheWallIntact) {
  SessionScene scene = testing::resect_scene(kFigo1);
  Resection& r = *scene.resection;
  physics::State st = physics::make_state(scene.model);
  const CutBody& b = r.bodies()[0];
  const auto& g = b.grid;
  // The first layer above the base plane, cut across the largest circle of myoma in it (the loop's
  // reach kept inside it), at the height of its cell centres.
  int k = 0;
  while (g.local_centre(0, 0, k).z() < 0.0) ++k;
  const double z = g.local_centre(0, 0, k).z();
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  int n_cells = 0;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i)
      if (g.tissue(g.index(i, j, k)) == physics::CutTissue::pathology)
        centre += g.local_centre(i, j, k).head<2>(), ++n_cells;
  ASSERT_GT(n_cells, 20);
  centre /= n_cells;
  double inside = 1e9;  // distance from the centre to the nearest cell of this layer that is not myoma
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i)
      if (g.tissue(g.index(i, j, k)) != physics::CutTissue::pathology)
        inside = std::min(inside, (g.local_centre(i, j, k).head<2>() - centre).norm());
  const double rad = r.config().loop_radius_m, room = inside - g.spec.cell_m;
  ASSERT_GT(room, rad * 1.5) << "the myoma's section at the wall is too small for the loop";
  const Vector3d n = g.spec.axes.col(2), d = g.spec.axes.col(0);
  double t = 0;
  // The half disc reaches [x, x + r] and [y - r, y + r]: its corners stay inside the circle.
  for (double y = -(room - rad); y <= room - rad; y += 0.25e-3) {
    const double x_max = std::sqrt(std::max(0.0, room * room - (std::abs(y) + rad) * (std::abs(y) + rad)));
    if (x_max < rad) continue;
    stroke(r, st, frame_point(b, centre.x() - x_max, centre.y() + y, z),
           frame_point(b, centre.x() + x_max - rad, centre.y() + y, z), n, d, kCutPedalBit, t);
  }
  EXPECT_GT(g.removed_pathology, 0u);
  EXPECT_EQ(g.removed_wall, 0u);
  EXPECT_EQ(r.perforations(), 0u);
}

// A scripted cut ends in these exact bits on every build (the physics' known hash, extended to
// cutting): three strokes down through the FIGO 1 myoma and a switch to the cold loop for a fourth
// that cuts nothing. A change here means the cut computes something else: if that is intended,
// update the constant and say why in the commit. The grid's running hash of removed cells is
// checked against a recount from the cells themselves.
TEST(Resection, AScriptedCutReachesItsKnownHash) {
  SessionScene scene = testing::resect_scene(kFigo1);
  Resection& r = *scene.resection;
  physics::State st = physics::make_state(scene.model);
  const CutBody& b = r.bodies()[0];
  const auto& g = b.grid;
  const Vector3d n = -g.spec.axes.col(2), d = g.spec.axes.col(0);
  const Vector3d top = b.grid.to_world(Vector3d(0, 0, g.spec.max_local_m.z()));
  double t = 0;
  for (int s = 0; s < 3; ++s) {
    const Vector3d side = (s - 1) * 2.0e-3 * g.spec.axes.col(1);
    stroke(r, st, top + side, top + side + 8e-3 * n, n, d, kCutPedalBit, t);
  }
  switch_instrument(r, st, t);
  stroke(r, st, top, top + 8e-3 * n, n, d, kCutPedalBit, t);
  ASSERT_EQ(r.instrument(), Instrument::cold_loop);
  EXPECT_GT(g.removed_pathology, 100u);
  std::uint64_t recount = 0;
  std::uint32_t pathology = 0, wall = 0;
  for (std::size_t c = 0; c < g.cell.size(); ++c)
    if ((g.cell[c] & physics::kCutRemoved) != 0) {
      recount += physics::CutGrid::cell_mix(c);
      (g.tissue(c) == physics::CutTissue::pathology ? pathology : wall) += 1;
    }
  EXPECT_EQ(recount, g.removed_hash);
  EXPECT_EQ(pathology, g.removed_pathology);
  EXPECT_EQ(wall, g.removed_wall);
  EXPECT_EQ(r.cuts(), 3u);
  EXPECT_EQ(r.hash(0), 0x96279af9fd95248dull)
      << std::hex << r.hash(0) << std::dec << " removed " << g.removed_pathology << " + " << g.removed_wall;
}

// The instrument device lost in the middle of a cut: the current stops on that tick, whatever
// its last buttons said.
TEST(Resection, TheCurrentStopsWhenTheInstrumentDeviceIsLost) {
  SessionScene scene = testing::resect_scene(kFigo1);
  Resection& r = *scene.resection;
  physics::State st = physics::make_state(scene.model);
  const CutBody& b = r.bodies()[0];
  const auto& g = b.grid;
  const Vector3d n = -g.spec.axes.col(2), d = g.spec.axes.col(0);
  const Vector3d top = b.grid.to_world(Vector3d(0, 0, g.spec.max_local_m.z()));
  double t = 0;
  std::uint32_t at_loss = 0;
  for (int i = 0; i <= 160; ++i, t += 1e-3) {
    ResectionTickInput in = loop_at(r, top + n * (i * 0.05e-3), n, d, kCutPedalBit, t);
    in.controls = i < 80;
    tick(r, st, in);
    if (i == 79) at_loss = g.removed_pathology;
    if (i >= 80) {
      EXPECT_FALSE(r.cutting()) << "tick " << i;
    }
  }
  EXPECT_GT(at_loss, 0u) << "the first half cut";
  EXPECT_EQ(g.removed_pathology, at_loss);
}

TEST(Resection, ACutPastTheSerosaIsAPerforationAndOneShortOfItIsNot) {
  SessionScene scene = testing::resect_scene(kFigo1);
  Resection& r = *scene.resection;
  physics::State st = physics::make_state(scene.model);
  const CutBody& b = r.bodies()[0];
  const auto& g = b.grid;
  // Down the wall beside the myoma, where it is wall all the way: the column 8 mm off the axis.
  const auto cell = g.cell_of(Vector3d(0.0, g.spec.min_local_m.y() + 1.0e-3, 0.0));
  ASSERT_TRUE(cell);
  const int i = (*cell)[0], j = (*cell)[1];
  const float serosa = g.serosa_local_z_m[static_cast<std::size_t>(i) + static_cast<std::size_t>(g.nx) * j];
  ASSERT_TRUE(std::isfinite(serosa));
  const Vector3d column = g.local_centre(i, j, 0);
  // The loop plane across the axis (normal = the axis), its arc sideways, drawn down the column.
  const Vector3d n = g.spec.axes.col(2), d = g.spec.axes.col(0);
  const auto at = [&](double z) { return g.to_world(Vector3d(column.x() - 1.0e-3, column.y(), z)); };
  double t = 0;
  stroke(r, st, at(2e-3), at(serosa + 2.0e-3), n, d, kCutPedalBit, t);
  EXPECT_GT(g.removed_wall, 0u);
  EXPECT_EQ(r.perforations(), 0u) << "2 mm short of the serosa";
  stroke(r, st, at(serosa + 2.0e-3), at(serosa - 1.0e-3), n, d, kCutPedalBit, t);
  EXPECT_EQ(r.perforations(), 1u) << "1 mm past the serosa";
  ASSERT_FALSE(r.complications().empty());
  EXPECT_EQ(r.complications().back().kind, ComplicationKind::perforation);
  EXPECT_GT(r.healthy_removed_m3(), 0.0);
}

TEST(Resection, AGraspedPolypTearsOffItsBaseAtTheStatedForce) {
  SessionScene scene = testing::resect_scene(kPolyp);
  Resection& r = *scene.resection;
  physics::State st = physics::make_state(scene.model);
  double t = 0;
  switch_instrument(r, st, t);
  switch_instrument(r, st, t);
  ASSERT_EQ(r.instrument(), Instrument::grasper);
  const CutBody& b = r.bodies()[0];
  // The jaws at the polyp's tip, then drawn back along its axis 0.01 mm a tick (10 mm/s).
  std::uint32_t tip = 0;
  for (std::uint32_t v = 0; v < b.vertex_count; ++v)
    if (b.vertex_local_m[v].z() > b.vertex_local_m[tip].z()) tip = v;
  const Vector3d axis = b.grid.spec.axes.col(2);
  const Vector3d start = b.grid.to_world(b.vertex_local_m[tip]);
  double force_at_tear = -1.0, force_before = 0.0;
  Vector3d held = Vector3d::Zero(), held_before = Vector3d::Zero();
  for (int i = 0; i < 4000 && b.attached; ++i, t += 1e-3) {
    ResectionTickInput in;
    in.controls = true;
    in.buttons = kGraspBit;
    in.pose.shaft_dir = -axis;
    in.pose.up = axis.unitOrthogonal();
    const Vector3d jaw = start + axis * (i * 0.01e-3);
    in.pose.tip_m = jaw - r.config().jaw_length_m * in.pose.shaft_dir + r.config().channel_offset_m * in.pose.up;
    in.insertion_m = 0.05;
    in.t_s = t;
    r.before_step(in, scene.model, st);
    const double force = b.base_stiffness_n_per_m * b.offset_m.norm();  // what the base holds this tick
    held = r.held_force_n();
    r.after_step(in, st);
    if (!b.attached)
      force_at_tear = force;
    else
      force_before = force, held_before = held;
  }
  // The pull reaches the hand: the instrument is drawn back towards the base by what the base
  // holds (the grasp spring in series with it), and let go of once the polyp tears.
  EXPECT_NEAR(held_before.norm(), force_before, 0.05);
  EXPECT_LT(held_before.dot(axis), -0.95 * held_before.norm());
  {
    ResectionTickInput in;
    in.controls = true;
    in.buttons = kGraspBit;
    in.pose.shaft_dir = -axis;
    in.pose.up = axis.unitOrthogonal();
    in.pose.tip_m = start + axis * 0.04 - r.config().jaw_length_m * in.pose.shaft_dir;
    in.insertion_m = 0.05;
    in.t_s = t;
    r.before_step(in, scene.model, st);
    EXPECT_EQ(r.held_force_n().norm(), 0.0);
  }
  ASSERT_FALSE(b.attached) << "never tore";
  EXPECT_TRUE(b.peduncle_cut);
  // It held up to the stated force and tore on the tick it was reached (10 mm/s: 0.01 N a tick).
  EXPECT_LT(force_before, r.config().polyp_tear_force_n);
  EXPECT_GE(force_at_tear, r.config().polyp_tear_force_n);
  EXPECT_LT(force_at_tear, r.config().polyp_tear_force_n + 0.02);
  // Torn at its base: the lowest layer stays; the rest is in the jaws.
  ASSERT_EQ(r.chips().size(), 1u);
  EXPECT_TRUE(r.chips()[0].grasped);
  EXPECT_EQ(b.grid.pathology_cells - b.grid.removed_pathology, b.grid.layer_pathology[b.grid.base_layer]);
}

TEST(Resection, APolypCutAcrossItsStalkLeavesTheCellsBelowTheCut) {
  SessionScene scene = testing::resect_scene(kPolyp);
  Resection& r = *scene.resection;
  physics::State st = physics::make_state(scene.model);
  const CutBody& b = r.bodies()[0];
  const auto& g = b.grid;
  // Layer 4 above the base (2 mm up the 5 mm stalk), at its cell centres.
  const int k = g.base_layer + 4;
  const double z = g.local_centre(0, 0, k).z();
  std::uint64_t below = 0, above = 0;
  for (int kk = 0; kk < k; ++kk) below += g.layer_pathology[kk];
  for (int kk = k + 1; kk < g.nz; ++kk) above += g.layer_pathology[kk];
  const Vector3d n = g.spec.axes.col(2), d = g.spec.axes.col(0);
  double t = 0;
  for (double y = -3e-3; y <= 3e-3; y += 0.25e-3)
    stroke(r, st, frame_point(b, -5.5e-3, y, z), frame_point(b, 3.5e-3, y, z), n, d, kCutPedalBit, t);
  ASSERT_FALSE(b.attached);
  EXPECT_EQ(g.layer_pathology[k], 0u);
  EXPECT_NEAR(b.residual_base_m3(), static_cast<double>(below) * g.cell_volume_m3(), 1e-15);
  EXPECT_NEAR(b.residual_height_m(), z - 0.5 * g.spec.cell_m, 1e-9);
  const Chip* piece = nullptr;
  for (const Chip& c : r.chips())
    if (c.piece_of == 0) piece = &c;
  ASSERT_NE(piece, nullptr);
  EXPECT_NEAR(piece->volume_m3, static_cast<double>(above) * g.cell_volume_m3(), 1e-15);
  EXPECT_TRUE(r.complications().empty()) << "a polyp come free is the aim, not a complication";
}

// What each tick's cut reports to the bleeding (engine/bleeding.hpp): a myoma's own tissue opens
// no vessels, the wall under it is myometrium; a polyp cut across its stalk reaches its stalk.
TEST(Resection, CutsReportTheVascularTissueTheyReach) {
  const auto strokes_wounds = [](Resection& r, physics::State& st, const Vector3d& a, const Vector3d& b,
                                 const Vector3d& n, const Vector3d& d, double& t) {
    std::array<double, kVascularTissueCount> volume{};
    const int steps = std::max(1, static_cast<int>((b - a).norm() / 0.05e-3));
    for (int i = 0; i <= steps; ++i, t += 1e-3) {
      tick(r, st, loop_at(r, a + (b - a) * (static_cast<double>(i) / steps), n, d, kCutPedalBit, t));
      for (const CutWound& w : r.wounds()) volume[static_cast<std::size_t>(w.tissue)] += w.volume_m3;
    }
    tick(r, st, loop_at(r, b, n, d, 0, t));
    return volume;
  };
  {
    SessionScene scene = testing::resect_scene(kFigo0);
    Resection& r = *scene.resection;
    physics::State st = physics::make_state(scene.model);
    const CutBody& b = r.bodies()[0];
    const double top = b.grid.spec.max_local_m.z() - 2e-3;
    double t = 0;
    const auto v =
        strokes_wounds(r, st, frame_point(b, -0.015, 0, top - 0.5e-3), frame_point(b, 0.015, 0, top - 0.5e-3),
                       b.grid.spec.axes.col(0), -b.grid.spec.axes.col(2), t);
    ASSERT_GT(b.grid.removed_pathology, 100u);
    for (const double x : v) EXPECT_EQ(x, 0.0) << "a myoma's own tissue opens no vessels";
  }
  {
    SessionScene scene = testing::resect_scene(kPolyp);
    Resection& r = *scene.resection;
    physics::State st = physics::make_state(scene.model);
    const CutBody& b = r.bodies()[0];
    const auto at = [](VascularTissue x) { return static_cast<std::size_t>(x); };
    double t = 0;
    // Across its head: the polyp's endometrium.
    const double head = 0.8 * b.height_m;
    const auto h = strokes_wounds(r, st, frame_point(b, -8e-3, 0, head), frame_point(b, 8e-3, 0, head),
                                  b.grid.spec.axes.col(2), b.grid.spec.axes.col(0), t);
    const double removed_head = (b.grid.removed_pathology + b.grid.removed_wall) * b.grid.cell_volume_m3();
    ASSERT_GT(removed_head, 0.0);
    EXPECT_NEAR(h[at(VascularTissue::endometrium)], removed_head, 1e-15);
    EXPECT_EQ(h[at(VascularTissue::stalk)], 0.0);
    // Across its stalk (the head above comes free as one piece, which is no wound): the stalk.
    const double z = b.grid.local_centre(0, 0, b.grid.base_layer + 2).z();
    ASSERT_LT(z, r.config().stalk_fraction * b.height_m);
    const auto v = strokes_wounds(r, st, frame_point(b, -5.5e-3, 0, z), frame_point(b, 3.5e-3, 0, z),
                                  b.grid.spec.axes.col(2), b.grid.spec.axes.col(0), t);
    EXPECT_GT(v[at(VascularTissue::stalk)], 0.0);
    EXPECT_EQ(v[at(VascularTissue::endometrium)], 0.0);
    EXPECT_EQ(v[at(VascularTissue::myometrium)], 0.0);
  }
}

struct Outcome {
  int rc;
  std::string out, err;
};

Outcome run(RunOptions o) {
  std::ostringstream out, err;
  o.headless = true;
  const int rc = run_session(o, out, err);
  return {rc, out.str(), err.str()};
}

const std::string kCases = std::string(HYSIM_SOURCE_DIR) + "/scenarios/cases/";

std::string slurp_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

TEST(ResectionSession, TheDemonstrationWithCuttingReplaysBitForBit) {
  const fs::path dir = fs::temp_directory_path() / "hysim_resection_test";
  fs::create_directories(dir);
  const fs::path rec = dir / "sessile.hysimrec";
  fs::remove(rec);
  RunOptions o;
  o.case_path = kCases + "resect-polyp-sessile.toml";
  o.seed = 1;
  o.ticks = 6000;
  o.input = "demo";
  o.record = rec.string();
  o.report = (dir / "report").string();
  const Outcome first = run(o);
  ASSERT_EQ(first.rc, 0) << first.err;
  EXPECT_NE(first.out.find("hysim: resection: polyp 1"), std::string::npos) << first.out;
  std::ifstream json(dir / "report" / "report.json");
  const std::string text((std::istreambuf_iterator<char>(json)), std::istreambuf_iterator<char>());
  for (const char* key :
       {"\"resection\"", "\"removed_fraction\"", "\"residual_base_mm3\"", "\"peduncle_cut\"", "\"healthy_removed_mm3\"",
        "\"cuts\"", "\"chips_left\"", "\"perforations\"", "\"time_to_complete_s\"", "\"complications\""})
    EXPECT_NE(text.find(key), std::string::npos) << key;
  std::ostringstream out, err;
  ReplayOptions replay;
  replay.file = rec.string();
  replay.verify = true;
  EXPECT_EQ(replay_session(replay, out, err), 0) << err.str();
  EXPECT_NE(out.str().find("all match"), std::string::npos) << out.str();
}

// A device lost in the middle of a cut (the careless script, its pedal held, loses its device for
// a second): the current stops on the first tick, nothing is cut while it is away, the cut goes on
// when it is back, and the recording of it all replays with every hash matching.
TEST(ResectionSession, ADeviceLostDuringACutStopsTheCurrentAndTheRecordingKeepsEverything) {
  const std::string careless =
      slurp_file(std::string(HYSIM_SOURCE_DIR) + "/tests/engine/data/careless-resection.script");
  // The first 6 s of the script, the device lost from 3.0 s to 4.0 s.
  std::string script;
  std::istringstream lines(careless);
  for (std::string line; std::getline(lines, line);) {
    const bool pose = !line.empty() && std::isdigit(static_cast<unsigned char>(line[0]));
    const long t_ms = pose ? std::stol(line) : -1;
    if (t_ms > 6000) break;
    if (t_ms == 3000) script += "3000 disconnect\n";
    if (t_ms == 4000) script += "4000 reconnect\n";
    script += line + "\n";
  }
  const auto run_script = [](const std::string& text) {
    auto parsed = haptics::parse_device_script(text, "lost.script");
    EXPECT_TRUE(parsed) << (parsed ? "" : parsed.error().message);
    LoadedSession l;
    std::ostringstream out, err;
    SimulationOptions options;
    options.scope_absolute = true;
    EXPECT_EQ(load_session("resect-polyp-sessile.toml", slurp_file(kCases + "resect-polyp-sessile.toml"), 1, options, l,
                           out, err),
              0)
        << err.str();
    ScriptInput input(*parsed);
    std::vector<double> removed;  // per tick [m^3]
    for (std::uint64_t i = 0; i < 6000; ++i) {
      l.sim->tick(input.next(i, l.sim->time_s()));
      removed.push_back(l.sim->resection()->removed_volume_m3() + l.sim->resection()->healthy_removed_m3());
    }
    return removed;
  };
  std::string whole;
  {
    std::istringstream again(careless);
    for (std::string line; std::getline(again, line);) {
      if (!line.empty() && std::isdigit(static_cast<unsigned char>(line[0])) && std::stol(line) > 6000) break;
      whole += line + "\n";
    }
  }
  const std::vector<double> kept = run_script(whole), lost = run_script(script);
  ASSERT_EQ(lost.size(), 6000u);
  EXPECT_GT(kept[3999], kept[2999]) << "the script cuts in that second (else the test shows nothing)";
  EXPECT_EQ(lost[3999], lost[2999]) << "nothing is cut while the device is lost";
  EXPECT_GT(lost[5999], lost[4000]) << "the cut goes on once it is back";
  // Recorded through hysim run and replayed: every hash matches.
  const fs::path dir = fs::temp_directory_path() / "hysim_resection_lost";
  fs::create_directories(dir);
  { std::ofstream(dir / "lost.script") << script; }
  RunOptions o;
  o.case_path = kCases + "resect-polyp-sessile.toml";
  o.seed = 1;
  o.ticks = 6000;
  o.input = "mock:" + (dir / "lost.script").string();
  o.record = (dir / "lost.hysimrec").string();
  fs::remove(o.record);
  const Outcome first = run(o);
  ASSERT_EQ(first.rc, 0) << first.err;
  std::ostringstream out, err;
  ReplayOptions replay;
  replay.file = o.record;
  replay.verify = true;
  EXPECT_EQ(replay_session(replay, out, err), 0) << err.str();
  EXPECT_NE(out.str().find("all match"), std::string::npos) << out.str();
  fs::remove_all(dir);
}

TEST(ResectionSession, TheDemonstrationNeedsAResectCase) {
  RunOptions o;
  o.case_path = kCases + "polyp-sessile.toml";
  o.seed = 1;
  o.ticks = 10;
  o.input = "demo";
  const Outcome r = run(o);
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("--input demo: the demonstration resects"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("kind = \"resect\""), std::string::npos) << r.err;
}

}  // namespace
}  // namespace hysim::engine

namespace hysim::engine {
namespace {

// The demonstration on the library's resect cases (seed 1), against the issue's targets: at least
// 95 % removed of every polyp and FIGO 0/1 myoma, 80 % of a FIGO 2, with no complication. The
// polyp cases run always; the myoma cases take minutes in the sanitizer build and run with
// HYSIM_DEMO_LIBRARY=full (docs/resection.md has the measured results).
struct LibraryCase {
  const char* file;
  double target;
  bool myoma;
};

double removed_percent(const std::string& out) {
  const auto at = out.find(": removed ");
  return at == std::string::npos ? -1.0 : std::stod(out.substr(at + 10));
}

TEST(ResectionSession, TheDemonstrationResectsTheLibraryCases) {
  const bool full = std::getenv("HYSIM_DEMO_LIBRARY") && std::string(std::getenv("HYSIM_DEMO_LIBRARY")) == "full";
  const LibraryCase cases[] = {{"resect-polyp-pedunculated.toml", 95.0, false},
                               {"resect-polyp-sessile.toml", 95.0, false},
                               {"resect-myoma-figo0.toml", 95.0, true},
                               {"resect-myoma-figo1.toml", 95.0, true},
                               {"resect-myoma-figo2.toml", 80.0, true}};
  for (const auto& c : cases) {
    if (c.myoma && !full) continue;
    RunOptions o;
    o.case_path = std::string(HYSIM_SOURCE_DIR) + "/scenarios/cases/" + c.file;
    o.seed = 1;
    o.input = "demo";
    std::ostringstream out, err;
    o.headless = true;
    ASSERT_EQ(run_session(o, out, err), 0) << c.file << ": " << err.str();
    EXPECT_GE(removed_percent(out.str()), c.target) << c.file << "\n" << out.str();
    EXPECT_EQ(out.str().find("hysim: complication:"), std::string::npos) << c.file << "\n" << out.str();
    EXPECT_EQ(out.str().find("complete no"), std::string::npos) << c.file << "\n" << out.str();
  }
}

}  // namespace
}  // namespace hysim::engine
