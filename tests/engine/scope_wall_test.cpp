// The scope and the wall (docs/session.md, "The scope and the wall"): a rate-driven scope is stopped
// by the wall instead of passing through it (issue #19's key sequence on seed 42), a haptic device
// pushed on through the wall perforates (a complication in report.json that the replay reproduces),
// a gentle press does not, and the case key [task] on_perforation is read and checked.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "base/json.hpp"
#include "engine/session_load.hpp"
#include "engine/simulation.hpp"
#include "pathology/mesh_query.hpp"
#include "scenarios/case.hpp"
#include "scenarios/diagnostic.hpp"
#include "support/run_hysim.hpp"

namespace hysim::engine {
namespace {

namespace fs = std::filesystem;

const std::string kCases = std::string(HYSIM_SOURCE_DIR) + "/scenarios/cases/";

// A library case for a seed; `task_line` is added under its [task].
std::unique_ptr<Simulation> load(const std::string& case_name, std::uint64_t seed, const SimulationOptions& options,
                                 const std::string& task_line = "") {
  LoadedSession l;
  std::ostringstream out, err;
  std::string text = testing::read_file(kCases + case_name);
  if (!task_line.empty()) text.insert(text.find("[task]\n") + 7, task_line + "\n");
  EXPECT_EQ(load_session(case_name, text, seed, options, l, out, err), 0) << err.str();
  return std::move(l.sim);
}

// The cavity as it is now: the scene mesh (its solid is the uterine wall) at the simulated positions.
pathology::MeshQuery deformed(const Simulation& sim) {
  pathology::TriangleMesh m = sim.scene().mesh;
  for (std::size_t v = 0; v < m.vertex_count(); ++v) m.vertices_m[v] = sim.state().position(v);
  return pathology::MeshQuery(m);
}

// In the cavity: outside the wall's solid, and every ray across the entry axis meets the wall (out
// of the uterus, some ray leaves it).
bool in_cavity(const pathology::MeshQuery& q, const Vec3& x, const ScopeConfig& scope) {
  if (q.inside(x)) return false;
  const Vec3 axis = scope.entry_axis.normalized();
  const Vec3 a = (scope.anterior - scope.anterior.dot(axis) * axis).normalized(), b = axis.cross(a);
  for (const Vec3& d : {a, Vec3(-a), b, Vec3(-b)})
    if (!q.ray(x, d, 0.0, 0.2)) return false;
  return true;
}

// Issue #19: in a window on seed 42, W 1.5 s, S 0.8 s, Left 1.0 s, Up 1.0 s took the scope out
// through the lateral wall: the god-object, wedged, kept its place while the wall closed over it,
// then took the tissue's side and followed the hand out. The same keys as KeyboardInput turns them
// into rates (engine/input.cpp), then a second at rest: the lens stays in the cavity as it is.
TEST(ScopeWall, TheKeySequenceOfIssue19KeepsTheLensInTheCavity) {
  SimulationOptions options;
  auto sim = load("random.toml", 42, options);
  ASSERT_TRUE(sim);
  struct Hold {
    double s;
    std::array<double, 3> rate;  // tilt x (Left +), tilt y (Up +), insert (W +)
  };
  const Hold holds[] = {{1.5, {0, 0, 1}}, {0.8, {0, 0, -1}}, {1.0, {1, 0, 0}}, {1.0, {0, 1, 0}}, {1.0, {0, 0, 0}}};
  double max_force_n = 0.0;
  int checked = 0;
  for (const Hold& h : holds) {
    const auto n = static_cast<int>(std::lround(h.s / options.tick_s));
    for (int i = 0; i < n; ++i) {
      TickInputs in;
      in.endoscope.connected = true;
      in.endoscope.translation_rate = h.rate;
      in.endoscope.inflow = 0.0;
      sim->tick(in);
      max_force_n = std::max(max_force_n, sim->device_force_n().norm());
      if (sim->ticks() % 100 != 0) continue;
      const Snapshot s = sim->make_snapshot();
      ASSERT_TRUE(in_cavity(deformed(*sim), s.pose.tip_m, sim->scene().scope))
          << "the lens left the cavity at " << sim->time_s() << " s";
      EXPECT_LE(s.wall_penetration_m, kRateWallLeadM + 1e-9) << sim->time_s();
      ++checked;
    }
  }
  EXPECT_EQ(checked, 53);
  EXPECT_GT(max_force_n, 1.0) << "the sequence presses the wall (else this shows nothing)";
  EXPECT_LE(max_force_n, options.haptic.max_force_n + 1e-9);
  EXPECT_LT(sim->perforation_t_s(), 0.0) << "a keyboard is stopped by the wall: it cannot perforate";
  // Two pushes (Left, Up), however the force chatters on the wall: at most two risk contacts.
  const int risk = sim->metrics().metrics().perforation_risk_contacts;
  EXPECT_GE(risk, 1);
  EXPECT_LE(risk, 2);
  EXPECT_FALSE(sim->stopped());
}

// An absolute device with the tip 55 mm in (the upper cavity), its handle moved toward anterior until the tip meets
// the anterior wall, then `beyond_m` farther, for `hold_s` in all. (Straight up the axis the tip
// stops at the deepest point of the cavity, the scope's insertion limit, before it could perforate
// the fundus: the fundus pressed at 3.3 N gives way some 15 mm.)
struct Press {
  double contact_y_m = 0.0;  // the handle's offset toward anterior where the tip met the wall
  double perforation_t_s = -1.0;
  double max_penetration_m = 0.0;
  bool stopped = false;
};
Press press(double beyond_m, double hold_s, scenarios::OnPerforation on = scenarios::OnPerforation::end) {
  SimulationOptions options;
  options.scope_absolute = true;
  auto sim = load("normal-cavity.toml", 5, options,
                  on == scenarios::OnPerforation::end ? "" : "on_perforation = \"continue\"");
  Press p;
  if (!sim) return p;
  TickInputs in;
  in.endoscope.connected = true;
  in.endoscope.orientation_wxyz = {1, 0, 0, 0};
  in.endoscope.inflow = 1.0;  // the valves as a device without valve buttons leaves them (engine/input.cpp)
  in.endoscope.outflow = 0.3;
  // The tip 55 mm in, the handle moved toward anterior at 20 mm/s until the anterior
  // wall pushes back, then on to the press depth at the same speed, then held.
  const double z = 0.055 - 0.5 * sim->scene().scope.max_insertion_m;
  double y = 0.0;
  for (; y < 0.05 && sim->device_force_n().norm() < 0.05; y += 20e-6) {
    in.endoscope.position_m = {0, y, z};
    sim->tick(in);
  }
  p.contact_y_m = y;
  const double target = y + beyond_m;
  for (int i = 0; i < static_cast<int>(std::lround(hold_s / options.tick_s)) && !sim->stopped(); ++i) {
    y = std::min(target, y + 20e-6);
    in.endoscope.position_m = {0, y, z};
    sim->tick(in);
    p.max_penetration_m = std::max(p.max_penetration_m, sim->make_snapshot().wall_penetration_m);
  }
  p.perforation_t_s = sim->make_snapshot().perforation_t_s;
  p.stopped = sim->stopped();
  return p;
}

TEST(ScopeWall, AGentlePressAtTheWallIsNoPerforation) {
  const Press p = press(5e-3, 2.0);
  EXPECT_LT(p.contact_y_m, 0.04) << "the tip met the anterior wall";
  EXPECT_GT(p.max_penetration_m, 0.5e-3) << "the wall held the tip";
  EXPECT_LT(p.max_penetration_m, kPerforationDepthM);
  EXPECT_LT(p.perforation_t_s, 0.0);
  EXPECT_FALSE(p.stopped);
}

TEST(ScopeWall, PushingOnThroughTheWallPerforatesAndEndsOrGoesOnAsTheCaseSays) {
  const Press end = press(45e-3, 3.0);
  EXPECT_GT(end.max_penetration_m, kPerforationDepthM);
  EXPECT_GE(end.perforation_t_s, 0.0);
  EXPECT_TRUE(end.stopped) << "on_perforation = end (the default)";
  const Press go_on = press(45e-3, 3.0, scenarios::OnPerforation::continue_procedure);
  EXPECT_EQ(go_on.perforation_t_s, end.perforation_t_s);
  EXPECT_FALSE(go_on.stopped);
}

// End to end through the built hysim: a mock device script pushes the scope into the anterior wall
// and on; report.json has the perforation, the session ended there, and the recording
// replays with every hash and the same complication.
TEST(ScopeWall, AMockDevicePushedThroughTheWallPerforatesInTheReportAndTheReplay) {
  const fs::path dir = fs::temp_directory_path() / "hysim_scope_wall";
  fs::remove_all(dir);
  fs::create_directories(dir);
  {
    std::ofstream f(dir / "push.script");
    f << "hysim-device-script 1\n# the tip 55 mm in (insertion 0.5 * 68.7 mm + 20.6 mm), the handle toward "
         "anterior at 20 mm/s into the anterior wall and on, then held\n";
    for (int t = 0; t <= 4000; t += 50) f << t << " pose 0 " << std::min(0.02 * t, 50.0) << " 20.6 1 0 0 0 0x0 0\n";
  }
  const auto run = testing::run_hysim(
      {"run", "--headless", "--case", kCases + "normal-cavity.toml", "--seed", "5", "--input", "mock:push.script",
       "--ticks", "4000", "--record", "r.hysimrec", "--report", "live", "--no-history"},
      dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("hysim: stopped: a perforation at"), std::string::npos) << run.out;
  const auto report = base::Json::parse(testing::read_file(dir / "live" / "report.json"));
  ASSERT_TRUE(report.contains("complications"));
  double t_s = -1.0;
  for (const auto& c : report["complications"])
    if (c["kind"].get<std::string>() == "perforation") t_s = c["t_s"].get<double>();
  // The tip meets the anterior wall 0.2 s into the push, the wall gives way under it and the hand is
  // 6 mm past the held tip a little over a second later; 0.1 s more and it perforates, and the session
  // ends there (the in-process press: 1.5 s).
  EXPECT_GT(t_s, 0.8) << run.out;
  EXPECT_LT(t_s, 2.5) << run.out;
  EXPECT_EQ(report["metrics"]["duration_s"].get<double>(), t_s + 1e-3) << "the session ended at the perforation";
  const auto replay = testing::run_hysim({"replay", "r.hysimrec", "--verify", "--report", "again"}, dir);
  ASSERT_EQ(replay.exit_code, 0) << replay.err;
  EXPECT_NE(replay.out.find("all match"), std::string::npos) << replay.out;
  const auto again = base::Json::parse(testing::read_file(dir / "again" / "report.json"));
  EXPECT_EQ(again["complications"].dump(), report["complications"].dump());
}

TEST(ScopeWall, TheCaseKeyOnPerforationIsReadAndABadValueRefused) {
  const std::string head = "format = 1\ntitle = \"t\"\nbriefing = \"b\"\n[task]\nkind = \"inspect\"\n";
  const auto plain = scenarios::parse_case(head, "c.toml");
  ASSERT_TRUE(plain.ok());
  EXPECT_EQ(plain.spec->on_perforation, scenarios::OnPerforation::end);
  const auto go_on = scenarios::parse_case(head + "on_perforation = \"continue\"\n", "c.toml");
  ASSERT_TRUE(go_on.ok());
  EXPECT_EQ(go_on.spec->on_perforation, scenarios::OnPerforation::continue_procedure);
  const auto bad = scenarios::parse_case(head + "on_perforation = \"contine\"\n", "c.toml");
  ASSERT_FALSE(bad.ok());
  const std::string text = scenarios::format_all(bad.diagnostics);
  EXPECT_NE(text.find("c.toml:6:18: task.on_perforation: \"contine\" is not a known value; did you mean \"continue\"?"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("(allowed: \"end\" | \"continue\")"), std::string::npos) << text;
  EXPECT_EQ(bad.diagnostics.size(), 1u) << text;
  // Through hysim validate: one located line, exit 2.
  const fs::path dir = fs::temp_directory_path() / "hysim_scope_wall_case";
  fs::create_directories(dir);
  { std::ofstream(dir / "c.toml") << head << "on_perforation = \"contine\"\n"; }
  const auto r = testing::run_hysim({"validate", "c.toml"}, dir);
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_NE((r.out + r.err).find("task.on_perforation"), std::string::npos) << r.out << r.err;
}

}  // namespace
}  // namespace hysim::engine
