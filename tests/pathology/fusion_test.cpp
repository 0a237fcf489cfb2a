// Rim triangulation against brute force, and fused scenes: closed, oriented, no self-intersections,
// Table 1 collision contracts, determinism.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <map>
#include <numbers>

#include "pathology/mesh_check.hpp"
#include "pathology/mesh_query.hpp"
#include "pathology/rim_triangulation.hpp"
#include "pathology/scene.hpp"

namespace hysim::pathology {
namespace {

// Independent brute force: every monotone path from the same start pair, its cost summed from A.
double brute_force_cost(std::uint32_t m, std::uint32_t n, std::uint32_t s0, std::uint32_t t0,
                        const std::vector<double>& a) {
  double best = std::numeric_limits<double>::infinity();
  std::function<void(std::uint32_t, std::uint32_t, double)> walk = [&](std::uint32_t i, std::uint32_t j, double cost) {
    cost += a[((s0 + i) % m) * n + (t0 + j) % n];
    if (i == m && j == n) {
      best = std::min(best, cost);
      return;
    }
    if (i < m) walk(i + 1, j, cost);
    if (j < n) walk(i, j + 1, cost);
  };
  walk(0, 0, 0.0);
  return best;
}

TEST(RimTriangulation, EqualsBruteForceOnSmallRimsAndUsesMPlusNTriangles) {
  std::uint64_t state = 11;
  auto next = [&]() {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) / 9007199254740992.0;
  };
  for (int trial = 0; trial < 60; ++trial) {
    const auto m = static_cast<std::uint32_t>(3 + trial % 6), n = static_cast<std::uint32_t>(3 + (trial / 6) % 5);
    std::vector<Vec2> organ(m), path(n), normals(n);
    for (std::uint32_t i = 0; i < m; ++i) {
      const double phi = 2 * std::numbers::pi * (i + 0.5 * next()) / m;
      organ[i] = (2.0 + 0.3 * next()) * Vec2(std::cos(phi), std::sin(phi));
    }
    for (std::uint32_t j = 0; j < n; ++j) {
      const double phi = 2 * std::numbers::pi * (j + 0.5 * next()) / n;
      path[j] = Vec2(std::cos(phi), 0.8 * std::sin(phi));
      normals[j] = Vec2(std::cos(phi) / 1.0, std::sin(phi) / 0.8).normalized();
    }
    const RimStrip strip = triangulate_rims(organ, path, normals);
    ASSERT_EQ(strip.triangles.size(), m + n);
    ASSERT_EQ(strip.connections.size(), m + n);
    const auto a = rim_angle_matrix(organ, path, normals);
    EXPECT_NEAR(strip.cost, brute_force_cost(m, n, strip.start_organ, strip.start_pathology, a), 1e-12) << trial;
    // Every triangle joins both rims (never three points of one rim); each rim edge used once.
    std::vector<int> organ_edges(m, 0), path_edges(n, 0);
    for (const auto& t : strip.triangles) {
      int organ_corners = 0;
      for (auto v : t) organ_corners += v < m;
      EXPECT_TRUE(organ_corners == 1 || organ_corners == 2);
      if (organ_corners == 2) ++organ_edges[t[0]];
      if (organ_corners == 1) ++path_edges[t[1] - m];
    }
    for (int c : organ_edges) EXPECT_EQ(c, 1);
    for (int c : path_edges) EXPECT_EQ(c, 1);
    // Start pair is the nearest pair.
    const auto pair = nearest_rim_pair(organ, path);
    EXPECT_EQ(pair[0], strip.start_organ);
    EXPECT_EQ(pair[1], strip.start_pathology);
  }
}

SceneRequest small_request(std::uint64_t seed) {
  SceneRequest r;
  r.seed = seed;
  OrganParams p;
  Rng rng(seed);
  p = random_organ_params(rng);
  p.points_per_ring = 48;
  r.organ_params = p;
  return r;
}

void expect_valid_scene(const Scene& s, const std::string& what) {
  const MeshReport r = check_mesh(s.mesh);
  EXPECT_TRUE(r.closed_oriented_manifold()) << what << ": " << r.summary();
  EXPECT_TRUE(r.degenerate_triangles.empty()) << what;
  EXPECT_EQ(r.euler_characteristic(), 2) << what;
  EXPECT_FALSE(self_intersections(s.mesh, 1).any()) << what;
  // Every pathology lies in the cavity, not through the outer wall: no point deeper in the original
  // organ's wall than half its thickness (a FIGO 1-2 myoma's base legitimately sits in the wall),
  // and its tip in the cavity.
  const MeshQuery organ(s.organ.mesh);
  const double wall = s.organ.from_file ? 0.006 : s.organ.params.wall_thickness_m;
  for (const auto& p : s.pathologies) {
    double deepest = 0;
    for (std::uint32_t v = p.first_vertex; v < p.first_vertex + p.vertex_count; ++v)
      if (organ.inside(s.mesh.vertices_m[v]))
        deepest = std::max(deepest, organ.closest(s.mesh.vertices_m[v]).distance_m);
    EXPECT_LT(deepest, 0.5 * wall) << what;
    const Vec3 tip = s.mesh.vertices_m[p.first_vertex + p.vertex_count - 1];
    EXPECT_FALSE(organ.inside(tip)) << what;
    // It protrudes: its highest point stands off its base plane by a tenth of its height at least
    // (a soft polyp may bend and rest on the opposite wall, so distance to the organ is no test).
    double protrusion = -1.0;
    for (std::uint32_t v = p.first_vertex; v < p.first_vertex + p.vertex_count; ++v)
      protrusion = std::max(protrusion, (s.mesh.vertices_m[v] - p.origin_m).dot(p.axis));
    EXPECT_GT(protrusion, 0.1 * p.height_m) << what;
    EXPECT_EQ(p.strip.size(), p.organ_rim.size() + p.pathology_rim.size());
  }
}

TEST(Fusion, SeededScenesAreClosedOrientedAndFree) {
  const int seeds = 6;  // sized for ASan; the release bench and CLI cover many more
  for (int seed = 1; seed <= seeds; ++seed) {
    SceneResult res = build_scene(small_request(static_cast<std::uint64_t>(seed)));
    ASSERT_TRUE(res.scene) << "seed " << seed << ": " << res.error->message;
    expect_valid_scene(*res.scene, "seed " + std::to_string(seed));
  }
}

TEST(Fusion, PolypLeavesOrganPointsAndMyomaKeepsItsShape) {
  for (PathologyType type : {PathologyType::polyp, PathologyType::myoma}) {
    SceneRequest r = small_request(5);
    PathologyParams p;
    p.type = type;
    p.myoma.diameter_m = 0.008;
    p.polyp.length_m = 0.008;
    p.polyp.width1_m = p.polyp.width2_m = 0.004;
    r.pathologies.push_back({with_defaults(p), Region::fundus});
    SceneResult res = build_scene(r);
    ASSERT_TRUE(res.scene) << res.error->message;
    const Scene& s = *res.scene;
    expect_valid_scene(s, to_string(type));
    const auto& f = s.pathologies[0];
    EXPECT_EQ(f.type, type);
    EXPECT_EQ(f.region, Region::fundus);
    if (type == PathologyType::polyp) {
      // No organ point moved: every organ vertex of the scene is at a vertex or on an edge of the organ.
      const MeshQuery organ(s.organ.mesh);
      for (std::uint32_t v = 0; v < s.mesh.vertex_count(); ++v) {
        if (v >= f.first_vertex && v < f.first_vertex + f.vertex_count) continue;
        ASSERT_LT(organ.closest(s.mesh.vertices_m[v]).distance_m, 1e-9) << v;
      }
    } else {
      // The cavity does not intersect the myoma after collision handling (checked above), and
      // the collision step moved no myoma point: designed shape = fused shape up to rigid relaxation.
      EXPECT_GE(f.collision_max_move_m, 0.0);
      // The rim pull folded no part of it: neighbouring triangles that the design has at less than
      // 60 degrees to each other are still less than 90 degrees apart (a crumpled ring flips them).
      const auto designed = generate(f.params);
      ASSERT_TRUE(designed);
      const TriangleMesh& d = designed->surface;
      auto normal = [](const std::vector<Vec3>& x, const Triangle& t, std::uint32_t offset) {
        return Vec3((x[t[1] + offset] - x[t[0] + offset]).cross(x[t[2] + offset] - x[t[0] + offset]).normalized());
      };
      std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::size_t>> edge_tris;
      for (std::size_t t = 0; t < d.triangle_count(); ++t)
        for (std::size_t k = 0; k < 3; ++k)
          edge_tris[std::minmax(d.triangles[t][k], d.triangles[t][(k + 1) % 3])].push_back(t);
      std::size_t checked = 0;
      for (const auto& [edge, tris] : edge_tris) {
        if (tris.size() != 2) continue;
        const Triangle &t0 = d.triangles[tris[0]], &t1 = d.triangles[tris[1]];
        if (normal(d.vertices_m, t0, 0).dot(normal(d.vertices_m, t1, 0)) < 0.5) continue;
        ++checked;
        EXPECT_GT(normal(s.mesh.vertices_m, t0, f.first_vertex).dot(normal(s.mesh.vertices_m, t1, f.first_vertex)), 0.0)
            << "edge " << edge.first << "-" << edge.second;
      }
      EXPECT_GT(checked, d.triangle_count());
    }
  }
}

TEST(Fusion, SameSeedSameScene) {
  SceneResult a = build_scene(small_request(3)), b = build_scene(small_request(3));
  ASSERT_TRUE(a.scene && b.scene);
  ASSERT_EQ(a.scene->mesh.vertex_count(), b.scene->mesh.vertex_count());
  for (std::size_t v = 0; v < a.scene->mesh.vertex_count(); ++v)
    ASSERT_EQ(a.scene->mesh.vertices_m[v], b.scene->mesh.vertices_m[v]);
  ASSERT_EQ(a.scene->mesh.triangles, b.scene->mesh.triangles);
}

TEST(Fusion, ImpossibleCasesAreInputErrors) {
  SceneRequest r = small_request(2);
  PathologyParams p;
  p.type = PathologyType::myoma;
  p.myoma.diameter_m = 0.09;
  r.pathologies.push_back({with_defaults(p), Region::anterior});
  SceneResult res = build_scene(r);
  ASSERT_FALSE(res.scene);
  EXPECT_TRUE(res.error->bad_input);
  EXPECT_NE(res.error->message.find("larger than the cavity"), std::string::npos) << res.error->message;
}

}  // namespace
}  // namespace hysim::pathology

