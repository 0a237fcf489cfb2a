// The SSE spring loop against the scalar reference, the pressure load against the derivative of the
// enclosed volume, the refitted BVH against brute force, the lazily refit BVH's containment while
// the tissue moves, springs between fixed nodes left out of the hot loop, and the cavity opening
// with pressure.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "physics/bvh.hpp"
#include "physics/contact.hpp"
#include "physics/geometry.hpp"
#include "physics/springs.hpp"
#include "physics/step.hpp"
#include "physics/support/cavity.hpp"

namespace hysim::physics {
namespace {

Model small_cavity(Pathology p) {
  CavitySpec spec;
  spec.around = 24;
  spec.rings = 10;
  spec.pathology = p;
  return *make_cavity(spec).builder.build(default_scene_options());
}

void deform(const Model& m, State& s) {
  for (std::size_t i = 0; i < m.node_count(); ++i) {
    const double t = 0.37 * static_cast<double>(i);
    s.set_position(i, s.position(i) + 4e-4 * Vec3(std::sin(t), std::cos(1.3 * t), std::sin(2.1 * t)));
    s.set_velocity(i, 0.01 * Vec3(std::cos(t), std::sin(0.7 * t), 0.5));
  }
}

TEST(Springs, SimdLoopMatchesScalarReference) {
  const Model m = small_cavity(Pathology::myoma);
  State s = make_state(m);
  deform(m, s);
  std::vector<float> f1(s.f.size(), 0.0f), f2(s.f.size(), 0.0f);
  accumulate_spring_forces(m, s.x.data(), s.v.data(), f1.data());
  accumulate_spring_forces_scalar(m, s.x.data(), s.v.data(), f2.data());
  double scale = 0.0;
  for (const float f : f2) scale = std::max(scale, static_cast<double>(std::abs(f)));
  ASSERT_GT(scale, 0.0);
  for (std::size_t i = 0; i < f1.size(); ++i) ASSERT_NEAR(f1[i], f2[i], 1e-4 * scale) << i;
}

TEST(Pressure, ForceIsPressureTimesVolumeGradient) {
  // Virtual work: the pressure force on a node is p dV/dx_i (central differences of enclosed_volume).
  const Model m = small_cavity(Pathology::none);
  State s = make_state(m);
  s.cavity_pressure_pa = 8000.0;
  s.v.assign(s.v.size(), 0.0f);
  const std::vector<float> x0 = s.x;
  State springs_only = s;
  springs_only.cavity_pressure_pa = 0.0;
  compute_forces(m, s);
  compute_forces(m, springs_only);
  double total[3] = {0, 0, 0};
  for (std::size_t i = 0; i < m.node_count(); ++i)
    for (std::size_t c = 0; c < 3; ++c) total[c] += s.f[4 * i + c] - springs_only.f[4 * i + c];
  for (const double t : total) EXPECT_NEAR(t, 0.0, 1e-6);  // closed surface: no net force
  for (const std::size_t i : {std::size_t{0}, std::size_t{5}, std::size_t{77}, std::size_t{150}}) {
    for (std::size_t c = 0; c < 3; ++c) {
      State probe = s;
      const double h = 1e-5;
      probe.x[4 * i + c] = x0[4 * i + c] + static_cast<float>(h);
      const double vp = enclosed_volume(m, probe);
      probe.x[4 * i + c] = x0[4 * i + c] - static_cast<float>(h);
      const double vm = enclosed_volume(m, probe);
      const double expected = 8000.0 * (vp - vm) / (2 * h);
      EXPECT_NEAR(s.f[4 * i + c] - springs_only.f[4 * i + c], expected, 1e-3 * std::abs(expected) + 1e-7);
    }
  }
}

TEST(Pressure, CavityOpensWithPressureAndCollapsesWhenItFalls) {
  const Model m = small_cavity(Pathology::myoma);
  State s = make_state(m);
  const double v0 = enclosed_volume(m, s);
  ASSERT_GT(v0, 0.0);
  s.cavity_pressure_pa = mmhg_to_pa(100.0);
  for (int t = 0; t < 1500; ++t) ASSERT_EQ(step(m, s), StepStatus::ok);
  const double open = enclosed_volume(m, s);
  EXPECT_GT(open, 1.05 * v0);
  s.cavity_pressure_pa = mmhg_to_pa(30.0);
  for (int t = 0; t < 1500; ++t) ASSERT_EQ(step(m, s), StepStatus::ok);
  const double lower = enclosed_volume(m, s);
  EXPECT_LT(lower, open);
  EXPECT_GT(lower, v0);
  s.cavity_pressure_pa = 0.0;
  for (int t = 0; t < 3000; ++t) ASSERT_EQ(step(m, s), StepStatus::ok);
  EXPECT_NEAR(enclosed_volume(m, s) / v0, 1.0, 0.01);  // back to the unloaded shape
}

TEST(Bvh, RefittedQueryFindsEveryOverlappingTriangle) {
  const Model m = small_cavity(Pathology::polyp);
  State s = make_state(m);
  deform(m, s);
  refit_bvh(m, s.x.data(), 0.0f, s.work.bvh_boxes);
  std::vector<std::uint32_t> out(m.triangle_count());
  for (int q = 0; q < 20; ++q) {
    const Vec3 c = s.position(static_cast<std::size_t>(q * 37) % m.node_count());
    const float r = 2e-3f + 1e-4f * static_cast<float>(q);
    Box box{{static_cast<float>(c.x()) - r, static_cast<float>(c.y()) - r, static_cast<float>(c.z()) - r},
            {static_cast<float>(c.x()) + r, static_cast<float>(c.y()) + r, static_cast<float>(c.z()) + r}};
    const std::size_t n = query_bvh(m, s.work.bvh_boxes, box, out);
    std::vector<std::uint32_t> got(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(n)), want;
    for (std::uint32_t t = 0; t < m.triangle_count(); ++t) {
      bool overlap = true;
      for (int k = 0; k < 3; ++k) {
        float lo = 1e30f, hi = -1e30f;
        for (const std::uint32_t v : m.triangles[t]) {
          lo = std::min(lo, s.x[4 * v + static_cast<std::size_t>(k)]);
          hi = std::max(hi, s.x[4 * v + static_cast<std::size_t>(k)]);
        }
        overlap = overlap && lo <= box.hi[k] && box.lo[k] <= hi;
      }
      if (overlap) want.push_back(t);
    }
    // Leaves are returned whole: no overlapping triangle may be missed, few extra may come along.
    std::sort(got.begin(), got.end());
    EXPECT_TRUE(std::includes(got.begin(), got.end(), want.begin(), want.end())) << "query " << q;
    EXPECT_LE(got.size(), 4 * want.size() + 8) << "query " << q;
    EXPECT_FALSE(want.empty());
  }
}

TEST(Bvh, LazyRefitKeepsEveryTriangleInsideItsLeafBox) {
  // The boxes are refit only when a node leaves the margin; whenever a tick queries them, every
  // collision triangle must lie inside its leaf's box (else a query could miss it).
  const Model m = small_cavity(Pathology::polyp);
  State s = make_state(m);
  s.cavity_pressure_pa = 6000.0;
  s.tool.active = true;
  s.tool.shape_count = 1;
  s.tool.shapes[0].radius_m = 1.5e-3;
  std::uint64_t ticks = 0;
  for (int t = 0; t < 600; ++t) {
    s.cavity_pressure_pa = 6000.0 + 4000.0 * std::sin(0.02 * t);  // the lining breathes by millimetres
    s.tool.device_position_m = Vec3(0.0, 0.0, 0.02 + 0.01 * std::sin(0.01 * t));
    ASSERT_EQ(step(m, s), StepStatus::ok);
    ++ticks;
    maintain_bvh(m, s);  // what the next tick does before its queries
    for (std::size_t i = 0; i < m.bvh.size(); ++i) {
      const BvhNode& node = m.bvh[i];
      for (std::uint32_t k = node.first; node.count > 0 && k < node.first + node.count; ++k)
        for (const std::uint32_t v : m.triangles[m.bvh_triangles[k]])
          for (int c = 0; c < 3; ++c) {
            ASSERT_GE(s.x[4 * v + static_cast<std::size_t>(c)], s.work.bvh_boxes[i].lo[c]) << "tick " << t;
            ASSERT_LE(s.x[4 * v + static_cast<std::size_t>(c)], s.work.bvh_boxes[i].hi[c]) << "tick " << t;
          }
    }
  }
  EXPECT_GT(s.bvh_refits, 1u);     // it does refit as the lining moves...
  EXPECT_LT(s.bvh_refits, ticks);  // ...but not every tick
}

TEST(Springs, SpringsBetweenFixedNodesAreLeftOutAndChangeNothing) {
  // The same chain with and without extra springs among its fixed end nodes: same motion.
  const auto chain = [](bool extra) {
    ModelBuilder b;
    for (int i = 0; i < 6; ++i) b.add_node({0.01 * i, 0.0, 0.0}, 1e-3, Material::myometrium);
    b.add_node({0.0, 0.01, 0.0}, 1e-3, Material::myometrium);
    b.fix_node(0);
    b.fix_node(5);
    b.fix_node(6);
    for (std::uint32_t i = 0; i + 1 < 6; ++i)
      b.add_spring({.a = i, .b = i + 1, .rest_length_m = 0.008, .stiffness_n_per_m = 50.0});
    if (extra) {
      b.add_spring({.a = 0, .b = 6, .rest_length_m = 0.002, .stiffness_n_per_m = 500.0});
      b.add_spring({.a = 5, .b = 6, .rest_length_m = 0.004, .stiffness_n_per_m = 500.0});
    }
    return *b.build();
  };
  const Model plain = chain(false), padded = chain(true);
  EXPECT_EQ(padded.spring_count(), 7u);
  EXPECT_EQ(padded.stepped_springs, 5u);
  EXPECT_EQ(plain.stepped_springs, 5u);
  ASSERT_EQ(padded.free_runs.size(), 1u);
  EXPECT_EQ(padded.free_runs[0][0], 1u);
  EXPECT_EQ(padded.free_runs[0][1], 5u);
  State a = make_state(plain), b = make_state(padded);
  for (int t = 0; t < 500; ++t) {
    step(plain, a, 1e-4);
    step(padded, b, 1e-4);
  }
  for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(a.position(i), b.position(i)) << i;
  EXPECT_NE(a.position(2), plain.rest_position(2));  // the chain did move (springs 20 % short)
}

TEST(PathologyContact, AVertexBehindAWallFaceIsPushedOutByKTimesDepth) {
  const Model m = small_cavity(Pathology::polyp);
  State s = make_state(m);
  // A free pathology vertex and a wall face well away from it at rest (not a fused neighbour).
  std::uint32_t v = 0, face = 0;
  bool found = false;
  for (const std::uint32_t c : m.collide_nodes) {
    if (m.node_group[c] == 0 || m.inv_mass_per_kg[c] <= 0.0) continue;
    for (std::uint32_t t = 0; t < m.triangle_count() && !found; ++t) {
      if (m.triangle_group[t] != 0 || !(m.triangle_flags[t] & kTriangleCollide)) continue;
      const auto& tri = m.triangles[t];
      const Vec3 centre = (m.rest_position(tri[0]) + m.rest_position(tri[1]) + m.rest_position(tri[2])) / 3.0;
      const double d = (centre - m.rest_position(c)).norm();
      if (d > 2.0 * m.options.pathology_clearance_m && d < 6e-3) v = c, face = t, found = true;
    }
    if (found) break;
  }
  ASSERT_TRUE(found);
  const auto& tri = m.triangles[face];
  const Vec3 a = s.position(tri[0]), b = s.position(tri[1]), c = s.position(tri[2]);
  const Vec3 n = (b - a).cross(c - a).normalized();  // from the fluid into the tissue
  const double depth = 0.3e-3;
  s.set_position(v, (a + b + c) / 3.0 + depth * n);  // behind the face, in its face region
  maintain_bvh(m, s);                                // as step() does before the pair search
  for (std::uint64_t k = 0; k < kPathologySlices; ++k) {
    s.ticks = k;
    update_pathology_pairs(m, s);
  }
  std::size_t of_v = 0;
  bool has_face = false;
  for (std::size_t sl = 0; sl < kPathologySlices; ++sl)
    for (std::size_t i = 0; i < s.work.slice_pair_count[sl]; ++i) {
      const PathologyPair& pp = s.work.pathology_pairs[sl * kPairsPerSlice + i];
      if (pp.node != v) continue;
      ++of_v;
      has_face = has_face || pp.triangle == face;
    }
  EXPECT_LE(of_v, kPairsPerNode);
  EXPECT_TRUE(has_face);
  State unpaired = s;
  unpaired.work.slice_pair_count.fill(0);
  compute_forces(m, s);
  compute_forces(m, unpaired);
  const Vec3 push(s.f[4 * v] - unpaired.f[4 * v], s.f[4 * v + 1] - unpaired.f[4 * v + 1],
                  s.f[4 * v + 2] - unpaired.f[4 * v + 2]);
  const Vec3 expected = -m.options.pathology_contact_n_per_m * depth * n;
  EXPECT_NEAR((push - expected).norm(), 0.0, 1e-3 * expected.norm() + 1e-7);
}

// Brute force over every triangle, independent of the BVH and of the fused-neighbour index: the
// wall faces (not the vertex's own, not within the clearance at rest) within the reach, nearest
// first. The pairing must keep each vertex's nearest kPairsPerNode of them.
std::vector<double> brute_force_pair_distances(const Model& m, const State& s, std::uint32_t v) {
  std::vector<double> d;
  const Vec3 x = s.position(v), r = m.rest_position(v);
  for (std::uint32_t t = 0; t < m.triangle_count(); ++t) {
    const auto& tri = m.triangles[t];
    if (!(m.triangle_flags[t] & kTriangleCollide) || m.triangle_group[t] != 0) continue;
    if (tri[0] == v || tri[1] == v || tri[2] == v) continue;
    const TrianglePoint rest =
        closest_on_triangle(r, m.rest_position(tri[0]), m.rest_position(tri[1]), m.rest_position(tri[2]));
    if ((rest.point - r).norm() < m.options.pathology_clearance_m) continue;
    const TrianglePoint now = closest_on_triangle(x, s.position(tri[0]), s.position(tri[1]), s.position(tri[2]));
    const double dn = (now.point - x).norm();
    if (dn <= kPathologyReach) d.push_back(dn);
  }
  std::sort(d.begin(), d.end());
  if (d.size() > kPairsPerNode) d.resize(kPairsPerNode);
  return d;
}

TEST(PathologyContact, EachVertexPairsWithItsNearestUnfusedWallFacesAsBruteForceFinds) {
  std::size_t full = 0, partial = 0;
  for (const Pathology kind : {Pathology::polyp, Pathology::myoma}) {
    const Model m = small_cavity(kind);
    // The fused-neighbour index against brute force at rest.
    for (const std::uint32_t v : m.collide_nodes) {
      if (m.node_group[v] == 0 || m.inv_mass_per_kg[v] <= 0.0) continue;
      std::vector<std::uint32_t> fused;
      const Vec3 r = m.rest_position(v);
      for (std::uint32_t t = 0; t < m.triangle_count(); ++t) {
        const auto& tri = m.triangles[t];
        if (!(m.triangle_flags[t] & kTriangleCollide) || m.triangle_group[t] != 0) continue;
        if (tri[0] == v || tri[1] == v || tri[2] == v) continue;
        const TrianglePoint p =
            closest_on_triangle(r, m.rest_position(tri[0]), m.rest_position(tri[1]), m.rest_position(tri[2]));
        if ((p.point - r).norm() < m.options.pathology_clearance_m) fused.push_back(t);
      }
      const std::vector<std::uint32_t> indexed(m.fused_triangles.begin() + m.fused_begin[v],
                                               m.fused_triangles.begin() + m.fused_begin[v + 1]);
      ASSERT_EQ(indexed, fused) << "node " << v;
    }
    // The cavity closed onto the pathology three ways (the free wall nodes moved part of the way
    // towards its centre, everything jittered by 0.4 mm): every vertex's pairs are the brute force's
    // nearest faces.
    Vec3 centre = Vec3::Zero();
    double pathology_nodes = 0.0;
    for (const std::uint32_t v : m.collide_nodes)
      if (m.node_group[v] != 0) centre += m.rest_position(v), pathology_nodes += 1.0;
    centre /= pathology_nodes;
    const std::size_t full_before = full;
    for (const double closing : {0.1, 0.2, 0.3, 0.5, 0.7}) {
      State s = make_state(m);
      for (std::uint32_t i = 0; i < m.node_count(); ++i) {
        if (m.inv_mass_per_kg[i] <= 0.0) continue;
        const double t = 0.37 * static_cast<double>(i);
        Vec3 p = s.position(i) + 4e-4 * Vec3(std::sin(t), std::cos(1.3 * t), std::sin(2.1 * t));
        if (m.node_group[i] == 0) p += closing * (centre - p);
        s.set_position(i, p);
      }
      maintain_bvh(m, s);
      for (std::uint64_t k = 0; k < kPathologySlices; ++k) {
        s.ticks = k;
        update_pathology_pairs(m, s);
      }
      for (const std::uint32_t v : m.collide_nodes) {
        if (m.node_group[v] == 0 || m.inv_mass_per_kg[v] <= 0.0) continue;
        std::vector<double> got;
        for (std::size_t sl = 0; sl < kPathologySlices; ++sl)
          for (std::size_t i = 0; i < s.work.slice_pair_count[sl]; ++i) {
            const PathologyPair& pp = s.work.pathology_pairs[sl * kPairsPerSlice + i];
            if (pp.node != v) continue;
            const auto& tri = m.triangles[pp.triangle];
            got.push_back(
                (closest_on_triangle(s.position(v), s.position(tri[0]), s.position(tri[1]), s.position(tri[2])).point -
                 s.position(v))
                    .norm());
          }
        std::sort(got.begin(), got.end());
        const std::vector<double> want = brute_force_pair_distances(m, s, v);
        ASSERT_EQ(got, want) << "node " << v << ", closing " << closing;
        full += want.size() == kPairsPerNode;
        partial += !want.empty() && want.size() < kPairsPerNode;
      }
    }
    EXPECT_GT(full, full_before);  // each kind was compared on full lists...
  }
  EXPECT_GT(partial, 0u);  // ...and partly filled ones were too
}

TEST(PathologyContact, OnlyAVertexThatMovedIsRePairedUntilTheWallMoves) {
  const Model m = small_cavity(Pathology::polyp);
  State s = make_state(m);
  // Close the cavity onto the polyp (as above) and pair every slice.
  Vec3 centre = Vec3::Zero();
  double count = 0.0;
  std::vector<std::uint32_t> vertices;
  for (const std::uint32_t v : m.collide_nodes)
    if (m.node_group[v] != 0) {
      centre += m.rest_position(v), count += 1.0;
      if (m.inv_mass_per_kg[v] > 0.0) vertices.push_back(v);
    }
  centre /= count;
  for (std::uint32_t i = 0; i < m.node_count(); ++i)
    if (m.inv_mass_per_kg[i] > 0.0 && m.node_group[i] == 0)
      s.set_position(i, s.position(i) + 0.5 * (centre - s.position(i)));
  const auto pair_all = [&] {
    maintain_bvh(m, s);
    for (std::uint64_t k = 0; k < kPathologySlices; ++k) {
      s.ticks = k;
      update_pathology_pairs(m, s);
    }
  };
  const auto pairs_of = [&](std::uint32_t v) {
    std::vector<std::uint32_t> t;
    for (std::size_t sl = 0; sl < kPathologySlices; ++sl)
      for (std::size_t i = 0; i < s.work.slice_pair_count[sl]; ++i)
        if (s.work.pathology_pairs[sl * kPairsPerSlice + i].node == v)
          t.push_back(s.work.pathology_pairs[sl * kPairsPerSlice + i].triangle);
    return t;
  };
  pair_all();
  EXPECT_EQ(s.pair_vertex_updates, vertices.size());
  // A vertex with pairs moves 0.1 mm (inside the BVH margin, no refit): it alone is re-paired, and
  // everyone else's pairs stay as they were.
  std::uint32_t moved = vertices.front();
  for (const std::uint32_t v : vertices)
    if (!pairs_of(v).empty()) moved = v;
  std::vector<std::vector<std::uint32_t>> before;
  for (const std::uint32_t v : vertices) before.push_back(pairs_of(v));
  s.x[4 * std::size_t{moved}] += 1e-4f;
  const std::uint64_t updates = s.pair_vertex_updates;
  pair_all();
  EXPECT_EQ(s.pair_vertex_updates, updates + 1);
  for (std::size_t k = 0; k < vertices.size(); ++k)
    if (vertices[k] != moved) {
      EXPECT_EQ(pairs_of(vertices[k]), before[k]) << vertices[k];
    }
  EXPECT_EQ(pairs_of(moved).size(), brute_force_pair_distances(m, s, moved).size());
  // Nothing moves: nothing is re-paired.
  pair_all();
  EXPECT_EQ(s.pair_vertex_updates, updates + 1);
  // A wall node moves 0.1 mm: a new wall epoch, every vertex re-paired.
  for (std::uint32_t i = 0; i < m.node_count(); ++i)
    if (m.inv_mass_per_kg[i] > 0.0 && m.node_group[i] == 0) {
      s.x[4 * std::size_t{i} + 1] += 1e-4f;
      break;
    }
  pair_all();
  EXPECT_EQ(s.pair_vertex_updates, updates + 1 + vertices.size());
}

TEST(PathologyContact, AWallFaceUnderManyVerticesTakesNoMoreThanOneK) {
  // Six pathology vertices behind one wall face, 0.3 mm deep: each pair is divided by the largest
  // summed weight among its nodes, so the face's nodes together take k * depth, not six times that,
  // and each pair stays equal and opposite (the forces sum to zero).
  const Model m = small_cavity(Pathology::polyp);
  State s = make_state(m);
  // Any wall face and any six free pathology vertices: the pairs are set by hand below.
  std::uint32_t face = 0;
  while (face < m.triangle_count() && (m.triangle_group[face] != 0 || !(m.triangle_flags[face] & kTriangleCollide)))
    ++face;
  ASSERT_LT(face, m.triangle_count());
  std::vector<std::uint32_t> verts;
  for (const std::uint32_t c : m.collide_nodes)
    if (m.node_group[c] != 0 && m.inv_mass_per_kg[c] > 0.0 && verts.size() < 6) verts.push_back(c);
  ASSERT_EQ(verts.size(), 6u);
  const auto& tri = m.triangles[face];
  const Vec3 a = s.position(tri[0]), b = s.position(tri[1]), c = s.position(tri[2]);
  const Vec3 n = (b - a).cross(c - a).normalized();
  const double depth = 0.3e-3;
  for (const std::uint32_t v : verts) s.set_position(v, (a + b + c) / 3.0 + depth * n);
  // Only these six pairs: the vertices against this face.
  s.work.slice_pair_count.fill(0);
  for (std::size_t i = 0; i < verts.size(); ++i) s.work.pathology_pairs[i] = {verts[i], face};
  s.work.slice_pair_count[0] = verts.size();
  State unpaired = s;
  unpaired.work.slice_pair_count.fill(0);
  compute_forces(m, s);
  compute_forces(m, unpaired);
  const auto extra = [&](std::uint32_t v) {
    return Vec3(s.f[4 * v] - unpaired.f[4 * v], s.f[4 * v + 1] - unpaired.f[4 * v + 1],
                s.f[4 * v + 2] - unpaired.f[4 * v + 2]);
  };
  const double k = m.options.pathology_contact_n_per_m;
  Vec3 on_face = Vec3::Zero(), on_vertices = Vec3::Zero();
  for (const std::uint32_t v : tri) on_face += extra(v);
  for (const std::uint32_t v : verts) on_vertices += extra(v);
  // Each vertex has weight 1 and each face node 6/3 = 2: every pair is divided by 2.
  EXPECT_NEAR((on_face - 6.0 * k * depth / 2.0 * n).norm(), 0.0, 1e-3 * k * depth);
  EXPECT_NEAR((on_face + on_vertices).norm(), 0.0, 1e-3 * k * depth);  // float sums of large spring forces
  for (const std::uint32_t v : tri) EXPECT_LE(extra(v).norm(), k * depth * 1.001) << v;
  for (const std::uint32_t v : verts) EXPECT_NEAR((extra(v) + k * depth / 2.0 * n).norm(), 0.0, 1e-3 * k * depth);
}

}  // namespace
}  // namespace hysim::physics
