// The session scene as the physics runs it: every library case builds a session that runs without a
// physics restore, the fused myoma scene survives a long probing at 1 kHz, and a pathology collides
// through a coarse surface that follows its fine one.
#include "engine/scene_setup.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "engine/bench_cases.hpp"
#include "engine/session.hpp"
#include "pathology/mesh_query.hpp"
#include "pathology/scene.hpp"
#include "pathology/uterus.hpp"
#include "physics/step.hpp"
#include "scenarios/case.hpp"

namespace hysim::engine {
namespace {

const std::string kCases = std::string(HYSIM_SOURCE_DIR) + "/scenarios/cases/";

struct CaseSeed {
  const char* name;
  std::uint64_t seed;  //!< one whose first draw builds (the redraw path is in draw_session_scene's test)
};
void PrintTo(const CaseSeed& c, std::ostream* os) { *os << c.name << " seed " << c.seed; }

class LibraryCase : public testing::TestWithParam<CaseSeed> {};

TEST_P(LibraryCase, BuildsAndRunsWithoutAPhysicsRestore) {
  RunOptions o;
  o.case_path = kCases + GetParam().name + ".toml";
  o.seed = GetParam().seed;
  o.ticks = 200;
  o.input = "tour";
  o.headless = true;
  std::ostringstream out, err;
  ASSERT_EQ(run_session(o, out, err), 0) << err.str();
  EXPECT_NE(out.str().find("physics restores 0"), std::string::npos) << out.str();
}

INSTANTIATE_TEST_SUITE_P(Cases, LibraryCase,
                         testing::Values(CaseSeed{"normal-cavity", 1}, CaseSeed{"polyp-sessile", 3},
                                         CaseSeed{"polyp-pedunculated-fundal", 1}, CaseSeed{"polyp-cornual", 2},
                                         CaseSeed{"polyps-multiple", 1},
                                         // Restored every tick from tick 52 on: the tour pressed a polyp at the
                                         // isthmus into the wall, whose nodes summed the penalty of dozens of pairs.
                                         CaseSeed{"polyps-multiple", 7}, CaseSeed{"polyps-multiple", 8},
                                         CaseSeed{"myoma-figo0-pedunculated", 1}, CaseSeed{"myoma-figo1", 3},
                                         CaseSeed{"myoma-figo2", 6}, CaseSeed{"random", 2},
                                         CaseSeed{"polyp-large-cervical", 2}));

TEST(LibraryCaseSeeds, SeedsWithLittleRoomStillFindAPlace) {
  // These seeds of polyp-sessile and myoma-figo0-pedunculated draw a 9-20 mm pathology on a 5-12 mm
  // deep anterior or posterior wall: the cases ask for a cavity distended deep enough, and placement
  // retries only points with room in front, so each builds.
  const struct {
    const char* name;
    std::uint64_t seed;
  } cases[] = {{"polyp-sessile", 1},
               {"polyp-sessile", 7},
               {"myoma-figo0-pedunculated", 6},
               {"myoma-figo0-pedunculated", 11},
               {"myoma-figo0-pedunculated", 14}};
  for (const auto& c : cases) {
    SCOPED_TRACE(std::string(c.name) + " seed " + std::to_string(c.seed));
    auto load = scenarios::load_case_file(kCases + c.name + ".toml");
    ASSERT_TRUE(load.ok());
    const DrawnScene d = draw_session_scene(*load.spec, c.seed, SimulationOptions{});
    EXPECT_TRUE(d.setup.scene) << d.first_error;
  }
}

TEST(SessionSceneSummary, NamesTheClinicalFigoTypeOfAMyomaDrawnByItsFraction) {
  // The case draws FIGO 1 through an intramural fraction of 0.2-0.45 (the designer's figo -1).
  auto load = scenarios::load_case_file(kCases + "myoma-figo1.toml");
  ASSERT_TRUE(load.ok());
  const DrawnScene d = draw_session_scene(*load.spec, 3, SimulationOptions{});
  ASSERT_TRUE(d.setup.scene) << d.first_error;
  const std::string& summary = d.setup.scene->summary;
  EXPECT_NE(summary.find("FIGO 1,"), std::string::npos) << summary;
  EXPECT_EQ(summary.find("FIGO -"), std::string::npos) << summary;
}

TEST(CoarseCollision, FollowsTheFineSurfaceAndReplacesItInTheModel) {
  for (const auto type : {pathology::PathologyType::myoma, pathology::PathologyType::polyp}) {
    pathology::SceneRequest r;
    r.seed = 4;
    r.organ_params = pathology::OrganParams{};
    pathology::PathologyParams p;
    p.type = type;
    p.myoma.diameter_m = 0.010;
    r.pathologies.push_back({pathology::with_defaults(p), type == pathology::PathologyType::myoma
                                                              ? pathology::Region::anterior
                                                              : pathology::Region::fundus});
    const auto built = pathology::build_scene(r);
    ASSERT_TRUE(built.scene) << built.error->message;
    const auto& scene = *built.scene;
    const auto& f = scene.pathologies[0];
    const PathologySurface surface{f.first_vertex, f.vertex_count, f.params.points};
    const auto collision = coarse_collision_surface(scene.mesh, surface);
    const auto& coarse = collision.triangles;
    ASSERT_FALSE(coarse.empty());
    std::size_t kept_fine = 0;
    for (const auto flag : collision.fine_vertex) kept_fine += flag;
    EXPECT_LT(kept_fine, f.vertex_count / 5);  // the base band and a few patches keep their fine triangles
    // Several times fewer triangles than the fine surface.
    std::size_t fine = 0;
    for (const auto& t : scene.mesh.triangles)
      fine += t[0] >= f.first_vertex && t[0] < f.first_vertex + f.vertex_count && t[1] >= f.first_vertex &&
              t[1] < f.first_vertex + f.vertex_count && t[2] >= f.first_vertex &&
              t[2] < f.first_vertex + f.vertex_count;
    EXPECT_LT(4 * coarse.size(), fine + 8 * f.params.points);
    // Every fine point near the collision surface (coarse, plus the fine patches kept), whose coarse
    // faces turn the same way as the fine surface beneath.
    pathology::TriangleMesh hull;
    hull.vertices_m = scene.mesh.vertices_m;
    for (const auto& t : coarse) hull.triangles.push_back(t);
    for (const auto& t : scene.mesh.triangles) {
      bool kept = true;
      for (const auto v : t)
        kept = kept && v >= f.first_vertex && v < f.first_vertex + f.vertex_count &&
               collision.fine_vertex[v - f.first_vertex] != 0;
      if (kept) hull.triangles.push_back(t);
    }
    const pathology::MeshQuery query(hull);
    double worst = 0.0, mean = 0.0;
    for (std::uint32_t v = f.first_vertex; v < f.first_vertex + f.vertex_count; ++v) {
      const double d = query.closest(scene.mesh.vertices_m[v]).distance_m;
      worst = std::max(worst, d);
      mean += d / f.vertex_count;
    }
    std::printf("%s: coarse surface off the fine one by %.3f mm mean, %.3f mm at most\n", pathology::to_string(type),
                mean * 1e3, worst * 1e3);
    EXPECT_LT(worst, 0.25e-3);  // a sixth of the 1.5 mm scope tip's radius
    EXPECT_LT(mean, 0.05e-3);
    // Each coarse face turns the way of the fine triangle nearest its centre.
    pathology::TriangleMesh fine_surface;
    fine_surface.vertices_m = scene.mesh.vertices_m;
    for (const auto& t : scene.mesh.triangles)
      if (t[0] >= f.first_vertex && t[0] < f.first_vertex + f.vertex_count && t[1] >= f.first_vertex &&
          t[1] < f.first_vertex + f.vertex_count && t[2] >= f.first_vertex && t[2] < f.first_vertex + f.vertex_count)
        fine_surface.triangles.push_back(t);
    const pathology::MeshQuery fine_query(fine_surface);
    for (std::size_t t = 0; t < coarse.size(); ++t) {
      const Vec3 centre = (scene.mesh.vertices_m[coarse[t][0]] + scene.mesh.vertices_m[coarse[t][1]] +
                           scene.mesh.vertices_m[coarse[t][2]]) /
                          3.0;
      const auto near = fine_query.closest(centre);
      EXPECT_GT(query.face_normal(static_cast<std::uint32_t>(t)).dot(fine_query.face_normal(near.triangle)), 0.0)
          << pathology::to_string(type) << " band " << t / f.params.points << " dist " << near.distance_m << " corners "
          << coarse[t][0] - f.first_vertex << " " << coarse[t][1] - f.first_vertex << " "
          << coarse[t][2] - f.first_vertex << " near " << fine_surface.triangles[near.triangle][0] - f.first_vertex
          << " " << fine_surface.triangles[near.triangle][1] - f.first_vertex << " "
          << fine_surface.triangles[near.triangle][2] - f.first_vertex;
    }
    // In the session model the coarse triangles collide for the pathology, the fine ones not.
    auto model = session_model(scene.mesh, scene.model, {surface}, SimulationOptions{});
    ASSERT_TRUE(model) << model.error().message;
    std::size_t colliding = 0;
    for (std::size_t t = 0; t < model->triangle_count(); ++t) {
      bool own = true;
      for (const auto v : model->triangles[t]) own = own && v >= f.first_vertex && v < f.first_vertex + f.vertex_count;
      if (own && (model->triangle_flags[t] & physics::kTriangleCollide)) ++colliding;
    }
    EXPECT_EQ(colliding, hull.triangles.size());
  }
}

TEST(DrawSessionScene, AnImpossibleFirstDrawIsRedrawnTheSameWayEveryTime) {
  // A 10-12 mm myoma at the isthmus: with seed 8 the first draw's room would move the external os
  // (docs/fusion.md, known limits), the second builds. Library cases' myomas make their room.
  auto load = scenarios::parse_case(R"(format = 1
title = "Myoma at the isthmus"
briefing = "A myoma low in the cavity."
[task]
kind = "find-and-identify"
time_limit_s = 600
[[pathology]]
type = "myoma"
figo = 1
location = ["isthmus"]
diameter_mm = { min = 10, max = 12 }
)",
                                    "isthmus.toml");
  ASSERT_TRUE(load.ok());
  SimulationOptions options;
  const DrawnScene a = draw_session_scene(*load.spec, 8, options);
  ASSERT_TRUE(a.setup.scene) << a.first_error;
  EXPECT_GT(a.redraws, 0);
  EXPECT_FALSE(a.first_error.empty());
  // The redraw is stated in the case summary (the printout and the report's case section).
  EXPECT_NE(a.setup.scene->summary.find("case drawn again " + std::to_string(a.redraws) + " time"), std::string::npos)
      << a.setup.scene->summary;
  const DrawnScene b = draw_session_scene(*load.spec, 8, options);
  ASSERT_TRUE(b.setup.scene);
  EXPECT_EQ(a.redraws, b.redraws);
  EXPECT_EQ(scenarios::to_toml(a.session), scenarios::to_toml(b.session));
}

TEST(FusedScene, MyomaRunsAtOneKilohertzUnderProbingWithoutBlowUp) {
  // HYSIM_SOAK_S sets the simulated duration: 3 s under the CI's sanitizers, 60 s for the record
  // (docs/physics.md has that run).
  const char* env = std::getenv("HYSIM_SOAK_S");
  const double seconds = env ? std::atof(env) : 3.0;
  auto load = scenarios::parse_case(kMyomaBenchCase, "soak.toml");
  ASSERT_TRUE(load.ok());
  auto session = scenarios::resolve(*load.spec, 2);
  ASSERT_TRUE(session) << session.error().message;
  SimulationOptions options;
  auto setup = build_session_scene(*session, options);
  ASSERT_TRUE(setup.scene) << setup.error->message;
  const SessionScene& scene = *setup.scene;
  const SceneTarget& tip = scene.targets.back();
  ASSERT_GT(tip.outward.norm(), 0.5);
  physics::State s = physics::make_state(scene.model);
  s.haptic = options.haptic;
  s.tool.active = true;
  s.tool.shape_count = 1;
  s.tool.shapes[0] = {.a_m = Vec3::Zero(), .b_m = Vec3::Zero(), .radius_m = options.scope_radius_m};
  const Vec3 side = tip.outward.cross(Vec3::UnitX()).normalized();
  double max_force = 0.0;
  const auto ticks = static_cast<int>(seconds * 1000.0);
  for (int t = 0; t < ticks; ++t) {
    const double time = t * 1e-3;
    // Pressure swings between 50 and 110 mmHg; the tool presses 0-4 mm into the tip and slides 3 mm.
    s.cavity_pressure_pa = physics::mmhg_to_pa(80.0 + 30.0 * std::sin(0.5 * time));
    const double press = 2e-3 * (1.0 - std::cos(2.0 * time));
    s.tool.device_position_m =
        tip.position_m + (options.scope_radius_m + 0.5e-3 - press) * tip.outward + 3e-3 * std::sin(0.3 * time) * side;
    ASSERT_EQ(physics::step(scene.model, s), physics::StepStatus::ok) << "tick " << t;
    max_force = std::max(max_force, s.device_force_n.norm());
  }
  EXPECT_EQ(s.blowups, 0u);
  for (const float x : s.x) ASSERT_TRUE(std::isfinite(x));
  EXPECT_GT(max_force, 0.1);  // the myoma was felt
  EXPECT_LE(max_force, s.haptic.max_force_n + 1e-9);
}

}  // namespace
}  // namespace hysim::engine
