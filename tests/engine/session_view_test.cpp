// What the window shows of a session snapshot: a resection's HUD lines name the instrument, say
// CUT only while the pedal energises the loop electrode, give the grasper's jaws, the extension in
// mm, the removed fraction in % and the chips left; a perforation gives a red alert from then on,
// in any session; another task shows the grasper and the fluid. A session's snapshot
// carries the resection's chips and its perforation, and the view draws each chip where it is.
#include "engine/session_view.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "engine/bench_cases.hpp"
#include "engine/scene_setup.hpp"
#include "engine/support/resect_scene.hpp"
#include "scenarios/case.hpp"

namespace hysim::engine {
namespace {

using Eigen::Vector3d;

using testing::resect_scene;

// The loop drawn from a to b with the pedal bits `buttons`, its plane's normal n and its arc on the
// side d, in steps of 0.05 mm (as tests/engine/resection_test.cpp draws it), then let go.
void stroke(Resection& r, physics::State& st, const Vector3d& a, const Vector3d& b, const Vector3d& n,
            const Vector3d& d, std::uint32_t buttons, double& t) {
  const physics::Model no_model{};
  const auto at = [&](const Vector3d& c, std::uint32_t bits) {
    ResectionTickInput in;
    in.controls = true;
    in.buttons = bits;
    in.pose.shaft_dir = n.normalized();
    in.pose.up = -d.normalized();
    in.pose.tip_m = c - r.config().channel_offset_m * d.normalized() - r.config().loop_ahead_m * n.normalized();
    in.insertion_m = 0.05;
    in.t_s = t;
    r.before_step(in, no_model, st);
    r.after_step(in, st);
  };
  const int steps = std::max(1, static_cast<int>((b - a).norm() / 0.05e-3));
  for (int i = 0; i <= steps; ++i, t += 1e-3) at(a + (b - a) * (static_cast<double>(i) / steps), buttons);
  at(b, 0);
}

Snapshot resection_snapshot() {
  Snapshot s;
  s.resect = true;
  s.time_s = 75.0;
  s.instrument = Instrument::loop_electrode;
  s.pedal = true;
  s.extension_m = 0.0123;
  s.removed_fraction = 0.345;
  s.chips_left = 3;
  s.medium = scenarios::Medium::glycine_1_5;
  s.deficit_ml = 123.4;
  s.warning_ml = 750.0;
  s.stop_ml = 1000.0;
  s.bleeders_open = 2;
  s.bleeders_flowing = 1;
  s.view_transmittance = 0.4;
  return s;
}

TEST(SessionView, ResectionHudNamesInstrumentPedalExtensionRemovedAndChips) {
  Snapshot s = resection_snapshot();
  const auto lines = status_lines(s);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0].text, "LOOP ELECTRODE  CUT");
  EXPECT_EQ(lines[0].tone, render::Tone::caution);
  EXPECT_EQ(lines[1].text, "EXT 12.3 mm  REMOVED 34.5 %  CHIPS 3");
  EXPECT_EQ(lines[2].text, "glycine-1.5  DEFICIT 123 mL  (warn 750, stop 1000)");
  EXPECT_EQ(lines[2].tone, render::Tone::normal);
  EXPECT_EQ(lines[3].text, "BLEEDERS 2 open, 1 bleeding  VIEW 40 %");
  s.pedal = false;
  EXPECT_EQ(status_lines(s)[0].text, "LOOP ELECTRODE  pedal up");
  s.coag = true;
  EXPECT_EQ(status_lines(s)[0].text, "LOOP ELECTRODE  COAG");
  s.coag = false;
  // The cold loop carries no current: the pedal never reads CUT.
  s.instrument = Instrument::cold_loop;
  s.pedal = true;
  EXPECT_EQ(status_lines(s)[0].text, "COLD LOOP  pedal down, no current");
  s.instrument = Instrument::grasper;
  s.grasp = true;
  EXPECT_EQ(status_lines(s)[0].text, "GRASPER  jaws CLOSED");
  s.grasp = false;
  EXPECT_EQ(status_lines(s)[0].text, "GRASPER  jaws open");
  for (const Instrument i : {Instrument::loop_electrode, Instrument::cold_loop, Instrument::grasper}) {
    s.instrument = i;
    for (const bool pedal : {false, true}) {
      s.pedal = pedal;
      EXPECT_EQ(status_lines(s)[0].text.find("CUT") != std::string::npos, pedal && i == Instrument::loop_electrode);
    }
  }
}

