// Tool contact and the force at the device: the proxy stays on the surface, the coupling obeys the
// passivity bound and the force limit, a myoma feels markedly stiffer than a polyp.
#include <gtest/gtest.h>

#include <cmath>

#include "physics/contact.hpp"
#include "physics/lattice.hpp"
#include "physics/material.hpp"
#include "physics/probe.hpp"
#include "physics/step.hpp"

namespace hysim::physics {
namespace {

Model block(Material material, int nx, int nz, SolverOptions o) {
  BlockSpec spec;
  spec.nx = spec.ny = nx;
  spec.nz = nz;
  spec.material = material;
  auto model = make_block(spec).build(o);
  EXPECT_TRUE(model) << model.error().message;
  return std::move(*model);
}

ProbeSpec centre_probe(int nx, int nz) {
  ProbeSpec p;
  const double h = BlockSpec{}.spacing_m;
  p.surface_point_m = Vec3(h * (nx - 1) / 2.0, h * (nx - 1) / 2.0, h * (nz - 1));
  p.outward = Vec3::UnitZ();
  return p;
}

TEST(Coupling, PassivityBoundAndPlannedStiffnessLimitK) {
  HapticParams h;
  h.coupling_stiffness_n_per_m = 5000.0;
  h.device_damping_n_s_per_m = 0.5;
  h.coupling_damping_n_s_per_m = 0.1;
  h.passivity_margin = 0.9;
  EXPECT_NEAR(coupling_stiffness_limit(h, 1e-3, 1e9), 0.9 * 2.0 * (0.5 - 0.1) / 1e-3, 1e-9);  // K < 2 (b - B) / T
  EXPECT_NEAR(coupling_stiffness_limit(h, 0.5e-3, 1e9), 0.9 * 2.0 * 0.4 / 0.5e-3, 1e-9);
  EXPECT_DOUBLE_EQ(coupling_stiffness_limit(h, 1e-3, 300.0), 300.0);  // what the model was planned for
  h.coupling_stiffness_n_per_m = 100.0;
  EXPECT_DOUBLE_EQ(coupling_stiffness_limit(h, 1e-3, 1e9), 100.0);
  h.device_damping_n_s_per_m = 0.0;
  EXPECT_DOUBLE_EQ(coupling_stiffness_limit(h, 1e-3, 1e9), 0.0);  // no damping, no stiffness
}

TEST(Coupling, ProxyStaysOnTheSurfaceAndForceIsClamped) {
  const int nx = 9, nz = 4;
  const Model model = block(Material::myoma, nx, nz, default_scene_options());
  const ProbeSpec p = centre_probe(nx, nz);
  State s = make_state(model);
  s.tool.active = true;
  s.tool.shape_count = 1;
  s.tool.shapes[0] = {.a_m = Vec3::Zero(), .b_m = Vec3::Zero(), .radius_m = 1.5e-3};
  s.haptic.max_force_n = 0.5;
  s.tool.device_position_m = p.surface_point_m + Vec3(0, 0, 3e-3);
  step(model, s);
  EXPECT_FALSE(s.in_contact);
  EXPECT_TRUE(s.device_force_n.isZero());
  // One tick after the device jumps 2 mm into the tissue: the proxy is held on the (still undeformed)
  // surface, one radius above it, and the force points out of the tissue.
  s.tool.device_position_m = p.surface_point_m + Vec3(0, 0, 1.5e-3 - 2e-3);
  step(model, s);
  EXPECT_TRUE(s.in_contact);
  EXPECT_NEAR(s.proxy_position_m.z(), p.surface_point_m.z() + 1.5e-3, 1e-5);
  EXPECT_NEAR(s.proxy_position_m.x(), p.surface_point_m.x(), 1e-6);
  EXPECT_NEAR(s.device_force_n.norm(), 0.5, 1e-9);  // K * 2 mm = 1.2 N, clamped to max force
  EXPECT_GT(s.device_force_n.z(), 0.49);
  EXPECT_NEAR((s.tissue_force_n + s.device_force_n).norm(), 0.0, 1e-12);
  // Deep push: the proxy never crosses the surface.
  for (int t = 0; t < 300; ++t) {
    s.tool.device_position_m.z() -= 2e-5;
    step(model, s);
    ASSERT_GT(s.proxy_position_m.z(), s.tool.device_position_m.z());
  }
  double lowest_top = 1.0;
  for (std::size_t i = 0; i < model.node_count(); ++i)
    if (std::abs(model.rest_position(i).z() - p.surface_point_m.z()) < 1e-9)
      lowest_top = std::min(lowest_top, s.position(i).z());
  EXPECT_GT(s.proxy_position_m.z() - lowest_top, 1.5e-3 * 0.9);  // still a radius outside the tissue
}

TEST(Coupling, CapsuleShaftTouchesAsWellAsTheTip) {
  const int nx = 9, nz = 3;
  const Model model = block(Material::polyp, nx, nz, default_scene_options());
  const ProbeSpec p = centre_probe(nx, nz);
  State s = make_state(model);
  s.tool.active = true;
  s.tool.shape_count = 1;  // a horizontal shaft lying on the surface, no tip sphere
  s.tool.shapes[0] = {.a_m = Vec3(-3e-3, 0, 0), .b_m = Vec3(3e-3, 0, 0), .radius_m = 0.8e-3};
  s.tool.device_position_m = p.surface_point_m + Vec3(0.3e-3, 0.2e-3, 0.8e-3 - 0.5e-3);
  step(model, s);
  EXPECT_TRUE(s.in_contact);
  EXPECT_GT(s.tool_contact_count, 4u);  // the shaft lies across several triangles
  EXPECT_NEAR(s.proxy_position_m.z(), p.surface_point_m.z() + 0.8e-3, 1e-5);
}

TEST(Probe, MyomaFeelsMarkedlyStifferThanPolyp) {
  const int nx = 13, nz = 6;
  const double displacements[] = {0.5e-3, 1.0e-3, 1.5e-3};
  const ProbeSpec p = centre_probe(nx, nz);
  const auto myoma = probe_curve(block(Material::myoma, nx, nz, default_scene_options()), p, displacements);
  const auto polyp = probe_curve(block(Material::polyp, nx, nz, default_scene_options()), p, displacements);
  for (std::size_t i = 0; i < myoma.size(); ++i) {
    const double ratio = myoma[i].device_force_n / polyp[i].device_force_n;
    EXPECT_GE(ratio, 2.5) << "at " << displacements[i] << " m";  // docs/physics.md: about 2.7 at K = 600 N/m
    // Tissue alone: the lattice is linear in E, so at comparable deflection its stiffness ratio is
    // E_myoma / E_polyp = 9.4; read it through the series coupling F = d / (1/K + 1/k_t).
    const double k_myoma = myoma[i].device_force_n / myoma[i].tissue_deflection_m;
    const double k_polyp = polyp[i].device_force_n / polyp[i].tissue_deflection_m;
    EXPECT_NEAR(k_myoma / k_polyp,
                preset(Material::myoma).youngs_modulus_pa / preset(Material::polyp).youngs_modulus_pa, 0.25 * 9.4)
        << "at " << displacements[i] << " m";
    EXPECT_NEAR(myoma[i].device_force_n, 600.0 * (myoma[i].displacement_m - myoma[i].tissue_deflection_m), 2e-3);
  }
  EXPECT_LT(myoma[0].device_force_n, myoma[1].device_force_n);  // monotone curves
  EXPECT_LT(polyp[1].device_force_n, polyp[2].device_force_n);
}

TEST(Probe, MassScalingLeavesTheForceDisplacementCurveUnchanged) {
  const int nx = 7, nz = 5;  // thick enough that the lattice does not buckle under the tool
  const double displacements[] = {0.4e-3, 0.8e-3};
  ProbeSpec p = centre_probe(nx, nz);
  p.settle_ticks = 600;
  SolverOptions scaled = default_scene_options();
  SolverOptions uniform = scaled;
  uniform.mass_scaling = false;
  const Model a = block(Material::polyp, nx, nz, scaled);
  const Model b = block(Material::polyp, nx, nz, uniform);
  ASSERT_GT(a.regions[static_cast<std::size_t>(Material::polyp)].max_mass_factor, 3.0);
  ASSERT_GT(b.substeps_per_tick, 3);
  const auto fa = probe_curve(a, p, displacements);
  const auto fb = probe_curve(b, p, displacements);
  for (std::size_t i = 0; i < fa.size(); ++i) EXPECT_NEAR(fa[i].device_force_n / fb[i].device_force_n, 1.0, 0.01);
}

}  // namespace
}  // namespace hysim::physics

