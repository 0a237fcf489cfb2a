// The pathology designer against analytic shapes, topology, spring classes, perturbation statistics,
// Table 1 (myoma spherical and stiff, polyp elongated and soft), self-intersections and determinism.
#include "pathology/designer.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "pathology/mesh_check.hpp"
#include "pathology/profile.hpp"
#include "physics/material.hpp"

namespace hysim::pathology {
namespace {

using physics::Material;
using physics::SpringKind;
constexpr double kPi = std::numbers::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

PathologyParams myoma(int figo, double diameter_mm = 20.0) {
  PathologyParams p;
  p.type = PathologyType::myoma;
  p.myoma.figo = figo;
  p.myoma.diameter_m = diameter_mm * 1e-3;
  return p;
}

PathologyParams polyp(PolypBase base, double length_mm = 12.0, double w1_mm = 6.0, double w2_mm = 6.0) {
  PathologyParams p;
  p.type = PathologyType::polyp;
  p.polyp.base = base;
  p.polyp.length_m = length_mm * 1e-3;
  p.polyp.width1_m = w1_mm * 1e-3;
  p.polyp.width2_m = w2_mm * 1e-3;
  return p;
}

PathologyParams undistorted(PathologyParams p) {
  p.octaves = std::vector<PerturbationOctave>{};
  return p;
}

Pathology make(const PathologyParams& p) {
  auto r = generate(p);
  EXPECT_TRUE(r.has_value()) << (r ? "" : r.error().message);
  return r ? std::move(*r) : Pathology{};
}

std::vector<PathologyParams> variety() {
  std::vector<PathologyParams> v = {myoma(0),
                                    myoma(1),
                                    myoma(2),
                                    myoma(1, 2.0),
                                    myoma(2, 100.0),
                                    polyp(PolypBase::sessile),
                                    polyp(PolypBase::pedunculated),
                                    polyp(PolypBase::sessile, 30, 8, 14),
                                    polyp(PolypBase::pedunculated, 1.5, 1, 0.6)};
  PathologyParams f = myoma(-1);
  f.myoma.intramural_fraction = 0.0;
  v.push_back(f);
  f.myoma.intramural_fraction = 0.94;
  v.push_back(f);
  PathologyParams split = polyp(PolypBase::pedunculated, 20, 8, 8);
  split.polyp.split_tip = 0.3;
  v.push_back(split);
  return v;
}

// Least-squares sphere |p - c|^2 = R^2 (linear in c and R^2 - |c|^2); returns rms residual / R.
double sphere_fit_residual(const std::vector<Vec3>& pts) {
  Eigen::MatrixXd a(static_cast<Eigen::Index>(pts.size()), 4);
  Eigen::VectorXd b(static_cast<Eigen::Index>(pts.size()));
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    a.row(r) << 2 * pts[i].x(), 2 * pts[i].y(), 2 * pts[i].z(), 1.0;
    b(r) = pts[i].squaredNorm();
  }
  const Eigen::Vector4d x = a.colPivHouseholderQr().solve(b);
  const Vec3 c = x.head<3>();
  const double radius = std::sqrt(x(3) + c.squaredNorm());
  double sum = 0.0;
  for (const Vec3& p : pts) sum += std::pow((p - c).norm() - radius, 2);
  return std::sqrt(sum / static_cast<double>(pts.size())) / radius;
}

TEST(Designer, GridTopologyOpenAtTheSocketClosedWithCap) {
  for (const PathologyParams& p : variety()) {
    const Pathology r = make(p);
    const std::size_t rings = r.params.rings, points = r.params.points;
    ASSERT_EQ(r.surface.vertex_count(), rings * points + 1);
    EXPECT_EQ(r.surface.triangle_count(), 2 * (rings - 1) * points + points);
    const MeshReport open = check_mesh(r.surface);
    EXPECT_EQ(open.euler_characteristic(), 1);  // a disc
    EXPECT_TRUE(open.manifold());
    EXPECT_TRUE(open.consistently_oriented);
    EXPECT_TRUE(open.degenerate_triangles.empty());
    EXPECT_EQ(open.components, 1u);
    ASSERT_EQ(open.boundary_loops.size(), 1u);
    const auto& loop = open.boundary_loops[0];
    EXPECT_EQ(loop.size(), points);
    for (auto v : loop) EXPECT_EQ(r.surface.vertices_m[v].z(), 0.0);
    // The rim is the loop, counter-clockwise seen from +z (positive signed area in xy).
    ASSERT_EQ(r.rim.size(), points);
    double area2 = 0.0;
    for (std::size_t i = 0; i < points; ++i) {
      const Vec3& a = r.surface.vertices_m[r.rim[i]];
      const Vec3& b = r.surface.vertices_m[r.rim[(i + 1) % points]];
      area2 += a.x() * b.y() - a.y() * b.x();
      EXPECT_TRUE(std::find(loop.begin(), loop.end(), r.rim[i]) != loop.end());
    }
    EXPECT_GT(area2, 0.0);
    // Socket ellipse: the rim lies on it.
    for (auto v : r.rim) {
      const Vec3& q = r.surface.vertices_m[v];
      EXPECT_NEAR(std::pow(q.x() / r.socket_semi_axis_x_m, 2) + std::pow(q.y() / r.socket_semi_axis_y_m, 2), 1.0, 1e-9);
    }
    // Pole vertex at the tip, on the axis for undistorted designs.
    const MeshReport closed = check_mesh(capped_surface(r));
    EXPECT_EQ(closed.euler_characteristic(), 2);
    EXPECT_TRUE(closed.closed_oriented_manifold()) << closed.summary();
    EXPECT_GT(*closed.volume_m3, 0.0);  // outward orientation
  }
}

TEST(Designer, NormalsPointOutward) {
  for (const PathologyParams& p : variety()) {
    if (p.type == PathologyType::polyp && p.polyp.split_tip > 0) continue;  // the cleft faces sideways
    const Pathology r = make(undistorted(p));
    ASSERT_EQ(r.normals.size(), r.surface.vertex_count());
    for (std::size_t v = 0; v < r.normals.size(); ++v) {
      EXPECT_NEAR(r.normals[v].norm(), 1.0, 1e-12);
      // Outward: away from the vertex's skeleton point, or up at the pole.
      const std::size_t ring = v / r.params.points;
      const Vec3 axis_point = ring < r.skeleton_m.size() ? r.skeleton_m[ring] : r.skeleton_m.back();
      const Vec3 out = r.surface.vertices_m[v] - axis_point;
      EXPECT_GT(r.normals[v].dot(out), 0.0) << "vertex " << v;
    }
    EXPECT_GT(r.normals.back().z(), 0.999);
  }
}

TEST(Designer, MyomaBodyIsTheRequestedSphereBeforePerturbation) {
  for (int figo : {0, 1, 2}) {
    for (double d_mm : {2.0, 20.0, 100.0}) {
      const PathologyParams p = with_defaults(myoma(figo, d_mm));
      const Pathology r = make(undistorted(p));
      auto profile = design_profile(p);
      ASSERT_TRUE(profile.has_value());
      const double radius = 0.5 * d_mm * 1e-3;
      EXPECT_NEAR(profile->sphere_radius_m, radius, 1e-15);
      // Every profile point after the sphere's start is on the sphere, to rounding.
      for (int k = 0; k <= 1000; ++k) {
        const double t = profile->sphere_start_t + (1 - profile->sphere_start_t) * k / 1000.0;
        const Vec2 c = profile->curve.evaluate(t);
        EXPECT_NEAR(std::hypot(c.x(), c.y() - profile->sphere_center_z_m), radius, 1e-12 * radius + 1e-15);
      }
      // Height: D (1 - f) for sessile types, stalk + D for FIGO 0; within 5 % and in fact exact.
      const double f = p.myoma.intramural_fraction;
      const double expected_h = figo == 0 ? *p.myoma.stalk_length_m + 2 * radius : 2 * radius * (1 - f);
      EXPECT_NEAR(r.height_m, expected_h, 1e-9 * expected_h);
      // Width: the sphere's diameter when its equator is above Σ (FIGO 0, 1); the fillet widens
      // the base by < 5 %.
      EXPECT_TRUE(figo == 2 || r.max_width_m >= 2 * radius * 0.999) << r.max_width_m;
      EXPECT_LE(r.max_width_m, 2 * radius * 1.05);
    }
  }
}

TEST(Designer, ProfileMaxRadiusMatchesDenseSampling) {
  for (const PathologyParams& p : variety()) {
    auto prof = design_profile(with_defaults(p));
    ASSERT_TRUE(prof.has_value());
    double max_rho = 0;
    for (int k = 0; k <= 20000; ++k) max_rho = std::max(max_rho, prof->curve.evaluate(k / 20000.0).x());
    EXPECT_NEAR(prof->max_rho_m, max_rho, 1e-6 * max_rho);
    EXPECT_NEAR(prof->curve.evaluate(1.0).x(), 0.0, 1e-15);  // the tip is on the axis
    EXPECT_NEAR(prof->curve.evaluate(1.0).y(), prof->height_m, 1e-15);
    // z rises monotonically along the profile: the surface never folds back (skeleton ordered).
    double z = -1;
    for (int k = 1; k <= 2000; ++k) {
      const double zk = prof->curve.evaluate(k / 2000.0).y();
      EXPECT_GT(zk, z);
      z = zk;
    }
  }
}

TEST(Designer, PolypSizesHonouredBeforePerturbation) {
  for (PolypBase base : {PolypBase::sessile, PolypBase::pedunculated})
    for (auto [l, w1, w2] : {std::array<double, 3>{12, 6, 6}, {1, 0.5, 0.5}, {60, 40, 20}, {25, 8, 12}}) {
      const Pathology r = make(undistorted(polyp(base, l, w1, w2)));
      EXPECT_NEAR(r.height_m, l * 1e-3, 1e-12);
      double wx = 0, wy = 0;
      for (const Vec3& v : r.surface.vertices_m) {
        wx = std::max(wx, 2 * std::abs(v.x()));
        wy = std::max(wy, 2 * std::abs(v.y()));
      }
      EXPECT_NEAR(wx, w1 * 1e-3, 0.05 * w1 * 1e-3);
      EXPECT_NEAR(wy, w2 * 1e-3, 0.05 * w2 * 1e-3);
      EXPECT_NEAR(r.nominal_max_width_m, std::max(w1, w2) * 1e-3, 1e-6 * std::max(w1, w2) * 1e-3);
    }
  // The stalk: straight at the requested width for its first part.
  PathologyParams p = polyp(PolypBase::pedunculated, 20, 8, 8);
  p.polyp.stalk_width_m = 2e-3;
  p.polyp.stalk_length_m = 6e-3;
  auto profile = design_profile(with_defaults(p));
  ASSERT_TRUE(profile.has_value());
  for (int k = 0; k <= 100; ++k) {
    const Vec2 c = profile->curve.evaluate(profile->stalk_end_t * k / 100.0);
    EXPECT_NEAR(c.x(), 1e-3, 1e-15);
  }
  EXPECT_GT(profile->curve.evaluate(profile->stalk_end_t).y(), 0.5 * 6e-3);
}

TEST(Designer, MyomaIsSphericalPolypElongated) {
  // Metrics: sphere-fit rms residual / radius over the vertices above the socket rings, and the
  // aspect ratio height / max width (Table 1: myoma spherical, polyp elongated).
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    for (int figo : {0, 1, 2}) {
      PathologyParams p = myoma(figo);
      p.seed = seed;
      const Pathology r = make(p);
      auto prof = design_profile(r.params);
      std::vector<Vec3> body;
      for (std::size_t v = 0; v + 1 < r.surface.vertex_count(); ++v)
        if (static_cast<double>(v / r.params.points) / r.params.rings > prof->sphere_start_t + 0.02)
          body.push_back(r.surface.vertices_m[v]);
      body.push_back(r.surface.vertices_m.back());
      EXPECT_LT(sphere_fit_residual(body), 0.03) << "figo " << figo << " seed " << seed;
    }
    for (PolypBase base : {PolypBase::sessile, PolypBase::pedunculated}) {
      PathologyParams p = polyp(base);
      p.seed = seed;
      const Pathology r = make(p);
      EXPECT_GT(r.height_m / r.max_width_m, 1.5);
      std::vector<Vec3> all(r.surface.vertices_m.begin(), r.surface.vertices_m.end());
      EXPECT_GT(sphere_fit_residual(all), 0.08);
    }
  }
}

