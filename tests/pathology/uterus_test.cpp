// The parametric uterus: topology, geometry against its parameters, ranges, regions, files.
#include "pathology/uterus.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include "pathology/mesh_check.hpp"
#include "pathology/mesh_io.hpp"
#include "pathology/mesh_query.hpp"
#include "pathology/support/shapes.hpp"

namespace hysim::pathology {
namespace {

void expect_valid_organ(const Organ& organ, const std::string& what) {
  const MeshReport r = check_mesh(organ.mesh);
  EXPECT_TRUE(r.closed_oriented_manifold()) << what << ": " << r.summary();
  EXPECT_EQ(r.euler_characteristic(), 2) << what;
  EXPECT_TRUE(r.degenerate_triangles.empty()) << what;
  // Flattest corner of the box (ap_depth 4 mm, fundal_width 45 mm) has aspect ratios near 50.
  EXPECT_GT(min_triangle_quality(organ.mesh), 0.005) << what;
  const IntersectionReport x = self_intersections(organ.mesh, 4);
  EXPECT_FALSE(x.any()) << what << ": " << x.pair_count << " intersecting pairs";
  EXPECT_EQ(organ.region.size(), organ.mesh.vertex_count());
  EXPECT_EQ(organ.mesh.tissue.size(), organ.mesh.vertex_count());
}

TEST(Uterus, DefaultOrganIsAClosedOrientedManifoldWithoutIntersections) {
  auto organ = build_organ(OrganParams{});
  ASSERT_TRUE(organ) << organ.error().message;
  expect_valid_organ(*organ, "default");
  // Every region is present on the cavity surface.
  std::set<Region> seen;
  for (std::size_t v = 0; v < organ->mesh.vertex_count(); ++v)
    if (organ->cavity[v]) seen.insert(organ->region[v]);
  EXPECT_EQ(seen.size(), kRegionCount);
}

TEST(Uterus, GeometryMatchesParameters) {
  OrganParams p;
  p.version_angle_deg = 0.0;
  auto organ = build_organ(p);
  ASSERT_TRUE(organ);
  const auto& m = organ->mesh;
  // Ostia at +-fundal_width/2 and cornual_depth above the fundal midline.
  EXPECT_NEAR(organ->left_ostium.position_m.x(), -0.5 * p.fundal_width_m, 0.0015);
  EXPECT_NEAR(organ->right_ostium.position_m.x(), 0.5 * p.fundal_width_m, 0.0015);
  const double fundal_midline = p.cervical_canal_length_m + p.cavity_length_m;
  EXPECT_NEAR(organ->left_ostium.position_m.z() - fundal_midline, p.cornual_depth_m, 0.001);
  // Cavity extent: the cavity's highest point is an ostium, its AP depth is ap_depth.
  double ymax = 0, ymin = 0, zmax = 0;
  double outer_zmax = 0, outer_xmax = 0;
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    const Vec3& x = m.vertices_m[v];
    if (organ->cavity[v]) {
      ymax = std::max(ymax, x.y());
      ymin = std::min(ymin, x.y());
      zmax = std::max(zmax, x.z());
    } else {
      outer_zmax = std::max(outer_zmax, x.z());
      outer_xmax = std::max(outer_xmax, x.x());
    }
  }
  EXPECT_NEAR(ymax - ymin, p.ap_depth_m, 1e-4);
  EXPECT_NEAR(zmax, fundal_midline + p.cornual_depth_m, 1e-3);
  // Outer size within the clinical 70-80 mm length and 45-55 mm width band at the defaults.
  EXPECT_GT(outer_zmax, 0.070);
  EXPECT_LT(outer_zmax, 0.090);
  EXPECT_GT(2 * outer_xmax, 0.045);
  EXPECT_LT(2 * outer_xmax, 0.060);
  // Distended cavity volume inside the published 0.6-11.4 mL (Bajka et al. 2009).
  EXPECT_GT(organ->cavity_volume_m3, 0.6e-6);
  EXPECT_LT(organ->cavity_volume_m3, 11.4e-6);
  // Cavity normals point into the cavity: towards the axis in the body.
  const auto normals = vertex_normals(m);
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    if (organ->cavity[v] && organ->region[v] == Region::anterior) {
      EXPECT_LT(normals[v].y(), 0.0);
    }
    if (organ->cavity[v] && organ->region[v] == Region::posterior) {
      EXPECT_GT(normals[v].y(), 0.0);
    }
  }
}

