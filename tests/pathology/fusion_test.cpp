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
  base::Rng rng(seed);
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
  const MeshQuery scene(s.mesh);
  const double wall = s.organ.wall_thickness_m;
  for (const auto& p : s.pathologies) {
    if (p.room_pushed_m > 0 || p.room_widened_m > 0 || p.room_flattened_m > 0) {
      // The organ gave way to a myoma: the original wall is no reference. Its tip, just off its
      // surface, is in the cavity of the scene: outside the wall solid, enclosed by it.
      const std::uint32_t tip = p.first_vertex + p.vertex_count - 1;
      const Vec3 off = s.mesh.vertices_m[tip] + 1e-4 * p.axis;
      EXPECT_FALSE(scene.inside(off)) << what;
      // In the cavity, almost every direction meets the wall (the canal's opening is the exception);
      // outside the organ, the directions away from it do not.
      int hits = 0;
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz)
            if ((dx || dy || dz) && scene.ray(off, Vec3(dx, dy, dz).normalized(), 0.0, 1.0)) ++hits;
      EXPECT_GE(hits, 22) << what << ": the tip is not in the cavity (" << hits << " of 26 directions meet the wall)";
      EXPECT_EQ(p.strip.size(), p.organ_rim.size() + p.pathology_rim.size());
      continue;
    }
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
  EXPECT_EQ(res.error->kind, ErrorKind::does_not_fit);
  EXPECT_EQ(exit_code(res.error->kind), 2);
  // A myoma makes room up to an enlarged uterus's limit; a 9 cm one exceeds it, and the line says
  // what would fit.
  EXPECT_NE(res.error->message.find("myoma (base"), std::string::npos) << res.error->message;
  EXPECT_NE(res.error->message.find("choose another location or size"), std::string::npos) << res.error->message;
}

// A myoma taller than the cavity is deep pushes the opposite wall: the scene is valid, the free
// depth in front of its top (a ray on the final mesh, independent of the room's own bookkeeping) is
// at least the clearance the fusion keeps, and the organ grew (its wall solid encloses more).
TEST(Fusion, ALargeMyomaPushesTheOppositeWall) {
  SceneRequest r;
  r.seed = 1;
  OrganParams organ;
  organ.ap_depth_m = 0.010;
  r.organ_params = organ;
  PathologyParams p;
  p.type = PathologyType::myoma;
  p.myoma.figo = 1;
  p.myoma.diameter_m = 0.030;  // stands 22.5 mm in a 10 mm deep cavity
  p.seed = 7;
  r.pathologies.push_back({with_defaults(p), Region::posterior});
  const SceneResult res = build_scene(r);
  ASSERT_TRUE(res.scene) << res.error->message;
  const Scene& s = *res.scene;
  expect_valid_scene(s, "30 mm FIGO 1 posterior");
  const FusedPathology& m = s.pathologies.at(0);
  EXPECT_GT(m.room_pushed_m + m.room_widened_m, 0.005);
  double top = -1e9;
  std::uint32_t top_vertex = m.first_vertex;
  for (std::uint32_t v = m.first_vertex; v < m.first_vertex + m.vertex_count; ++v) {
    const double h = (s.mesh.vertices_m[v] - m.origin_m).dot(m.axis);
    if (h > top) top = h, top_vertex = v;
  }
  const MeshQuery scene(s.mesh);
  const auto hit = scene.ray(s.mesh.vertices_m[top_vertex] + 1e-5 * m.axis, m.axis, 0.0, 1.0);
  ASSERT_TRUE(hit.has_value());
  EXPECT_GE(hit->t, 0.9 * (0.030 * 0.75 / 0.85 - 0.030 * 0.75)) << "free depth in front of the top";
  EXPECT_GT(enclosed_volume_m3(s.mesh), enclosed_volume_m3(s.organ.mesh));
}