TEST(Designer, SpringClassesAndStiffnessOrdering) {
  for (const PathologyParams& p : variety()) {
    const Pathology r = make(p);
    const physics::Model& m = r.model;
    const std::size_t rings = r.params.rings, points = r.params.points, nv = rings * points + 1;
    ASSERT_EQ(m.node_count(), nv + rings);
    for (std::size_t v = 0; v < nv; ++v) EXPECT_EQ(m.rest_position(v), r.surface.vertices_m[v]);
    for (std::size_t s = 0; s < rings; ++s) EXPECT_EQ(m.rest_position(nv + s), r.skeleton_m[s]);
    EXPECT_EQ(m.count_springs(SpringKind::surface), rings * points + (rings - 1) * points + points);
    EXPECT_EQ(m.count_springs(SpringKind::surface_skeleton), nv);
    EXPECT_EQ(m.count_springs(SpringKind::skeleton), rings - 1);
    EXPECT_EQ(m.count_springs(SpringKind::surface_shear), 2 * (rings - 1) * points);
    double k[4] = {0, 0, 0, 0};
    for (std::size_t s = 0; s < m.spring_count(); ++s) {
      const auto kind = static_cast<std::size_t>(m.spring_kind[s]);
      ASSERT_LT(kind, 4u);
      if (k[kind] == 0) k[kind] = m.spring_k_n_per_m[s];
      EXPECT_EQ(m.spring_k_n_per_m[s], k[kind]);  // one stiffness per class
      const Vec3 d = m.rest_position(m.spring_a[s]) - m.rest_position(m.spring_b[s]);
      EXPECT_NEAR(m.spring_rest_m[s], d.norm(), 1e-15);  // at rest in the designed shape
      EXPECT_GT(m.spring_rest_m[s], 0.0);
      // Classes connect what they say.
      const bool a_surface = m.spring_a[s] < nv, b_surface = m.spring_b[s] < nv;
      const SpringKind sk = m.spring_kind[s];
      EXPECT_TRUE(sk != SpringKind::skeleton || (!a_surface && !b_surface));
      EXPECT_TRUE(sk != SpringKind::surface_skeleton || (a_surface && !b_surface));
      EXPECT_TRUE((sk != SpringKind::surface && sk != SpringKind::surface_shear) || (a_surface && b_surface));
    }
    EXPECT_LT(k[0], k[1]);
    EXPECT_LT(k[1], k[2]);
    // The model passes the physics module's own checks when rebuilt through ModelBuilder.
    physics::ModelBuilder builder;
    for (std::size_t n = 0; n < m.node_count(); ++n) {
      const double inv = m.inv_mass_per_kg[n];
      const auto id = builder.add_node(m.rest_position(n), inv > 0 ? 1.0 / inv : 1.0, m.node_material[n]);
      if (inv == 0) builder.fix_node(id);
    }
    for (std::size_t s = 0; s < m.spring_count(); ++s)
      builder.add_spring({m.spring_a[s], m.spring_b[s], m.spring_rest_m[s], m.spring_k_n_per_m[s],
                          m.spring_c_n_s_per_m[s], m.spring_kind[s], m.spring_material[s]});
    auto rebuilt = builder.build();
    ASSERT_TRUE(rebuilt.has_value()) << rebuilt.error().message;
    // Total mass = density x volume.
    double mass = 0;
    for (double inv : m.inv_mass_per_kg)
      if (inv > 0) mass += 1.0 / inv;
    const double node_mass =
        mass / static_cast<double>(std::count_if(m.inv_mass_per_kg.begin(), m.inv_mass_per_kg.end(),
                                                 [](double inv) { return inv > 0; }));
    EXPECT_NEAR(node_mass * static_cast<double>(m.node_count()),
                physics::preset(m.node_material[0]).density_kg_m3 * enclosed_volume_m3(capped_surface(r)),
                1e-9 * node_mass * static_cast<double>(m.node_count()));
    for (auto v : r.rim) EXPECT_EQ(m.inv_mass_per_kg[v], 0.0);  // held by the wall
    EXPECT_GT(m.inv_mass_per_kg[nv - 1], 0.0);
  }
  // Myoma stiffer than polyp for springs of the same length scale (Table 1).
  const Pathology my = make(undistorted(myoma(1, 12.0)));
  const Pathology po = make(undistorted(polyp(PolypBase::sessile, 12, 12, 12)));
  auto surface_k_per_m = [](const Pathology& r) {
    double mean_rest = 0, k = 0;
    std::size_t n = 0;
    for (std::size_t s = 0; s < r.model.spring_count(); ++s)
      if (r.model.spring_kind[s] == SpringKind::surface) {
        mean_rest += r.model.spring_rest_m[s];
        k = r.model.spring_k_n_per_m[s];
        ++n;
      }
    return k / (mean_rest / static_cast<double>(n));  // = E for the lattice mapping k = E h
  };
  EXPECT_NEAR(surface_k_per_m(my), physics::preset(Material::myoma).youngs_modulus_pa, 1.0);
  EXPECT_NEAR(surface_k_per_m(po), physics::preset(Material::polyp).youngs_modulus_pa, 1.0);
  EXPECT_GT(surface_k_per_m(my), 5 * surface_k_per_m(po));
  for (Material t : my.surface.tissue) EXPECT_EQ(t, Material::myoma);
  for (Material t : po.surface.tissue) EXPECT_EQ(t, Material::polyp);
}

