// The fused probe: the site leaves room for the tool, and on the bench scenes a myoma pushes back
// far harder than a polyp, both monotonic, never pulling the device in.
#include "engine/probe_site.hpp"

#include <gtest/gtest.h>

#include "engine/bench_cases.hpp"
#include "engine/scene_setup.hpp"
#include "physics/probe.hpp"
#include "physics/step.hpp"
#include "scenarios/case.hpp"

namespace hysim::engine {
namespace {

SessionScene bench(const char* text) {
  auto load = scenarios::parse_case(text, "bench.toml");
  EXPECT_TRUE(load.ok());
  auto session = scenarios::resolve(*load.spec, 2);
  EXPECT_TRUE(session) << session.error().message;
  auto setup = build_session_scene(*session, SimulationOptions{});
  EXPECT_TRUE(setup.scene) << (setup.error ? setup.error->message : "");
  return std::move(*setup.scene);
}

TEST(ProbeSite, LeavesRoomForTheToolOnThePathologysOuterHalf) {
  const SessionScene scene = bench(kPolypBenchCase);
  const SceneTarget& tip = scene.targets.back();
  const double room = 8.0e-3;
  const auto site = probe_site(scene, tip, pathology::Tissue::polyp, room);
  ASSERT_TRUE(site);
  EXPECT_GE(site->room_m, room);
  EXPECT_NEAR(site->outward.norm(), 1.0, 1e-9);
  EXPECT_LT(site->axis_angle_deg, 90.0);
  // A polyp vertex, and the site is in front of the opposite wall by its room: a ball of the room's
  // diameter minus a margin placed there touches nothing but the polyp.
  std::size_t at = scene.mesh.vertex_count();
  for (std::size_t v = 0; v < scene.mesh.vertex_count(); ++v)
    if (scene.mesh.vertices_m[v] == site->point_m) at = v;
  ASSERT_LT(at, scene.mesh.vertex_count());
  EXPECT_EQ(scene.mesh.tissue[at], pathology::Tissue::polyp);
  // The bench polyp's tip itself is too close to the opposite wall for a 4 mm ball (why the site exists).
  const auto tight = probe_site(scene, tip, pathology::Tissue::polyp, 1e3);
  ASSERT_TRUE(tight);
  EXPECT_LT(tight->room_m, 1e3);  // nothing has a metre of room: the roomiest is returned
  EXPECT_GE(tight->room_m, site->room_m);
  // No axis (a landmark target), or a tissue the scene lacks: no site.
  EXPECT_FALSE(probe_site(scene, scene.targets.front(), pathology::Tissue::polyp, room));
  EXPECT_FALSE(probe_site(scene, tip, pathology::Tissue::myoma, room));
}

TEST(FusedProbe, MyomaPushesBackFarHarderThanPolypAndNeitherPulls) {
  const double disp[] = {0.5e-3, 1.0e-3, 2.0e-3};
  physics::ProbeSpec spec;
  spec.settle_ticks = 300;
  spec.pressure_pa = physics::mmhg_to_pa(60.0);
  const auto curve = [&](const SessionScene& scene, pathology::Tissue tissue) {
    const auto site = probe_site(scene, scene.targets.back(), tissue, 2.0 * spec.tool_radius_m + 4.0e-3);
    EXPECT_TRUE(site);
    physics::ProbeSpec s = spec;
    s.surface_point_m = site->point_m;
    s.outward = site->outward;
    return physics::probe_curve(scene.model, s, disp);
  };
  const auto myoma = curve(bench(kMyomaBenchCase), pathology::Tissue::myoma);
  const auto polyp = curve(bench(kPolypBenchCase), pathology::Tissue::polyp);
  for (std::size_t i = 0; i < std::size(disp); ++i) {
    SCOPED_TRACE(i);
    EXPECT_GT(polyp[i].device_force_n, 0.0);  // pushes back, never pulls the device in
    EXPECT_GT(myoma[i].device_force_n, 10.0 * polyp[i].device_force_n);
    if (i > 0) {
      EXPECT_GT(myoma[i].device_force_n, myoma[i - 1].device_force_n);
      EXPECT_GE(polyp[i].device_force_n, polyp[i - 1].device_force_n);
    }
  }
  // The rigid myoma shows the coupling: about K = 600 N/m times the displacement (the proxy on it).
  EXPECT_NEAR(myoma[1].device_force_n, 0.6, 0.15);
}

}  // namespace
}  // namespace hysim::engine