TEST(Uterus, VersionTiltsTheFundusAnteriorly) {
  OrganParams p;
  p.version_angle_deg = 30.0;
  auto ante = build_organ(p);
  p.version_angle_deg = -30.0;
  auto retro = build_organ(p);
  ASSERT_TRUE(ante && retro);
  EXPECT_NEAR(ante->axis.y(), std::sin(30.0 * M_PI / 180.0), 1e-12);
  EXPECT_GT(ante->left_ostium.position_m.y(), 0.0);
  EXPECT_LT(retro->left_ostium.position_m.y(), 0.0);
}

TEST(Uterus, RandomOrgansStayInRangeAndAreValid) {
  const int seeds = 16;
  int retroverted = 0;
  for (int seed = 1; seed <= seeds; ++seed) {
    base::Rng rng(static_cast<std::uint64_t>(seed));
    const OrganParams p = random_organ_params(rng);
    for (const auto& row : organ_param_table()) {
      const double v = organ_param_value(p, row);
      EXPECT_GE(v, row.min) << row.name << " seed " << seed;
      EXPECT_LE(v, row.max) << row.name << " seed " << seed;
    }
    ASSERT_TRUE(validate(p)) << validate(p).error().message;
    retroverted += p.version_angle_deg < 0;
    auto organ = build_organ(p);
    ASSERT_TRUE(organ) << organ.error().message;
    expect_valid_organ(*organ, "seed " + std::to_string(seed));
  }
  EXPECT_GT(retroverted, 0);
  EXPECT_LT(retroverted, seeds / 2);
}

TEST(Uterus, ExtremeCornersOfTheParameterBoxAreValid) {
  // Every combination of min/max of the shape parameters that passes validation builds a valid mesh.
  const char* names[] = {"cavity_length", "fundal_width", "cornual_depth", "ap_depth", "wall_thickness"};
  int built = 0;
  for (int mask = 0; mask < 32; ++mask) {
    OrganParams p;
    p.points_per_ring = 32;
    for (int b = 0; b < 5; ++b) {
      const OrganParamInfo* info = find_organ_param(names[b]);
      ASSERT_TRUE(set_organ_param(p, names[b], (mask >> b) & 1 ? info->max : info->min));
    }
    if (!validate(p)) continue;
    auto organ = build_organ(p);
    ASSERT_TRUE(organ);
    expect_valid_organ(*organ, "corner " + std::to_string(mask));
    ++built;
  }
  EXPECT_GT(built, 10);
}

TEST(Uterus, ParameterTableAndValidation) {
  const auto table = organ_param_table();
  ASSERT_EQ(table.size(), 8u);
  const OrganParams defaults;
  for (const auto& row : table) {
    EXPECT_LT(row.min, row.max);
    EXPECT_GE(row.default_value, row.min);
    EXPECT_LE(row.default_value, row.max);
    EXPECT_NEAR(organ_param_value(defaults, row), row.default_value, 1e-9) << row.name;
    EXPECT_GT(std::string(row.source).size(), 10u);
    OrganParams p;
    auto too_big = set_organ_param(p, row.name, row.max + 1);
    ASSERT_FALSE(too_big);
    EXPECT_NE(too_big.error().message.find(row.name), std::string::npos);
    EXPECT_FALSE(set_organ_param(p, row.name, std::nan("")));
    EXPECT_TRUE(set_organ_param(p, row.name, row.min));
  }
  EXPECT_FALSE(set_organ_param(const_cast<OrganParams&>(defaults), "no_such", 1.0));
  OrganParams p;
  p.cavity_length_m = 0.1;
  EXPECT_FALSE(validate(p));
  p = OrganParams{};
  p.points_per_ring = 30;
  EXPECT_FALSE(validate(p));
  p = OrganParams{};
  p.cornual_depth_m = 0.010;
  p.cavity_length_m = 0.025;
  auto st = validate(p);
  ASSERT_FALSE(st);
  EXPECT_NE(st.error().message.find("cornual_depth"), std::string::npos);
}

TEST(Uterus, RegionNamesRoundTrip) {
  for (std::size_t i = 0; i < kRegionCount; ++i) {
    auto r = region_from_string(to_string(static_cast<Region>(i)));
    ASSERT_TRUE(r);
    EXPECT_EQ(static_cast<std::size_t>(*r), i);
  }
  auto bad = region_from_string("ovary");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("left-cornu"), std::string::npos);
}