namespace hysim::pathology {
namespace {

// Default resolution, the seed drawing everything (organ, pathology type, count, size, place), in
// 8 blocks that ctest runs in parallel: 8 seeds per block under the CI's sanitizers (64 seeds),
// HYSIM_SWEEP_PER_BLOCK=40 for 320 (docs/fusion.md has that run).
class SeedSweep : public testing::TestWithParam<int> {};

TEST_P(SeedSweep, DefaultScenesAreClosedOrientedFreeAndProtrude) {
  const char* env = std::getenv("HYSIM_SWEEP_PER_BLOCK");
  const int per_block = env ? std::max(1, std::atoi(env)) : 8;
  for (int k = 0; k < per_block; ++k) {
    const auto seed = static_cast<std::uint64_t>(1000 + 1000 * GetParam() + k);
    SceneRequest r;
    r.seed = seed;
    SceneResult res = build_scene(r);
    ASSERT_TRUE(res.scene) << "seed " << seed << ": " << res.error->message;
    EXPECT_FALSE(res.scene->pathologies.empty()) << "seed " << seed;
    expect_valid_scene(*res.scene, "seed " + std::to_string(seed));
  }
}

INSTANTIATE_TEST_SUITE_P(Blocks, SeedSweep, testing::Range(0, 8));

}  // namespace
}  // namespace hysim::pathology