TEST(Designer, PerturbationBoundedCentredAndSmallAtThePeduncle) {
  for (PathologyParams p : {myoma(1), myoma(0), polyp(PolypBase::sessile), polyp(PolypBase::pedunculated)}) {
    p.octaves = std::vector<PerturbationOctave>{{0.15, 0.1}, {0.05, 0.03}};
    double sum_rel = 0;
    std::size_t n = 0;
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      p.seed = seed;
      const Pathology r = make(p);
      const Pathology flat = make(undistorted(p));
      for (std::size_t v = 0; v < r.surface.vertex_count(); ++v) {
        const double bound = 0.2 * r.local_radius_m[v];
        EXPECT_LE(std::abs(r.displacement_m[v]), bound + 1e-15);
        // Applied along the undistorted normal.
        const Vec3 moved = r.surface.vertices_m[v] - flat.surface.vertices_m[v];
        EXPECT_NEAR(moved.norm(), std::abs(r.displacement_m[v]), 1e-12);
        EXPECT_NEAR(std::abs(moved.dot(flat.normals[v])), moved.norm(), 1e-12);
        if (r.local_radius_m[v] > 0) {
          sum_rel += r.displacement_m[v] / r.local_radius_m[v];
          ++n;
        }
      }
      for (auto v : r.rim) EXPECT_EQ(r.displacement_m[v], 0.0);  // rim stays on Σ
      if (p.type == PathologyType::polyp && p.polyp.base == PolypBase::pedunculated) {
        auto prof = design_profile(r.params);
        double stalk = 0, body = 0;
        for (std::size_t v = 0; v + 1 < r.surface.vertex_count(); ++v) {
          const double t = static_cast<double>(v / r.params.points) / r.params.rings;
          (t < prof->stalk_end_t ? stalk : body) =
              std::max(t < prof->stalk_end_t ? stalk : body, std::abs(r.displacement_m[v]));
        }
        EXPECT_LT(stalk, 0.5 * body);
        EXPECT_LE(stalk, 0.2 * prof->stalk_rho_m * 1.0000001);
      }
    }
    EXPECT_NEAR(sum_rel / static_cast<double>(n), 0.0, 0.01);
  }
}

