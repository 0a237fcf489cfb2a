// mesh_check: topology reports and self-intersections on hand-made meshes with known answers.
#include "pathology/mesh_check.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "pathology/support/shapes.hpp"

namespace hysim::pathology {
namespace {

using testing::box_mesh;
using testing::concat;
using testing::open_cylinder;
using testing::tetra_mesh;
using testing::uv_sphere;

TEST(MeshCheck, CubeIsClosedOrientedManifoldWithItsVolume) {
  const TriangleMesh cube = box_mesh({0, 0, 0}, {2, 3, 4});
  const MeshReport r = check_mesh(cube);
  EXPECT_EQ(r.vertices, 8u);
  EXPECT_EQ(r.edges, 18u);
  EXPECT_EQ(r.faces, 12u);
  EXPECT_EQ(r.euler_characteristic(), 2);
  EXPECT_EQ(r.components, 1u);
  EXPECT_TRUE(r.closed());
  EXPECT_TRUE(r.manifold());
  EXPECT_TRUE(r.consistently_oriented);
  ASSERT_TRUE(r.volume_m3.has_value());
  EXPECT_NEAR(*r.volume_m3, 24.0, 1e-12);
  EXPECT_TRUE(r.closed_oriented_manifold());
  EXPECT_EQ(r.summary(), "ok");
  EXPECT_FALSE(self_intersections(cube).any());
}

TEST(MeshCheck, TetraVolumeAndEuler) {
  const MeshReport r = check_mesh(tetra_mesh());
  EXPECT_EQ(r.edges, 6u);
  EXPECT_EQ(r.euler_characteristic(), 2);
  EXPECT_NEAR(*r.volume_m3, 1.0 / 6.0, 1e-15);
  EXPECT_TRUE(r.closed_oriented_manifold());
}

TEST(MeshCheck, InwardFacingMeshIsNotAccepted) {
  TriangleMesh m = tetra_mesh();
  for (auto& t : m.triangles) std::swap(t[1], t[2]);
  const MeshReport r = check_mesh(m);
  EXPECT_TRUE(r.consistently_oriented);
  EXPECT_LT(*r.volume_m3, 0.0);
  EXPECT_FALSE(r.closed_oriented_manifold());
  EXPECT_NE(r.summary().find("inward"), std::string::npos);
}

TEST(MeshCheck, FlippedTriangleBreaksOrientation) {
  TriangleMesh m = box_mesh({0, 0, 0}, {1, 1, 1});
  std::swap(m.triangles[3][1], m.triangles[3][2]);
  const MeshReport r = check_mesh(m);
  EXPECT_FALSE(r.consistently_oriented);
  EXPECT_TRUE(r.closed());
  EXPECT_FALSE(r.closed_oriented_manifold());
}

TEST(MeshCheck, OpenCylinderHasTwoOrderedBoundaryLoops) {
  const int segments = 12;
  const TriangleMesh m = open_cylinder(0.5, 2.0, segments, 4);
  const MeshReport r = check_mesh(m);
  EXPECT_EQ(r.euler_characteristic(), 0);
  ASSERT_EQ(r.boundary_loops.size(), 2u);
  EXPECT_FALSE(r.volume_m3.has_value());
  EXPECT_FALSE(r.closed_oriented_manifold());
  for (const auto& loop : r.boundary_loops) {
    ASSERT_EQ(loop.size(), static_cast<std::size_t>(segments));
    // Consecutive loop vertices are neighbours on one ring.
    const double z = m.vertices_m[loop[0]].z();
    for (std::size_t k = 0; k < loop.size(); ++k) {
      EXPECT_EQ(m.vertices_m[loop[k]].z(), z);
      const Vec3 d = m.vertices_m[loop[(k + 1) % loop.size()]] - m.vertices_m[loop[k]];
      EXPECT_NEAR(d.norm(), 2 * 0.5 * std::sin(std::numbers::pi / segments), 1e-12);
    }
  }
  // The bottom loop runs along its triangles: counter-clockwise seen from +z (the triangles' edge direction).
  const auto& bottom = m.vertices_m[r.boundary_loops[0][0]].z() == 0.0 ? r.boundary_loops[0] : r.boundary_loops[1];
  const Vec3 a = m.vertices_m[bottom[0]], b = m.vertices_m[bottom[1]];
  EXPECT_GT(a.cross(b).z(), 0.0);
  EXPECT_FALSE(self_intersections(m).any());
}

TEST(MeshCheck, SphereGenusZero) {
  const TriangleMesh s = uv_sphere({0.1, 0.2, 0.3}, 1.0, 24, 32);
  const MeshReport r = check_mesh(s);
  EXPECT_EQ(r.euler_characteristic(), 2);
  EXPECT_TRUE(r.closed_oriented_manifold());
  EXPECT_NEAR(*r.volume_m3, 4.0 / 3.0 * std::numbers::pi, 0.05);
  EXPECT_FALSE(self_intersections(s).any());
}

TEST(MeshCheck, NonManifoldEdgeAndVertex) {
  // Three triangles on one edge.
  TriangleMesh fin;
  fin.vertices_m = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
  fin.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  const MeshReport r = check_mesh(fin);
  ASSERT_EQ(r.non_manifold_edges.size(), 1u);
  EXPECT_EQ(r.non_manifold_edges[0], (Edge{0, 1}));
  EXPECT_FALSE(r.manifold());

  // Two tetrahedra sharing one vertex: a bowtie vertex, edges fine.
  TriangleMesh a = tetra_mesh();
  TriangleMesh b = tetra_mesh();
  for (auto& v : b.vertices_m) v = -v;
  TriangleMesh both = concat(a, b);
  for (auto& t : both.triangles)
    for (auto& v : t)
      if (v == 4) v = 0;  // b's origin vertex merged into a's
  const MeshReport rb = check_mesh(both);
  EXPECT_TRUE(rb.non_manifold_edges.empty());
  ASSERT_EQ(rb.non_manifold_vertices.size(), 1u);
  EXPECT_EQ(rb.non_manifold_vertices[0], 0u);
  EXPECT_EQ(rb.unused_vertices, 1u);
  EXPECT_FALSE(rb.closed_oriented_manifold());
}

TEST(MeshCheck, DegenerateAndInvalidTriangles) {
  TriangleMesh m = box_mesh({0, 0, 0}, {1, 1, 1});
  m.vertices_m.push_back({0.5, 0.5, 1.0});  // centre of the top face
  m.vertices_m.push_back({2, 2, 2});
  m.triangles.push_back({4, 7, 8});  // 8 = centre of top face lies on diagonal 4-7: zero area
  m.triangles.push_back({1, 1, 2});  // repeated index
  m.triangles.push_back({0, 1, 99});
  const MeshReport r = check_mesh(m);
  EXPECT_EQ(r.degenerate_triangles.size(), 2u);
  EXPECT_EQ(r.invalid_triangles.size(), 1u);
  EXPECT_FALSE(r.closed_oriented_manifold());
  EXPECT_LT(min_triangle_quality(m), 1e-12);
}

TEST(MeshCheck, TwoComponents) {
  const MeshReport r = check_mesh(concat(box_mesh({0, 0, 0}, {1, 1, 1}), box_mesh({3, 0, 0}, {4, 1, 1})));
  EXPECT_EQ(r.components, 2u);
  EXPECT_EQ(r.euler_characteristic(), 4);
  EXPECT_NEAR(*r.volume_m3, 2.0, 1e-12);
}

TEST(SelfIntersection, TwoOverlappingBoxes) {
  const TriangleMesh m = concat(box_mesh({0, 0, 0}, {1, 1, 1}), box_mesh({0.5, 0.5, 0.5}, {1.5, 1.5, 1.5}));
  const IntersectionReport r = self_intersections(m, 1000);
  EXPECT_TRUE(r.any());
  for (auto [i, j] : r.pairs) EXPECT_TRUE((i < 12) != (j < 12)) << i << " " << j;  // only across boxes
}

TEST(SelfIntersection, SeparateBoxesAndNestedBoxesDoNotIntersect) {
  EXPECT_FALSE(self_intersections(concat(box_mesh({0, 0, 0}, {1, 1, 1}), box_mesh({1.5, 0, 0}, {2, 1, 1}))).any());
  EXPECT_FALSE(
      self_intersections(concat(box_mesh({0, 0, 0}, {1, 1, 1}), box_mesh({0.25, 0.25, 0.25}, {0.75, 0.75, 0.75})))
          .any());
}

TEST(SelfIntersection, TouchingFacesCount) {
  // Coplanar contact of two boxes sharing a face plane but no vertices.
  EXPECT_TRUE(
      self_intersections(concat(box_mesh({0, 0, 0}, {1, 1, 1}), box_mesh({1, 0.25, 0.25}, {2, 0.75, 0.75}))).any());
}

TEST(SelfIntersection, DentPushedThroughTheOppositeSide) {
  TriangleMesh s = uv_sphere({0, 0, 0}, 1.0, 16, 16);
  EXPECT_FALSE(self_intersections(s).any());
  s.vertices_m.back() = Vec3(0, 0, -1.5);  // top pole pulled through the bottom
  EXPECT_TRUE(self_intersections(s).any());
}

TEST(SelfIntersection, FoldAlongASharedEdge) {
  TriangleMesh m;
  m.vertices_m = {{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, 0.5, 0}};
  m.triangles = {{0, 1, 2}, {1, 0, 3}};  // second triangle folded onto the first, same plane
  EXPECT_TRUE(self_intersections(m).any());
  m.vertices_m[3] = {0.5, -1, 0};  // unfolded: a flat quad
  EXPECT_FALSE(self_intersections(m).any());
  m.vertices_m[3] = {0.5, 0.5, 0.3};  // a real dihedral angle: only the edge in common
  EXPECT_FALSE(self_intersections(m).any());
}

TEST(SelfIntersection, SharedVertexPairs) {
  TriangleMesh m;
  m.vertices_m = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0.5}, {1, 1, -0.5}};
  m.triangles = {{0, 1, 2}, {0, 3, 4}};  // second pierces the first away from the common vertex
  EXPECT_TRUE(self_intersections(m).any());
  m.vertices_m[3] = {-1, -1, 0.5};
  m.vertices_m[4] = {-1, -1, -0.5};
  EXPECT_FALSE(self_intersections(m).any());
  // Coplanar fan neighbours meeting only at the centre.
  m.vertices_m = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}};
  m.triangles = {{0, 1, 2}, {0, 3, 4}};
  EXPECT_FALSE(self_intersections(m).any());
  m.vertices_m[3] = {1, 0.2, 0};  // now the sectors overlap
  m.vertices_m[4] = {0.2, 1, 0};
  EXPECT_TRUE(self_intersections(m).any());
}