TEST(SessionView, ACloudedViewWithABleederFlowingIsAnAlert) {
  Snapshot s = resection_snapshot();  // 40 % of the light left, a bleeder flowing
  EXPECT_EQ(alert_line(s), "BLEEDING clouds the view: raise the pressure, or coagulate (V)");
  s.bleeders_flowing = 0;
  EXPECT_TRUE(alert_line(s).empty());
}

TEST(SessionView, APerforationIsARedAlertFromThenOn) {
  Snapshot s = resection_snapshot();
  s.view_transmittance = 1.0;
  EXPECT_TRUE(alert_line(s).empty());
  EXPECT_TRUE(hud_of(s, {.briefing = "b"}).alert.empty());
  EXPECT_FALSE(hud_of(s, {.briefing = "b"}).perforated);
  s.perforation_t_s = 65.4;
  EXPECT_EQ(alert_line(s), "PERFORATION at 01:05: the cut reached the serosa");
  s.perforation_by_scope = true;  // a resection's scope pushed through the wall
  EXPECT_EQ(alert_line(s), "PERFORATION at 01:05: the scope went through the uterine wall");
  s.perforation_by_scope = false;
  const render::Hud o = hud_of(s, {.briefing = "brief", .force_risk_n = 2.5, .force_limit_n = 3.3});
  EXPECT_EQ(o.alert, alert_line(s));
  EXPECT_TRUE(o.perforated) << "the red banner and tint";
  ASSERT_EQ(o.status.size(), status_lines(s).size());
  EXPECT_EQ(o.briefing, "brief");
  EXPECT_FLOAT_EQ(o.force_risk_n, 2.5f);
  EXPECT_FLOAT_EQ(o.force_limit_n, 3.3f);
  EXPECT_GT(o.force_max_n, o.force_limit_n) << "the red band shows";
}

// The fluid deficit: past the warning level an alert says so; past the stop level the overload
// alert (the procedure stopped) outranks a perforation.
TEST(SessionView, TheFluidDeficitWarnsThenStops) {
  Snapshot s = resection_snapshot();
  s.deficit_ml = 760.0;
  EXPECT_EQ(alert_line(s), "FLUID DEFICIT 760 mL: past warning 750 mL");
  EXPECT_EQ(status_lines(s)[2].tone, render::Tone::caution);
  s.perforation_t_s = 65.4;
  EXPECT_EQ(alert_line(s), "PERFORATION at 01:05: the cut reached the serosa");
  s.deficit_ml = 1003.0;
  s.fluid_stopped = true;
  EXPECT_EQ(alert_line(s), "FLUID OVERLOAD: deficit 1003 mL, stop level 1000 mL");
}

// Any session: a perforation is the red alert, the grasper is drawn at its extension with its jaws
// shut while gripped; the status names the grasper and the fluid.
TEST(SessionView, OtherTasksShowTheGrasperAndAPerforation) {
  Snapshot s;
  s.warning_ml = 2500.0;
  s.stop_ml = 3000.0;
  EXPECT_TRUE(alert_line(s).empty());
  s.perforation_t_s = 3.0;
  s.perforation_by_scope = true;
  EXPECT_EQ(alert_line(s), "PERFORATION at 00:03: the scope went through the uterine wall");
  EXPECT_TRUE(hud_of(s, {}).perforated);
  s.extension_m = 0.008;
  EXPECT_EQ(instrument_of(s).kind, render::InstrumentKind::grasper);
  EXPECT_FLOAT_EQ(instrument_of(s).extension_m, 0.008f);
  EXPECT_EQ(instrument_of(s).jaw_opening_deg, 25.0f);
  s.gripper = 0.4;
  EXPECT_FLOAT_EQ(instrument_of(s).jaw_opening_deg, 15.0f) << "as far as the gripper closes them";
  s.gripper = 1.0;
  EXPECT_EQ(instrument_of(s).jaw_opening_deg, 0.0f);
  const auto lines = status_lines(s);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0].text, "GRASPER  jaws CLOSED  EXT 8.0 mm");
  EXPECT_EQ(lines[1].text, "saline  DEFICIT 0 mL  (warn 2500, stop 3000)");
  // Held into the wall: a warning from half a perforation's depth, outranked by a perforation.
  s.perforation_t_s = -1.0;
  s.wall_penetration_m = 0.0029;
  EXPECT_TRUE(alert_line(s).empty());
  s.wall_penetration_m = 0.0042;
  EXPECT_EQ(alert_line(s), "WALL: the tip presses 4.2 mm into the wall (perforation at 6 mm): ease off");
  s.perforation_t_s = 3.0;
  EXPECT_EQ(alert_line(s).rfind("PERFORATION", 0), 0u);
  s.deficit_ml = 3100.0;
  s.fluid_stopped = true;
  EXPECT_EQ(status_lines(s)[1].tone, render::Tone::danger);
  // A resection draws its instrument at its extension, the grasper's jaws shut when closed.
  s = resection_snapshot();
  EXPECT_EQ(instrument_of(s).kind, render::InstrumentKind::loop);
  EXPECT_FLOAT_EQ(instrument_of(s).extension_m, 0.0123f);
  s.instrument = Instrument::grasper;
  s.grasp = true;
  EXPECT_EQ(instrument_of(s).kind, render::InstrumentKind::grasper);
  EXPECT_EQ(instrument_of(s).jaw_opening_deg, 0.0f);
}

