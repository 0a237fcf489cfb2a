// The built-in tour: it starts in the cervical canal's lumen whatever the version angle, steers
// exactly the scope state the simulation integrates, keeps the tip in the cavity, and sees most of
// a normal cavity without pressing its walls.
#include "engine/input.hpp"

#include <gtest/gtest.h>

#include "engine/render_scene.hpp"
#include "engine/scene_setup.hpp"
#include "engine/visibility.hpp"
#include "pathology/mesh_query.hpp"
#include "scenarios/case.hpp"

namespace hysim::engine {
namespace {

std::unique_ptr<Simulation> normal_cavity(double version_deg, std::uint64_t seed) {
  const std::string text =
      "format = 1\ntitle = \"t\"\nbriefing = \"b\"\n[task]\nkind = \"inspect\"\n[organ]\n"
      "version_angle_deg = " +
      std::to_string(version_deg) + "\n";
  auto load = scenarios::parse_case(text, "tour.toml");
  EXPECT_TRUE(load.ok()) << scenarios::format_all(load.diagnostics);
  const DrawnScene d = draw_session_scene(*load.spec, seed, SimulationOptions{});
  EXPECT_TRUE(d.setup.scene) << d.first_error;
  return std::make_unique<Simulation>(SessionScene(*d.setup.scene), SimulationOptions{});
}

TEST(Tour, KeepsTheTipInTheCavityAndSeesMostOfItForEveryVersionAngle) {
  // Anteverted, straight and retroverted: the scope enters along the tilted canal (it entered along
  // +z, which put the tip 11 mm into the wall at 20 degrees of anteversion).
  for (const double version : {40.0, 0.0, -30.0}) {
    SCOPED_TRACE(version);
    auto sim = normal_cavity(version, 3);
    ASSERT_TRUE(sim);
    const pathology::MeshQuery query(sim->scene().mesh);
    TourInput tour(sim->scene(), sim->options().tick_s);
    const auto& mesh = sim->scene().mesh;
    std::vector<double> rest(3 * mesh.vertex_count());
    for (std::size_t i = 0; i < mesh.vertex_count(); ++i)
      for (int k = 0; k < 3; ++k) rest[3 * i + k] = mesh.vertices_m[i][k];
    VisibilityMap map(rest, triangle_indices(mesh), sim->scene().cavity_triangle);
    double max_force = 0.0, closest_m = 1.0;
    const int ticks = 8000;
    for (int k = 0; k < ticks; ++k) {
      sim->tick(tour.next(sim->ticks(), sim->time_s()));
      max_force = std::max(max_force, sim->device_force_n().norm());
      if (k % 100 != 0) continue;
      const Snapshot s = sim->make_snapshot();
      // The tour's own integration is the simulation's scope state: the tip it aims is the tip.
      const Vec3 tip = s.pose.tip_m;
      const auto c = query.closest(tip);
      ASSERT_GT(c.signed_distance_m, 0.0) << "tip in tissue at tick " << k;  // outside the wall solid
      if (k > 2000) closest_m = std::min(closest_m, c.distance_m);
      map.observe({.tip_m = tip, .dir = s.pose.view_dir, .half_fov_rad = 50.0 * M_PI / 180.0, .max_range_m = 0.045},
                  rest);
    }
    EXPECT_GT(closest_m, sim->options().scope_radius_m);  // the sheath's tip ball clear of the lining
    EXPECT_LT(max_force, 0.1);                            // an inspection, not a push
    EXPECT_GT(map.seen_fraction(), 0.6);
  }
}

}  // namespace
}  // namespace hysim::engine