TEST(Uterus, Deterministic) {
  base::Rng a(99), b(99);
  auto o1 = build_organ(random_organ_params(a));
  auto o2 = build_organ(random_organ_params(b));
  ASSERT_TRUE(o1 && o2);
  ASSERT_EQ(o1->mesh.vertex_count(), o2->mesh.vertex_count());
  for (std::size_t v = 0; v < o1->mesh.vertex_count(); ++v) ASSERT_EQ(o1->mesh.vertices_m[v], o2->mesh.vertices_m[v]);
}

TEST(Uterus, LoadedOrganKeepsCavityAndRegions) {
  OrganParams p;
  p.points_per_ring = 32;
  auto organ = build_organ(p);
  ASSERT_TRUE(organ);
  const auto path = std::filesystem::temp_directory_path() / "hysim_uterus_test_organ.ply";
  ASSERT_TRUE(write_mesh(path, organ->mesh));
  auto loaded = load_organ(path);
  ASSERT_TRUE(loaded) << loaded.error().message;
  std::size_t agree = 0, cavity = 0;
  for (std::size_t v = 0; v < organ->mesh.vertex_count(); ++v) {
    agree += loaded->cavity[v] == organ->cavity[v];
    cavity += loaded->cavity[v];
  }
  EXPECT_GT(static_cast<double>(agree), 0.97 * static_cast<double>(organ->mesh.vertex_count()));
  // Away from the os rim (where the normal looks out of the canal) the classification is exact.
  for (std::size_t v = 0; v < organ->mesh.vertex_count(); ++v)
    if (organ->mesh.vertices_m[v].norm() > 0.02) {
      ASSERT_EQ(loaded->cavity[v], organ->cavity[v]) << v;
    }
  EXPECT_GT(cavity, 0u);
  EXPECT_LT((loaded->left_ostium.position_m - organ->left_ostium.position_m).norm(), 0.006);
  std::filesystem::remove(path);
}

TEST(Uterus, ALoadedOrganMeasuresItsOwnWallAndFreeDepth) {
  // Two organs of another wall and depth, written and read back as files: the measured wall follows
  // the wall parameter (the nearest outer vertex is at most the wall's offset away, and no nearer
  // than most of it) and the measured free depth grows with the distended depth.
  double depth[2] = {0, 0};
  const double walls[2] = {0.008, 0.018}, aps[2] = {0.008, 0.018};
  for (int k = 0; k < 2; ++k) {
    OrganParams p;
    p.points_per_ring = 32;
    p.wall_thickness_m = walls[k];
    p.ap_depth_m = aps[k];
    auto organ = build_organ(p);
    ASSERT_TRUE(organ);
    EXPECT_EQ(organ->wall_thickness_m, walls[k]);
    EXPECT_EQ(organ->free_depth_m, aps[k]);
    const auto path = std::filesystem::temp_directory_path() / "hysim_uterus_test_wall.ply";
    ASSERT_TRUE(write_mesh(path, organ->mesh));
    auto loaded = load_organ(path);
    std::filesystem::remove(path);
    ASSERT_TRUE(loaded) << loaded.error().message;
    EXPECT_GT(loaded->wall_thickness_m, 0.7 * walls[k]);
    EXPECT_LT(loaded->wall_thickness_m, 1.05 * walls[k]);
    EXPECT_GT(loaded->free_depth_m, 0.5 * aps[k]);
    depth[k] = loaded->free_depth_m;
  }
  EXPECT_GT(depth[1], depth[0] + 0.004);
}

TEST(Uterus, LoadingRejectsMeshesThatAreNotClosedOrientedManifolds) {
  auto open = organ_from_mesh(testing::open_cylinder(0.01, 0.02, 16, 4), "open.ply");
  ASSERT_FALSE(open);
  EXPECT_NE(open.error().message.find("open.ply"), std::string::npos);
  EXPECT_NE(open.error().message.find("closed"), std::string::npos);
  TriangleMesh flipped = testing::box_mesh({0, 0, 0}, {0.01, 0.01, 0.01});
  std::swap(flipped.triangles[0][1], flipped.triangles[0][2]);
  EXPECT_FALSE(organ_from_mesh(flipped, "flipped.off"));
  // Closed and oriented but solid: no cavity.
  auto solid = organ_from_mesh(testing::uv_sphere({0, 0, 0}, 0.02, 12, 16), "ball.stl");
  ASSERT_FALSE(solid);
  EXPECT_NE(solid.error().message.find("cavity"), std::string::npos);
}

}  // namespace
}  // namespace hysim::pathology