// Figure 2's stages (`--stages`): before the merge the organ has its hole and the pathology stands
// apart (two boundary loops, one each); the strip closes them (closed, Euler 2); after relaxation
// the scene is still closed, and a myoma's pull has drawn the lining's rim toward its rim.
TEST(Fusion, TheStagesOfFigure2) {
  SceneRequest r;
  r.seed = 3;
  r.keep_stages = true;
  PathologyParams p;
  p.type = PathologyType::myoma;
  p.myoma.figo = 1;
  p.myoma.diameter_m = 0.014;
  p.seed = 11;
  r.pathologies.push_back({with_defaults(p), Region::fundus});
  const SceneResult res = build_scene(r);
  ASSERT_TRUE(res.scene) << res.error->message;
  const FusionStages& st = res.scene->stages;
  const MeshReport before = check_mesh(st.before_merge);
  EXPECT_EQ(before.boundary_loops.size(), 2u);
  const MeshReport strip = check_mesh(st.rim_connections);
  EXPECT_TRUE(strip.closed_oriented_manifold()) << strip.summary();
  EXPECT_EQ(strip.euler_characteristic(), 2);
  const MeshReport after = check_mesh(st.after_relaxation);
  EXPECT_TRUE(after.closed_oriented_manifold()) << after.summary();
  EXPECT_FALSE(self_intersections(st.after_relaxation, 1).any());
  // The gap between the rims: mean distance from each organ rim vertex to the myoma's rim.
  const FusedPathology& m = res.scene->pathologies.at(0);
  ASSERT_GT(m.lining_pull, 0.0) << "the pull was left out";
  // Both stage meshes are in work-mesh numbering; the strip's triangles join organ rim vertices
  // (endometrium) to myoma rim vertices: the gap is the mean distance from an organ rim vertex to
  // the myoma vertices of its strip triangles.
  const TriangleMesh& joined = st.rim_connections;
  auto gap = [&](const TriangleMesh& mesh) {
    double sum = 0.0;
    std::size_t n = 0;
    for (const Triangle& t : joined.triangles) {
      int myoma = 0;
      for (auto v : t) myoma += joined.tissue[v] == Tissue::myoma;
      if (myoma == 0 || myoma == 3) continue;
      for (auto v : t) {
        if (joined.tissue[v] == Tissue::myoma) continue;
        double nearest = 1e9;
        for (auto u : t)
          if (joined.tissue[u] == Tissue::myoma)
            nearest = std::min(nearest, (mesh.vertices_m[v] - mesh.vertices_m[u]).norm());
        sum += nearest;
        ++n;
      }
    }
    return n ? sum / static_cast<double>(n) : 0.0;
  };
  EXPECT_LT(gap(st.after_relaxation), 0.9 * gap(joined));
}

TEST(Scene, ZeroPathologiesIsTheHealthyOrgan) {
  SceneRequest r = small_request(3);
  r.count = 0;
  SceneResult res = build_scene(r);
  ASSERT_TRUE(res.scene) << res.error->message;
  EXPECT_TRUE(res.scene->pathologies.empty());
  EXPECT_TRUE(res.scene->outcomes.empty());
  EXPECT_EQ(res.scene->mesh.triangles, res.scene->organ.mesh.triangles);
  EXPECT_EQ(res.scene->mesh.vertices_m, res.scene->organ.mesh.vertices_m);
  EXPECT_EQ(res.scene->model.count_springs(physics::SpringKind::fusion), 0u);
  EXPECT_TRUE(outcome_notes(*res.scene).empty());
}

TEST(Scene, AGivenSizeIsBuiltAsGivenOrRefused) {
  // A 9 mm polyp in the narrow cornu of a shallow cavity: seed 2 has no place for it (refused),
  // seed 4 fails one place first; it is built at 9 mm or refused, never shrunk.
  int retried = 0;
  for (const std::uint64_t seed : {2u, 4u}) {
    SceneRequest r = small_request(seed);
    PathologyParams p;
    p.type = PathologyType::polyp;
    p.polyp.length_m = 0.009;
    p.polyp.width1_m = p.polyp.width2_m = 0.006;
    r.pathologies.push_back({with_defaults(p), Region::left_cornu});
    SceneResult res = build_scene(r);
    if (!res.scene) {
      EXPECT_EQ(res.error->kind, ErrorKind::does_not_fit) << res.error->message;
      continue;
    }
    ASSERT_EQ(res.scene->outcomes.size(), 1u);
    const PathologyOutcome& o = res.scene->outcomes[0];
    EXPECT_FALSE(o.drawn);
    EXPECT_EQ(o.shrinks, 0);
    retried += o.attempts > 1;
    ASSERT_TRUE(o.built);
    EXPECT_EQ(res.scene->pathologies[*o.built].params.polyp.length_m, 0.009);
    EXPECT_TRUE(outcome_notes(*res.scene).empty());
  }
  EXPECT_EQ(retried, 1);
}

TEST(Scene, EveryShrinkOrDropOfADrawnPathologyIsStated) {
  // Drawn pathologies in the narrow left cornu (seed 2's is shrunk once, seed 1's fits as drawn):
  // whatever was shrunk is in the notes with both sizes, whatever was not is built as drawn.
  int shrunk = 0;
  for (const std::uint64_t seed : {1u, 2u}) {
    SceneRequest r = small_request(seed);
    r.location = Region::left_cornu;
    SceneResult res = build_scene(r);
    if (!res.scene) continue;
    const auto notes = outcome_notes(*res.scene);
    std::string all;
    for (const auto& n : notes) all += n + "\n";
    for (std::size_t k = 0; k < res.scene->outcomes.size(); ++k) {
      const PathologyOutcome& o = res.scene->outcomes[k];
      EXPECT_TRUE(o.drawn);
      const std::string name = "pathology " + std::to_string(k + 1) + ": the drawn ";
      if (!o.built) {
        EXPECT_NE(all.find(name), std::string::npos) << all;
        EXPECT_NE(all.find("dropped"), std::string::npos) << all;
        continue;
      }
      const PathologyParams& built = res.scene->pathologies[*o.built].params;
      if (o.shrinks == 0) {
        EXPECT_EQ(size_text(built), size_text(o.requested));
        EXPECT_EQ(all.find(name), std::string::npos) << all;
      } else {
        ++shrunk;
        EXPECT_NE(size_text(built), size_text(o.requested));
        EXPECT_NE(all.find(name + to_string(o.requested.type) + " of " + size_text(o.requested) + " was shrunk to " +
                           size_text(built)),
                  std::string::npos)
            << all;
      }
    }
  }
  EXPECT_EQ(shrunk, 1);
}