TEST(Designer, NoSelfIntersectionsAcrossManySeeds) {
  std::vector<PathologyParams> cases = variety();
  PathologyParams rough = polyp(PolypBase::pedunculated, 30, 10, 6);
  rough.octaves = std::vector<PerturbationOctave>{{0.2, 0.05}, {0.05, 0.01}};
  cases.push_back(rough);
  PathologyParams rough_myoma = myoma(0);
  rough_myoma.octaves = std::vector<PerturbationOctave>{{0.25, 0.04}};
  cases.push_back(rough_myoma);
  for (std::size_t c = 0; c < cases.size(); ++c)
    for (std::uint64_t seed = 1; seed <= 12; ++seed) {
      PathologyParams p = cases[c];
      p.seed = seed * 7919 + c;
      const Pathology r = make(p);
      const IntersectionReport hits = self_intersections(capped_surface(r));
      EXPECT_FALSE(hits.any()) << "case " << c << " seed " << p.seed << ": " << hits.pair_count << " pairs";
    }
}

TEST(Designer, DeterministicSameSeedSameBitsOtherSeedOtherShape) {
  for (const PathologyParams& base : {myoma(1), polyp(PolypBase::pedunculated)}) {
    PathologyParams p = base;
    p.seed = 42;
    const Pathology a = make(p), b = make(p);
    ASSERT_EQ(a.surface.vertex_count(), b.surface.vertex_count());
    for (std::size_t v = 0; v < a.surface.vertex_count(); ++v)
      for (int c = 0; c < 3; ++c) EXPECT_EQ(a.surface.vertices_m[v][c], b.surface.vertices_m[v][c]);
    EXPECT_EQ(a.model.spring_k_n_per_m, b.model.spring_k_n_per_m);
    EXPECT_EQ(a.model.rest_position_m, b.model.rest_position_m);
    p.seed = 43;
    const Pathology c = make(p);
    double max_diff = 0;
    for (std::size_t v = 0; v < a.surface.vertex_count(); ++v)
      max_diff = std::max(max_diff, (a.surface.vertices_m[v] - c.surface.vertices_m[v]).norm());
    EXPECT_GT(max_diff, 0.01 * a.max_width_m);
  }
}