TEST(SessionView, TheSnapshotCarriesTheChipsAndThePerforation) {
  // A cut past the serosa on the resection, then the session built on it.
  SessionScene scene = resect_scene(kResectBenchCase);
  {
    Resection& r = *scene.resection;
    physics::State st = physics::make_state(scene.model);
    const auto& g = r.bodies()[0].grid;
    const auto cell = g.cell_of(Vector3d(0.0, g.spec.min_local_m.y() + 1.0e-3, 0.0));
    ASSERT_TRUE(cell);
    const int i = (*cell)[0], j = (*cell)[1];
    const float serosa = g.serosa_local_z_m[static_cast<std::size_t>(i) + static_cast<std::size_t>(g.nx) * j];
    const Vector3d column = g.local_centre(i, j, 0);
    const Vector3d n = g.spec.axes.col(2), d = g.spec.axes.col(0);
    const auto at = [&](double z) { return g.to_world(Vector3d(column.x() - 1.0e-3, column.y(), z)); };
    double t = 0;
    stroke(r, st, at(2e-3), at(serosa - 1.0e-3), n, d, kCutPedalBit, t);
    ASSERT_EQ(r.perforations(), 1u);
  }
  SimulationOptions options;
  options.resect = true;
  const Simulation sim(std::move(scene), options);
  const Resection& r = *sim.resection();
  const Snapshot s = sim.make_snapshot();
  ASSERT_TRUE(s.resect);
  EXPECT_EQ(s.chips.size(), kMaxChips);
  ASSERT_EQ(s.chip_count, r.chips().size());
  ASSERT_GT(s.chip_count, 0u);
  for (std::size_t c = 0; c < s.chip_count; ++c) {
    for (int k = 0; k < 3; ++k) EXPECT_FLOAT_EQ(s.chips[c].centre_m[k], static_cast<float>(r.chips()[c].position_m[k]));
    EXPECT_FLOAT_EQ(s.chips[c].radius_m, static_cast<float>(r.chips()[c].radius_m));
    EXPECT_TRUE(s.chips[c].myoma);
  }
  EXPECT_EQ(s.perforation_t_s, r.complications().front().t_s);
  EXPECT_GE(s.perforation_t_s, 0.0);
  // The window shows it: a red alert, and each chip as a myoma-coloured blob where it is.
  EXPECT_NE(alert_line(s).find("PERFORATION"), std::string::npos);
  SessionMeshView view(sim.scene());
  const render::MeshView v = view.view(s);
  ASSERT_EQ(v.blobs.size(), s.chip_count);
  EXPECT_EQ(v.blobs[0].tissue, render::Tissue::myoma);
  EXPECT_EQ(v.blobs[0].centre_m[0], s.chips[0].centre_m[0]);
  EXPECT_TRUE(render::check_mesh_view(v).empty()) << render::check_mesh_view(v);
}

}  // namespace
}  // namespace hysim::engine
