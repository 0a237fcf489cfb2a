// The cut volume against analytic answers: a box and a sphere fill the cells their volume says, a
// straight loop pass removes the swept half-cylinder (within the grid's resolution), a second pass
// over the same path removes nothing, the target selects the tissue, a cut through a whole layer
// severs what is above, and the serosa distance is the wall's.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "physics/cut_volume.hpp"

namespace hysim::physics {
namespace {

struct Mesh {
  std::vector<Vec3> v;
  std::vector<std::array<std::uint32_t, 3>> t;
};

Mesh box(const Vec3& lo, const Vec3& hi) {
  Mesh m;
  for (int c = 0; c < 8; ++c) m.v.emplace_back(c & 1 ? hi.x() : lo.x(), c & 2 ? hi.y() : lo.y(), c & 4 ? hi.z() : lo.z());
  const std::uint32_t q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : q) {
    m.t.push_back({f[0], f[1], f[2]});
    m.t.push_back({f[0], f[2], f[3]});
  }
  return m;
}

Mesh sphere(double r, int rings, int segments) {
  Mesh m;
  m.v.emplace_back(0, 0, -r);
  for (int i = 1; i < rings; ++i) {
    const double th = std::numbers::pi * i / rings;
    for (int j = 0; j < segments; ++j) {
      const double ph = 2 * std::numbers::pi * j / segments;
      m.v.emplace_back(r * std::sin(th) * std::cos(ph), r * std::sin(th) * std::sin(ph), -r * std::cos(th));
    }
  }
  m.v.emplace_back(0, 0, r);
  const auto at = [&](int ring, int j) { return static_cast<std::uint32_t>(1 + (ring - 1) * segments + (j % segments)); };
  for (int j = 0; j < segments; ++j) m.t.push_back({0, at(1, j + 1), at(1, j)});
  for (int i = 1; i + 1 < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      m.t.push_back({at(i, j), at(i, j + 1), at(i + 1, j + 1)});
      m.t.push_back({at(i, j), at(i + 1, j + 1), at(i + 1, j)});
    }
  const auto top = static_cast<std::uint32_t>(m.v.size() - 1);
  for (int j = 0; j < segments; ++j) m.t.push_back({top, at(rings - 1, j), at(rings - 1, j + 1)});
  return m;
}

CutGrid grid_over(const Mesh& m, double half_m, double cell_m, const CutClassifier& classify) {
  CutGridSpec spec;
  spec.min_local_m = Vec3::Constant(-half_m);
  spec.max_local_m = Vec3::Constant(half_m);
  spec.cell_m = cell_m;
  auto g = build_cut_grid(spec, m.v, m.t, classify);
  EXPECT_TRUE(g.has_value()) << (g ? "" : g.error().message);
  return std::move(*g);
}

const CutClassifier kAllPathology = [](const Vec3&) { return CutTissue::pathology; };

LoopPose loop_at(const Vec3& c, const Vec3& normal, const Vec3& down, double r) {
  LoopPose p;
  p.centre_m = c;
  p.normal = normal;
  p.down = down;
  p.radius_m = r;
  return p;
}

// A pass drawn over many ticks, each moving the loop by at most 0.1 mm (as a hand does at 1 kHz).
CutSweep pass(CutGrid& g, const LoopPose& a, const LoopPose& b, CutTarget target) {
  CutSweep total;
  const int ticks = std::max(1, static_cast<int>(std::ceil((b.centre_m - a.centre_m).norm() / 0.1e-3)));
  LoopPose from = a;
  for (int i = 1; i <= ticks; ++i) {
    LoopPose to = a;
    to.centre_m = a.centre_m + (b.centre_m - a.centre_m) * (static_cast<double>(i) / ticks);
    const CutSweep s = sweep_loop(g, from, to, target);
    total.pathology += s.pathology;
    total.wall += s.wall;
    total.min_serosa_distance_m = std::min(total.min_serosa_distance_m, s.min_serosa_distance_m);
    if (s.total() > 0) total.hi = {std::max(total.hi[0], s.hi[0]), std::max(total.hi[1], s.hi[1]), std::max(total.hi[2], s.hi[2])};
    from = to;
  }
  return total;
}

TEST(CutVolume, ABoxFillsExactlyTheCellsInsideIt) {
  const CutGrid g = grid_over(box(Vec3::Constant(-5e-3), Vec3::Constant(5e-3)), 6e-3, 0.5e-3, kAllPathology);
  EXPECT_EQ(g.nx, 24);
  EXPECT_EQ(g.pathology_cells, 20u * 20u * 20u);
  for (int k = 0; k < g.nz; ++k) EXPECT_EQ(g.layer_pathology[k], (k >= 2 && k < 22) ? 400u : 0u) << k;
}

TEST(CutVolume, ASphereFillsItsVolumeWithinTheResolution) {
  const double r = 5e-3, h = 0.25e-3;
  const CutGrid g = grid_over(sphere(r, 64, 128), 6e-3, h, kAllPathology);
  const double volume = g.pathology_cells * g.cell_volume_m3();
  const double exact = 4.0 / 3.0 * std::numbers::pi * r * r * r;
  // Cell-centre sampling errs by at most half a cell over the surface; it averages far below that.
  EXPECT_NEAR(volume, exact, 4 * std::numbers::pi * r * r * h / 2) << volume / exact;
  EXPECT_NEAR(volume / exact, 1.0, 0.01);
}

TEST(CutVolume, AStraightPassThroughABlockRemovesTheSweptHalfCylinder) {
  const double h = 0.1e-3, r = 2.2e-3, length = 10e-3;
  CutGrid g = grid_over(box(Vec3::Constant(-5e-3), Vec3::Constant(5e-3)), 6e-3, h, kAllPathology);
  // Along x through the whole block, the wire arc below its centre (down = -z).
  const Vec3 n = Vec3::UnitX(), down = -Vec3::UnitZ();
  const LoopPose a = loop_at(Vec3(-5.9e-3, 0.3e-3, 1.1e-3), n, down, r);
  const LoopPose b = loop_at(Vec3(5.9e-3, 0.3e-3, 1.1e-3), n, down, r);
  const CutSweep cut = pass(g, a, b, CutTarget::all);
  const double removed = cut.pathology * g.cell_volume_m3();
  const double exact = std::numbers::pi * r * r / 2 * length;
  const double bound = (std::numbers::pi * r + 2 * r) * length * h / 2;  // half a cell over the cut's surface
  EXPECT_NEAR(removed, exact, bound) << removed / exact;
  EXPECT_NEAR(removed / exact, 1.0, 0.02);
  EXPECT_EQ(cut.wall, 0u);
  EXPECT_EQ(g.removed_pathology, cut.pathology);
  // Every removed cell lies below the loop's centre (the wire arc's side).
  EXPECT_LE(g.local_centre(0, 0, cut.hi[2]).z(), 1.1e-3);
  EXPECT_GT(cut.hi[2], 0);
  // The same pass again finds nothing left to remove.
  EXPECT_EQ(pass(g, a, b, CutTarget::all).total(), 0u);
}

TEST(CutVolume, APassThroughASphereRemovesTheHalfDiscTimesTheSphereSections) {
  const double R = 5e-3, r = 2.2e-3, h = 0.1e-3;
  CutGrid g = grid_over(sphere(R, 96, 192), 5.5e-3, h, kAllPathology);
  const Vec3 n = Vec3::UnitZ(), down = Vec3::UnitX();
  const CutSweep cut = pass(g, loop_at(Vec3(0, 0, -5.4e-3), n, down, r), loop_at(Vec3(0, 0, 5.4e-3), n, down, r),
                            CutTarget::all);
  // Independent answer: at height z the section is a disc of radius s = sqrt(R^2 - z^2) about the
  // loop centre; the half disc of radius r keeps min(r, s)^2 pi / 2 of it. Integrated by the midpoint rule.
  double exact = 0.0;
  constexpr int kN = 20000;
  for (int i = 0; i < kN; ++i) {
    const double z = -R + (i + 0.5) * 2 * R / kN;
    const double s = std::sqrt(R * R - z * z), m = std::min(r, s);
    exact += std::numbers::pi * m * m / 2 * (2 * R / kN);
  }
  EXPECT_NEAR(cut.pathology * g.cell_volume_m3() / exact, 1.0, 0.03);
}

TEST(CutVolume, TheTargetChoosesWhichTissueIsRemoved) {
  // Lower half wall, upper half pathology.
  const CutClassifier split = [](const Vec3& x) { return x.z() < 0 ? CutTissue::wall : CutTissue::pathology; };
  CutGrid g = grid_over(box(Vec3::Constant(-5e-3), Vec3::Constant(5e-3)), 6e-3, 0.5e-3, split);
  const Vec3 n = Vec3::UnitX(), down = -Vec3::UnitZ();
  const LoopPose a = loop_at(Vec3(-6e-3, 0, 1e-3), n, down, 2.2e-3), b = loop_at(Vec3(6e-3, 0, 1e-3), n, down, 2.2e-3);
  const CutSweep first = pass(g, a, b, CutTarget::pathology_only);
  EXPECT_GT(first.pathology, 0u);
  EXPECT_EQ(first.wall, 0u);
  const CutSweep second = pass(g, a, b, CutTarget::all);
  EXPECT_EQ(second.pathology, 0u);
  EXPECT_GT(second.wall, 0u);
  // The box's bottom face is the wall's far side: the deepest cut cell (centre at z = -0.75 mm, the
  // arc reaching 1.2 mm below the centre at z = 1 mm) is 4.25 mm from it.
  EXPECT_NEAR(second.min_serosa_distance_m, 4.25e-3, 1e-8);
}

TEST(CutVolume, ACutThroughAWholeLayerSeversWhatIsAbove) {
  CutGrid g = grid_over(box(Vec3::Constant(-5e-3), Vec3::Constant(5e-3)), 6e-3, 0.5e-3, kAllPathology);
  // Layers 0 and 1 hold no pathology from the start: the search begins at the base layer, 2.
  EXPECT_EQ(g.base_layer, 2);
  EXPECT_EQ(severed_layer(g, g.base_layer), -1);
  // A wide loop, its plane level with the centres of layer 6 (z = -2.75 mm), drawn across the block.
  const Vec3 n = Vec3::UnitZ(), down = Vec3::UnitX();
  const CutSweep cut = sweep_loop(g, loop_at(Vec3(-20e-3, 0, -2.75e-3), n, down, 30e-3),
                                  loop_at(Vec3(-20e-3, 0, -2.75e-3), n, down, 30e-3), CutTarget::all);
  EXPECT_EQ(cut.pathology, 400u);
  EXPECT_EQ(g.layer_pathology[6], 0u);
  EXPECT_EQ(severed_layer(g, g.base_layer), 6);
  EXPECT_EQ(severed_layer(g, 7), -1);
}

TEST(CutVolume, TheNearestSolidCellIsTheClosestOneLeft) {
  CutGrid g = grid_over(box(Vec3::Constant(-5e-3), Vec3::Constant(5e-3)), 6e-3, 0.5e-3, kAllPathology);
  // Nothing is removed: a point inside is its own cell; a point above the top is the cell under it.
  EXPECT_NEAR((*nearest_solid(g, Vec3(0.1e-3, 0.1e-3, 0.1e-3), 4) - Vec3(0.25e-3, 0.25e-3, 0.25e-3)).norm(), 0, 1e-12);
  EXPECT_NEAR((*nearest_solid(g, Vec3(0.25e-3, 0.25e-3, 5.9e-3), 4) - Vec3(0.25e-3, 0.25e-3, 4.75e-3)).norm(), 0, 1e-12);
  EXPECT_FALSE(nearest_solid(g, Vec3(0.25e-3, 0.25e-3, 5.9e-3), 1).has_value());
}

TEST(CutVolume, ABadGridIsRefusedWithItsReason) {
  const Mesh m = box(Vec3::Constant(-1e-3), Vec3::Constant(1e-3));
  CutGridSpec spec;
  spec.min_local_m = Vec3::Constant(-2e-3);
  spec.max_local_m = Vec3::Constant(2e-3);
  spec.cell_m = 0.0;
  auto bad = build_cut_grid(spec, m.v, m.t, kAllPathology);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("allowed: (0, 5] mm"), std::string::npos) << bad.error().message;
  spec.cell_m = 1e-6;
  bad = build_cut_grid(spec, m.v, m.t, kAllPathology);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("cells (allowed: up to"), std::string::npos) << bad.error().message;
}

}  // namespace
}  // namespace hysim::physics