TEST(Designer, SplitTipMakesTwoLobes) {
  PathologyParams p = undistorted(polyp(PolypBase::sessile, 20, 8, 8));
  p.polyp.split_tip = 0.2;
  const Pathology r = make(p);
  // The pole sinks by the cleft depth; the highest points are off the axis (the two lobes).
  EXPECT_NEAR(r.surface.vertices_m.back().z(), 0.8 * 20e-3, 1e-9);
  EXPECT_FALSE(self_intersections(capped_surface(r)).any());
  EXPECT_GT(r.height_m, r.surface.vertices_m.back().z() + 1e-3);
}

TEST(Designer, CappedVolumeMatchesTheSolidOfRevolution) {
  // Pappus: V = pi * aspect * integral rho^2 dz along the profile, versus the mesh's divergence volume.
  for (const PathologyParams& p0 :
       {myoma(0), myoma(1), myoma(2), polyp(PolypBase::sessile, 20, 8, 12), polyp(PolypBase::pedunculated)}) {
    PathologyParams p = undistorted(p0);
    p.rings = 256;
    p.points = 256;
    const Pathology r = make(p);
    auto prof = design_profile(r.params);
    double v = 0;
    const int n = 20000;
    for (int k = 0; k < n; ++k) {
      const Vec2 a = prof->curve.evaluate(static_cast<double>(k) / n), b = prof->curve.evaluate((k + 1.0) / n);
      v += kPi * prof->aspect_y * 0.5 * (a.x() * a.x() + b.x() * b.x()) * (b.y() - a.y());
    }
    EXPECT_NEAR(enclosed_volume_m3(capped_surface(r)), v, 2e-3 * v);
  }
  // A hemisphere-like FIGO with fraction 0.5 (no fillet volume aside): (2/3) pi R^3 within 1 %.
  PathologyParams h = undistorted(myoma(-1));
  h.myoma.intramural_fraction = 0.5;
  h.rings = 200;
  h.points = 200;
  const Pathology r = make(h);
  const double radius = 0.01;
  EXPECT_NEAR(enclosed_volume_m3(capped_surface(r)), 2.0 / 3.0 * kPi * std::pow(radius, 3),
              0.01 * 2.0 / 3.0 * kPi * std::pow(radius, 3));
}