namespace hysim::physics {
namespace {

TEST(Coupling, ASmallPatchGetsAtMostItsPlannedShareOfK) {
  // A 9x9 surface patch: a sphere pressing its centre spreads over many nodes (full K); a sphere
  // on a corner node of a coarse patch loads essentially one node, so K drops to share / w_max.
  const int nx = 9, nz = 4;
  SolverOptions o = default_scene_options();
  o.coupling_stiffness_n_per_m = 600.0;
  o.coupling_node_share = 0.25;
  const Model model = block(Material::myoma, nx, nz, o);
  const ProbeSpec p = centre_probe(nx, nz);
  State s = make_state(model);
  s.haptic.coupling_stiffness_n_per_m = 600.0;
  s.haptic.device_damping_n_s_per_m = 5.0;  // passivity allows far more than 600 N/m
  s.tool.active = true;
  s.tool.shape_count = 1;
  // Large sphere over the centre: many nodes share the force, K is the requested one.
  s.tool.shapes[0] = {.a_m = Vec3::Zero(), .b_m = Vec3::Zero(), .radius_m = 3e-3};
  s.tool.device_position_m = p.surface_point_m + Vec3(0, 0, 3e-3 - 0.5e-3);
  step(model, s);
  ASSERT_TRUE(s.in_contact);
  EXPECT_DOUBLE_EQ(s.coupling_stiffness_used_n_per_m, 600.0);
  // A tiny sphere right above one node: that node takes nearly all the weight.
  State t = make_state(model);
  t.haptic = s.haptic;
  t.tool = s.tool;
  t.tool.shapes[0].radius_m = 0.1e-3;
  const double h = BlockSpec{}.spacing_m;
  const Vec3 node_top(0.0 + 4 * h, 4 * h, h * (nz - 1));
  t.tool.device_position_m = node_top + Vec3(0, 0, 0.1e-3 - 0.05e-3);
  step(model, t);
  ASSERT_TRUE(t.in_contact);
  EXPECT_LT(t.coupling_stiffness_used_n_per_m, 600.0 * 0.25 / 0.5);  // the node holds > half the weight
  EXPECT_GE(t.coupling_stiffness_used_n_per_m, 600.0 * 0.25 - 1e-9);
  // The scratch weights are clean for the next tick.
  for (const float w : t.scratch.node_weight) ASSERT_EQ(w, 0.0f);
}

}  // namespace
}  // namespace hysim::physics

