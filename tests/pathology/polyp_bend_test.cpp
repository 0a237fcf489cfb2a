// Polyps bent along the cavity (issue #17): the bend deformer against an analytic box, the fusion
// decision (straight when it fits, bent when not, refused with the free path when not even bent) and
// whole scenes of a long fundal and a cervical polyp, checked with independent geometry.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "pathology/mesh_check.hpp"
#include "pathology/mesh_query.hpp"
#include "pathology/polyp_bend.hpp"
#include "pathology/scene.hpp"
#include "physics/state.hpp"
#include "physics/step.hpp"

namespace hysim::pathology {
namespace {

PathologyParams polyp(double length_m, double width_m, PolypBase base, std::uint64_t seed = 3) {
  PathologyParams p;
  p.type = PathologyType::polyp;
  p.seed = seed;
  p.polyp.length_m = length_m;
  p.polyp.width1_m = width_m;
  p.polyp.width2_m = width_m;
  p.polyp.base = base;
  return with_defaults(p);
}

// The inside of the box [-hx, hx] x [-hy, hy] x [0, hz] in the polyp's frame: the distance to its
// wall along a ray from a point inside (the socket on the floor z = 0).
LocalRay box(double hx, double hy, double hz) {
  return [=](const Vec3& o, const Vec3& d) {
    double t = std::numeric_limits<double>::infinity();
    const double lo[3] = {-hx, -hy, 0.0}, hi[3] = {hx, hy, hz};
    for (int a = 0; a < 3; ++a) {
      if (d[a] > 0) t = std::min(t, (hi[a] - o[a]) / d[a]);
      if (d[a] < 0) t = std::min(t, (lo[a] - o[a]) / d[a]);
    }
    return std::max(t, 0.0);
  };
}

double skeleton_length(const std::vector<Vec3>& skeleton) {
  double sum = 0.0;
  for (std::size_t j = 1; j < skeleton.size(); ++j) sum += (skeleton[j] - skeleton[j - 1]).norm();
  return sum;
}

TEST(PolypBend, ALongPolypUnderALowCeilingBendsWithoutFoldingAndKeepsItsLength) {
  // 30 mm long, 6 mm wide, under a ceiling 10 mm above its wall: it must lie down in the box.
  const auto designed = generate(polyp(0.030, 0.006, PolypBase::sessile));
  ASSERT_TRUE(designed) << designed.error().message;
  const double ceiling = 0.010;
  const BendPath path = plan_bend(box(0.05, 0.05, ceiling), *designed, Vec3::Zero());
  ASSERT_GE(path.free_length_m, designed->height_m);
  EXPECT_GT(path.turn_rad, 60.0 * std::numbers::pi / 180.0);
  const Pathology bent = bend_along(*designed, path);
  // Inside the box: every skeleton point under the ceiling and above the floor.
  for (const Vec3& s : bent.skeleton_m) {
    EXPECT_LT(s.z(), ceiling);
    EXPECT_GE(s.z(), 0.0);
  }
  // The centreline keeps its length (the map is an isometry along it): the skeleton's polyline.
  EXPECT_NEAR(skeleton_length(bent.skeleton_m), skeleton_length(designed->skeleton_m),
              0.01 * skeleton_length(designed->skeleton_m));
  // Below the bend's start everything is bit for bit the design (the rim and its ring).
  for (std::size_t v = 0; v < designed->surface.vertex_count(); ++v)
    if (designed->surface.vertices_m[v].z() <= path.start_m) {
      EXPECT_EQ(bent.surface.vertices_m[v], designed->surface.vertices_m[v]) << v;
    }
  // No ring folded: the capped surface is a closed, outward, self-intersection-free mesh whose volume
  // stays within a few percent of the design's (an isometric bend of a tube keeps its volume).
  const TriangleMesh closed = capped_surface(bent);
  const MeshReport report = check_mesh(closed);
  EXPECT_TRUE(report.closed_oriented_manifold()) << report.summary();
  EXPECT_FALSE(self_intersections(closed, 1).any());
  const double v0 = enclosed_volume_m3(capped_surface(*designed)), v1 = enclosed_volume_m3(closed);
  EXPECT_NEAR(v1, v0, 0.05 * v0);
  // The bent shape is the rest shape: every spring rests at its bent length.
  const physics::Model& m = bent.model;
  for (std::size_t s = 0; s < m.spring_count(); ++s)
    ASSERT_NEAR(m.spring_rest_m[s], (m.rest_position(m.spring_a[s]) - m.rest_position(m.spring_b[s])).norm(), 1e-12);
}

TEST(PolypBend, APolypWithRoomStaysStraight) {
  const auto designed = generate(polyp(0.012, 0.006, PolypBase::pedunculated));
  ASSERT_TRUE(designed);
  const BendPath path = plan_bend(box(0.05, 0.05, 0.05), *designed, Vec3::Zero());
  EXPECT_GE(path.free_length_m, designed->height_m);
  EXPECT_EQ(path.turn_rad, 0.0);
  const Pathology same = bend_along(*designed, path);
  for (std::size_t v = 0; v < designed->surface.vertex_count(); ++v)
    EXPECT_NEAR((same.surface.vertices_m[v] - designed->surface.vertices_m[v]).norm(), 0.0, 1e-12);
}

TEST(PolypBend, APolypLongerThanTheBoxDoesNotFitEvenBent) {
  // A 40 mm polyp in a 16 x 16 x 8 mm box: the path runs out at the far wall.
  const auto designed = generate(polyp(0.040, 0.004, PolypBase::sessile));
  ASSERT_TRUE(designed);
  const BendPath path = plan_bend(box(0.008, 0.008, 0.008), *designed, Vec3::Zero());
  EXPECT_LT(path.free_length_m, 0.030);
  EXPECT_GT(path.free_length_m, 0.005);
}

// The organ frame: the external os at the origin, `organ.axis` toward the fundus.
double along_axis(const Organ& organ, const Vec3& x) { return x.dot(organ.axis); }
double off_axis(const Organ& organ, const Vec3& x) { return (x - along_axis(organ, x) * organ.axis).norm(); }

// Independent of fusion: closed, oriented (Euler 2), no degenerate triangle, no self-intersection.
void expect_valid(const Scene& s, const std::string& what) {
  const MeshReport r = check_mesh(s.mesh);
  EXPECT_TRUE(r.closed_oriented_manifold()) << what << ": " << r.summary();
  EXPECT_TRUE(r.degenerate_triangles.empty()) << what;
  EXPECT_EQ(r.euler_characteristic(), 2) << what;
  EXPECT_FALSE(self_intersections(s.mesh, 1).any()) << what;
}

SceneRequest given(std::uint64_t seed, const PathologyParams& p, Region region) {
  SceneRequest r;
  r.seed = seed;
  r.pathologies.push_back({p, region});
  return r;
}

TEST(PolypBendScene, A38MillimetrePedunculatedFundalPolypLiesDownTheCavity) {
  // `hysim scene --type polyp --length-mm 38 --base pedunculated --location fundus --seed S`. Most
  // hang straight down from a fundal place that holds them so (the scenes of before); the rest bend.
  int built = 0, bent = 0;
  const int seeds = 20;
  for (int seed = 1; seed <= seeds; ++seed) {
    std::string what = "seed " + std::to_string(seed);
    SceneResult res = build_scene(given(static_cast<std::uint64_t>(seed),
                                        polyp(0.038, 0.006, PolypBase::pedunculated, 100 + seed), Region::fundus));
    if (!res.scene) {
      EXPECT_EQ(res.error->kind, ErrorKind::does_not_fit) << what << ": " << res.error->message;
      continue;
    }
    ++built;
    const Scene& s = *res.scene;
    expect_valid(s, what);
    const FusedPathology& p = s.pathologies.at(0);
    bent += p.bent ? 1 : 0;
    what += std::string(p.bent ? " bent" : " straight") + ", base at " +
            std::to_string(1e3 * along_axis(s.organ, p.origin_m)) + " mm";
    const Vec3 tip = s.mesh.vertices_m[p.first_vertex + p.vertex_count - 1];
    const double fundus = s.organ.params.cervical_canal_length_m + s.organ.params.cavity_length_m;
    // In the cavity or the canal: out of the wall, above the external os, near the axis.
    EXPECT_FALSE(MeshQuery(s.organ.mesh).inside(tip)) << what;
    EXPECT_GT(along_axis(s.organ, tip), 0.0) << what;
    EXPECT_LT(off_axis(s.organ, tip), 0.5 * s.organ.params.fundal_width_m) << what;
    // Well below the fundus: past the middle of the cavity.
    EXPECT_LT(along_axis(s.organ, tip), fundus - 0.5 * s.organ.params.cavity_length_m) << what;
  }
  EXPECT_GE(built, 17) << "of " << seeds;
  RecordProperty("built", built);
  RecordProperty("bent", bent);
}

TEST(PolypBendScene, ACervicalPolypLongerThanTheCanalIsWideLiesInTheCanal) {
  int built = 0, in_lumen = 0;
  const int seeds = 10;
  for (int seed = 1; seed <= seeds; ++seed) {
    std::string what = "seed " + std::to_string(seed);
    SceneResult res = build_scene(given(static_cast<std::uint64_t>(seed),
                                        polyp(0.015, 0.003, PolypBase::sessile, 200 + seed), Region::cervical_canal));
    if (!res.scene) {
      EXPECT_EQ(res.error->kind, ErrorKind::does_not_fit) << what << ": " << res.error->message;
      continue;
    }
    ++built;
    const Scene& s = *res.scene;
    expect_valid(s, what);
    const FusedPathology& p = s.pathologies.at(0);
    what += ", base at " + std::to_string(1e3 * along_axis(s.organ, p.origin_m)) + " mm";
    EXPECT_GT(p.height_m, s.organ.params.cervical_canal_diameter_m) << what;
    EXPECT_TRUE(p.bent) << what;
    const Vec3 tip = s.mesh.vertices_m[p.first_vertex + p.vertex_count - 1];
    // Out of the wall, above the external os (it does not hang out of the organ), and along the
    // canal: the chord from the base to the tip within 40 degrees of the axis.
    EXPECT_FALSE(MeshQuery(s.organ.mesh).inside(tip)) << what;
    EXPECT_GT(along_axis(s.organ, tip), 0.0) << what;
    const Vec3 chord = (tip - p.origin_m).normalized();
    EXPECT_GT(std::abs(chord.dot(s.organ.axis)), std::cos(40.0 * std::numbers::pi / 180.0)) << what;
    // In the canal's lumen: below the internal os, within the canal's radius of its axis. A polyp
    // arising right at the internal os may lie up into the isthmus instead (seed 8: its base 0.9 mm
    // below the internal os, and the canal narrows there, so the room is upward).
    const bool in_canal = along_axis(s.organ, tip) < s.organ.params.cervical_canal_length_m &&
                          off_axis(s.organ, tip) < 0.5 * s.organ.params.cervical_canal_diameter_m;
    in_lumen += in_canal ? 1 : 0;
    if (!in_canal) {
      EXPECT_GT(along_axis(s.organ, p.origin_m), s.organ.params.cervical_canal_length_m - p.height_m / 3.0) << what;
    }
  }
  EXPECT_GE(in_lumen, 8) << "of " << seeds;
  EXPECT_GE(built, 8) << "of " << seeds;
}

TEST(PolypBendScene, ABentPolypRestsWhereItLiesInTheSimulation) {
  // The bent shape is the rest shape: one simulated second at the session's tick leaves the polyp
  // where fusion put it (a polyp pulled back toward straight would swing into the wall).
  SceneResult res = build_scene(given(1, polyp(0.015, 0.003, PolypBase::sessile, 201), Region::cervical_canal));
  ASSERT_TRUE(res.scene) << res.error->message;
  const Scene& scene = *res.scene;
  const FusedPathology& p = scene.pathologies.at(0);
  ASSERT_TRUE(p.bent);
  physics::State s = physics::make_state(scene.model);
  const std::uint32_t tip = p.first_vertex + p.vertex_count - 1;
  const Vec3 start = scene.mesh.vertices_m[tip];
  double largest_move = 0.0;
  for (int t = 0; t < 1000; ++t) {
    ASSERT_EQ(physics::step(scene.model, s), physics::StepStatus::ok) << "tick " << t;
    const Vec3 x(s.x[4 * tip], s.x[4 * tip + 1], s.x[4 * tip + 2]);  // 4 floats a node
    largest_move = std::max(largest_move, (x - start).norm());
  }
  EXPECT_EQ(s.blowups, 0u);
  for (const float x : s.x) ASSERT_TRUE(std::isfinite(x));
  EXPECT_LT(largest_move, 1e-3) << "the tip moved " << 1e3 * largest_move << " mm";
}

TEST(PolypBendScene, AStraightPolypThatFitsIsNotBent) {
  for (int seed = 1; seed <= 3; ++seed) {
    SceneResult res = build_scene(
        given(static_cast<std::uint64_t>(seed), polyp(0.006, 0.004, PolypBase::pedunculated), Region::fundus));
    ASSERT_TRUE(res.scene) << res.error->message;
    EXPECT_FALSE(res.scene->pathologies.at(0).bent);
  }
}

TEST(PolypBendScene, APolypLongerThanTheOrganIsRefusedWithTheFreePath) {
  // 60 mm in an organ whose cavity and canal are 25 + 20 mm: no path along the cavity holds it.
  SceneRequest r = given(4, polyp(0.060, 0.008, PolypBase::pedunculated), Region::fundus);
  OrganParams o;
  o.cavity_length_m = 0.025;
  o.cervical_canal_length_m = 0.020;
  r.organ_params = o;
  SceneResult res = build_scene(r);
  ASSERT_FALSE(res.scene);
  EXPECT_EQ(res.error->kind, ErrorKind::does_not_fit);
  EXPECT_NE(res.error->message.find("pathology 1: polyp"), std::string::npos) << res.error->message;
}

}  // namespace
}  // namespace hysim::pathology