// Every validation rule: the message names the flag, the value and the range.
void expect_invalid(const PathologyParams& p, const std::string& flag, const std::string& also = {}) {
  const Status s = validate(with_defaults(p));
  ASSERT_FALSE(s.has_value()) << flag;
  EXPECT_EQ(s.error().message.rfind(flag, 0), 0u) << s.error().message;
  EXPECT_TRUE(also.empty() || s.error().message.find(also) != std::string::npos) << s.error().message;
  EXPECT_EQ(s.error().message.find('\n'), std::string::npos);
  EXPECT_FALSE(generate(p).has_value());
}

TEST(Designer, ValidationNamesFlagValueAndRange) {
  for (const PathologyParams& p : variety()) EXPECT_TRUE(validate(with_defaults(p)).has_value());
  PathologyParams m = myoma(1);
  for (double d : {0.0, -5.0, 1.9, 100.1, kNaN, kInf}) {
    m.myoma.diameter_m = d * 1e-3;
    expect_invalid(m, "--diameter-mm", std::isfinite(d) ? "[2, 100] mm" : "finite");
  }
  m = myoma(3);
  expect_invalid(m, "--figo", "{0, 1, 2}");
  m = myoma(-1);
  for (double f : {-0.1, 0.95, 1.0, kNaN}) {
    m.myoma.intramural_fraction = f;
    expect_invalid(m, "--intramural-fraction");
  }
  m = myoma(0, 20);
  m.myoma.stalk_width_m = 25e-3;  // wider than the body
  expect_invalid(m, "--stalk-width-mm 25", "[0.5, 20) mm");
  m.myoma.stalk_width_m = 0.0;
  expect_invalid(m, "--stalk-width-mm 0");
  m.myoma.stalk_width_m = -1e-3;
  expect_invalid(m, "--stalk-width-mm -1");
  m.myoma.stalk_width_m = 5e-3;
  m.myoma.stalk_length_m = 21e-3;
  expect_invalid(m, "--stalk-length-mm 21", "[0.5, 20] mm");
  m = myoma(1);
  m.myoma.stalk_width_m = 5e-3;
  expect_invalid(m, "--stalk-width-mm", "--figo 0");

  PathologyParams q = polyp(PolypBase::sessile);
  for (double l : {0.0, -1.0, 0.5, 61.0, kNaN}) {
    q.polyp.length_m = l * 1e-3;
    expect_invalid(q, "--length-mm");
  }
  q = polyp(PolypBase::sessile, 12, 13, 6);  // wider than long: not a polyp (Table 1)
  expect_invalid(q, "--width-mm 13", "[0.5, 12] mm");
  q = polyp(PolypBase::sessile, 12, 6, 0);
  expect_invalid(q, "--width-mm 0");
  q = polyp(PolypBase::pedunculated, 12, 6, 6);
  q.polyp.stalk_width_m = 7e-3;  // wider than the body
  expect_invalid(q, "--stalk-width-mm 7", "[0.2, 6) mm");
  q.polyp.stalk_width_m = 2e-3;
  q.polyp.stalk_length_m = 13e-3;  // longer than the polyp
  expect_invalid(q, "--stalk-length-mm 13", "[0.2, 9.6] mm");
  q.polyp.stalk_length_m = 0.0;
  expect_invalid(q, "--stalk-length-mm 0");
  q.polyp.stalk_length_m = kNaN;
  expect_invalid(q, "--stalk-length-mm nan", "finite");
  q = polyp(PolypBase::sessile);
  q.polyp.stalk_length_m = 2e-3;
  expect_invalid(q, "--stalk-length-mm", "pedunculated");
  q.polyp.stalk_length_m.reset();
  q.polyp.split_tip = 0.31;
  expect_invalid(q, "--split-tip 0.31", "[0, 0.3]");

  PathologyParams o = myoma(1);
  o.octaves = std::vector<PerturbationOctave>{{0.3, 0.1}};
  expect_invalid(o, "--octaves", "[0, 0.25]");
  o.octaves = std::vector<PerturbationOctave>{{0.1, 0.0}};
  expect_invalid(o, "--octaves", "[0.01, 0.5]");
  o.octaves = std::vector<PerturbationOctave>{{0.2, 0.1}, {0.1, 0.05}};
  expect_invalid(o, "--octaves", "sum");
  o.octaves = std::vector<PerturbationOctave>{{kNaN, 0.1}};
  expect_invalid(o, "--octaves");
  o = myoma(1);
  o.rings = 3;
  expect_invalid(o, "--resolution 3x32", "[4, 512]");
  o.rings = 48;
  o.points = 7;
  expect_invalid(o, "--resolution 48x7", "[8, 512]");
  o.points = 513;
  expect_invalid(o, "--resolution 48x513");
}

}  // namespace
}  // namespace hysim::pathology

namespace hysim::pathology {
namespace {

TEST(Designer, FigoTypeIsClinicalAlsoWhenTheFractionDecides) {
  MyomaParams m;
  for (int figo : {0, 1, 2}) {
    m.figo = figo;
    EXPECT_EQ(figo_type(m), figo);
  }
  // figo -1 is the designer's "use the fraction"; a reader is told the FIGO type it stands for.
  m.figo = -1;
  for (const auto& [fraction, figo] :
       {std::pair{0.0, 1}, std::pair{0.3, 1}, std::pair{0.4999, 1}, std::pair{0.5, 2}, std::pair{0.9, 2}}) {
    m.intramural_fraction = fraction;
    EXPECT_EQ(figo_type(m), figo) << fraction;
  }
}

}  // namespace
}  // namespace hysim::pathology