TEST(SelfIntersection, PairTestAgreesWithSampling) {
  // Random triangle pairs: if the test says "no", no sampled point of A lies (near) on B's plane inside B.
  std::uint64_t state = 7;
  auto next = [&]() {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) / 9007199254740992.0;
  };
  int hits = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    Vec3 p[6];
    for (auto& v : p) v = Vec3(next(), next(), next());
    const bool said = triangles_intersect(p[0], p[1], p[2], p[3], p[4], p[5]);
    hits += said;
    if (said) continue;
    // Dense sampling of segment A-edges against triangle B: no crossing may be found.
    const Vec3 n = (p[4] - p[3]).cross(p[5] - p[3]);
    for (int e = 0; e < 3; ++e) {
      const Vec3 a = p[e], b = p[(e + 1) % 3];
      const double da = n.dot(a - p[3]), db = n.dot(b - p[3]);
      if (da * db >= 0) continue;
      const Vec3 x = a + (b - a) * (da / (da - db));
      const double s1 = (p[4] - p[3]).cross(x - p[3]).dot(n);
      const double s2 = (p[5] - p[4]).cross(x - p[4]).dot(n);
      const double s3 = (p[3] - p[5]).cross(x - p[5]).dot(n);
      EXPECT_FALSE(s1 > 0 && s2 > 0 && s3 > 0) << "trial " << trial;
    }
  }
  EXPECT_GT(hits, 100);
  EXPECT_LT(hits, 1900);
}

}  // namespace
}  // namespace hysim::pathology