namespace hysim::physics {
namespace {

// Two fixed plates 3 mm apart, their tissue outside the gap (fluid between them).
Model gap_model(double gap_m) {
  ModelBuilder b;
  const int n = 9;
  const double h = 1.5e-3, half = 0.5 * (n - 1) * h;
  for (int plate = 0; plate < 2; ++plate) {
    const std::uint32_t first = static_cast<std::uint32_t>(b.node_count());
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const std::uint32_t v = b.add_node(Vec3(i * h - half, j * h - half, plate * gap_m), 1e-6, Material::polyp);
        b.fix_node(v);
      }
    const auto id = [&](int i, int j) { return first + static_cast<std::uint32_t>(j * n + i); };
    for (int j = 0; j + 1 < n; ++j)
      for (int i = 0; i + 1 < n; ++i) {
        // Normal from the fluid (the gap) into the tissue: -z for the lower plate, +z for the upper.
        const std::uint32_t a = id(i, j), bb = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
        if (plate == 0) {
          b.add_triangle({.a = a, .b = c, .c = bb});
          b.add_triangle({.a = a, .b = d, .c = c});
        } else {
          b.add_triangle({.a = a, .b = bb, .c = c});
          b.add_triangle({.a = a, .b = c, .c = d});
        }
      }
  }
  auto model = b.build(default_scene_options());
  EXPECT_TRUE(model) << model.error().message;
  return std::move(*model);
}

TEST(Coupling, AToolWedgedInAGapNarrowerThanItselfKeepsItsProxyInsteadOfJumping) {
  // A 4 mm ball between plates 3 mm apart fits nowhere: the god-object pushes it back and forth
  // for every sweep. The proxy must stay put (force changing only as the device moves, by at most
  // K per metre of device motion) rather than jump to wherever the last sweep left it.
  const Model model = gap_model(3.0e-3);
  State s = make_state(model);
  s.haptic.max_force_n = 100.0;  // unclamped, to see every jump
  s.tool.active = true;
  s.tool.shape_count = 1;
  s.tool.shapes[0] = {.a_m = Vec3::Zero(), .b_m = Vec3::Zero(), .radius_m = 2.0e-3};
  // Enter from the side at mid-gap, then slide across and up and down a little.
  s.tool.device_position_m = Vec3(-20e-3, 0.0, 1.5e-3);
  step(model, s);
  ASSERT_FALSE(s.in_contact);
  Vec3 last_force = s.device_force_n;
  Vec3 last_device = s.tool.device_position_m;
  double largest_jump = 0.0;
  const double k = s.coupling_stiffness_used_n_per_m > 0.0 ? s.coupling_stiffness_used_n_per_m : 600.0;
  for (int t = 1; t <= 400; ++t) {
    const double u = t / 400.0;
    s.tool.device_position_m = Vec3(-20e-3 + 24e-3 * u, 1e-3 * std::sin(7.0 * u), 1.5e-3 + 0.4e-3 * std::sin(13.0 * u));
    step(model, s);
    ASSERT_TRUE(s.device_force_n.allFinite());
    const double moved = (s.tool.device_position_m - last_device).norm();
    if (t > 1) largest_jump = std::max(largest_jump, (s.device_force_n - last_force).norm() - 1.01 * k * moved);
    last_force = s.device_force_n;
    last_device = s.tool.device_position_m;
  }
  EXPECT_GT(s.proxy_unsettled, 0u);  // the tool was wedged on some ticks
  EXPECT_TRUE(s.in_contact);
  EXPECT_LE(largest_jump, 0.05);  // [N] nothing beyond the device's own motion and sliding on the plates' edges
  EXPECT_GT(s.device_force_n.norm(), 0.5);  // and the tool is held back (pushes the tissue apart)
}

TEST(Coupling, AToolThatFitsTheGapSettlesWithoutFallback) {
  const Model model = gap_model(6.0e-3);
  State s = make_state(model);
  s.tool.active = true;
  s.tool.shape_count = 1;
  s.tool.shapes[0] = {.a_m = Vec3::Zero(), .b_m = Vec3::Zero(), .radius_m = 2.0e-3};
  for (int t = 0; t <= 200; ++t) {
    s.tool.device_position_m = Vec3(-20e-3 + 24e-3 * t / 200.0, 0.0, 1.0e-3);  // 1 mm into the lower plate
    step(model, s);
  }
  EXPECT_EQ(s.proxy_unsettled, 0u);
  EXPECT_TRUE(s.in_contact);
  EXPECT_NEAR(s.proxy_position_m.z(), 2.0e-3, 1e-6);
}

}  // namespace
}  // namespace hysim::physics