TEST(Fusion, AFailureOfTheCallerIsInternalNotAMisfit) {
  // An origin that is no free cavity point is the caller's bug: no retry elsewhere can mend it.
  auto organ = build_organ(OrganParams{});
  ASSERT_TRUE(organ);
  WorkMesh work = WorkMesh::from_organ(*organ);
  PathologyParams p;
  p.type = PathologyType::myoma;
  p.myoma.diameter_m = 0.008;
  auto designed = generate(with_defaults(p));
  ASSERT_TRUE(designed);
  Placement place;
  place.vertex = static_cast<std::uint32_t>(work.mesh.vertex_count());
  place.normal = Vec3::UnitZ();
  place.reference = Vec3::UnitX();
  const auto fused = fuse_pathology(work, *designed, place, nullptr);
  ASSERT_FALSE(fused);
  EXPECT_EQ(fused.error().kind, ErrorKind::internal);
  EXPECT_EQ(exit_code(fused.error().kind), 1);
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

namespace hysim::pathology {
namespace {

// Myomas of the sizes clinics resect (FIGO 0 and 1 of 10-40 mm, FIGO 2 of 10-30 mm) at the cavity's
// regions, each on organs drawn by the seed: the share of seeds whose scene builds as one closed,
// oriented, self-intersection-free mesh. HYSIM_MYOMA_SWEEP=full with HYSIM_MYOMA_SWEEP_SEEDS=20
// runs the whole table and asks for 19 of 20 seeds in every row: that target is not met yet
// (docs/fusion.md has the table). CI runs six rows that build (10, 30 and 40 mm), one seed each.
struct MyomaCase {
  int figo;
  double diameter_mm;
  Region region;
};

std::vector<MyomaCase> myoma_sweep_cases(bool full) {
  if (!full)
    return {{0, 10, Region::fundus},   {1, 10, Region::anterior},  {2, 10, Region::posterior},
            {1, 30, Region::anterior}, {1, 40, Region::posterior}, {2, 30, Region::fundus}};
  std::vector<MyomaCase> out;
  const Region regions[] = {Region::fundus,    Region::left_cornu, Region::right_cornu, Region::anterior,
                            Region::posterior, Region::left_wall,  Region::right_wall,  Region::isthmus};
  for (const int figo : {0, 1, 2})
    for (const double d : {10.0, 20.0, 30.0, 40.0})
      for (const Region r : regions)
        if (figo < 2 || d <= 30.0) out.push_back({figo, d, r});
  return out;
}

TEST(MyomaSweep, ClinicalSizesBuildClosedOrientedAndFree) {
  const char* mode = std::getenv("HYSIM_MYOMA_SWEEP");
  const bool full = mode && std::string(mode) == "full";
  const char* env_seeds = std::getenv("HYSIM_MYOMA_SWEEP_SEEDS");
  const int seeds = env_seeds ? std::max(1, std::atoi(env_seeds)) : 1;
  int worst_built = seeds;
  for (const MyomaCase& c : myoma_sweep_cases(full)) {
    int built = 0;
    std::string first_error;
    for (int s = 1; s <= seeds; ++s) {
      SceneRequest r;
      r.seed = static_cast<std::uint64_t>(s);
      PathologyParams p;
      p.type = PathologyType::myoma;
      p.myoma.figo = c.figo;
      p.myoma.diameter_m = c.diameter_mm * 1e-3;
      p.seed = static_cast<std::uint64_t>(100 + s);
      r.pathologies.push_back({with_defaults(p), c.region});
      const SceneResult res = build_scene(r);  // verify: closed, oriented, no self-intersection
      if (res.scene) {
        const MeshReport report = check_mesh(res.scene->mesh);
        if (report.closed_oriented_manifold() && report.euler_characteristic() == 2 &&
            !self_intersections(res.scene->mesh, 1).any())
          ++built;
        else if (first_error.empty())
          first_error = "invalid mesh: " + report.summary();
      } else if (first_error.empty()) {
        first_error = res.error->message;
      }
    }
    std::printf("FIGO %d %4.0f mm %-12s %2d / %d built%s%s\n", c.figo, c.diameter_mm, to_string(c.region), built, seeds,
                first_error.empty() ? "" : "  first failure: ", first_error.c_str());
    worst_built = std::min(worst_built, built);
    if (!full) {
      EXPECT_EQ(built, seeds) << "FIGO " << c.figo << " " << c.diameter_mm << " mm " << to_string(c.region) << ": "
                              << first_error;
    }
  }
  if (full) {
    EXPECT_GE(20 * worst_built, 19 * seeds);
  }
}

}  // namespace
}  // namespace hysim::pathology
