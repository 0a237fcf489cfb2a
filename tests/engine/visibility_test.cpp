#include "engine/visibility.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace hysim::engine {
namespace {

// A quad [x0,x1]x[y0,y1] at height z split into n x n cells; normal along -z when `down`.
void add_plate(std::vector<double>& p, std::vector<std::uint32_t>& t, double z, double half, int n, bool down) {
  const auto base = static_cast<std::uint32_t>(p.size() / 3);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) p.insert(p.end(), {-half + 2 * half * i / n, -half + 2 * half * j / n, z});
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const std::uint32_t a = base + j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      if (down)
        t.insert(t.end(), {a, c, b, b, c, d});
      else
        t.insert(t.end(), {a, b, c, b, d, c});
    }
}

TEST(Visibility, SeesFacingSurfaceInConeOnly) {
  std::vector<double> p;
  std::vector<std::uint32_t> t;
  add_plate(p, t, 0.02, 0.01, 10, true);  // faces the viewer at the origin (normal -z)
  const std::vector<std::uint8_t> counted(t.size() / 3, 1);
  VisibilityMap map(p, t, counted);
  ViewCone cone{.tip_m = {0, 0, 0}, .dir = {0, 0, -1}, .half_fov_rad = 0.8, .max_range_m = 0.1};
  map.observe(cone, p);  // looking away: nothing
  EXPECT_EQ(map.seen_fraction(), 0.0);
  cone.dir = {0, 0, 1};
  map.observe(cone, p);
  EXPECT_NEAR(map.seen_fraction(), 1.0, 1e-12);  // whole plate within 0.8 rad (35 deg to corners)
}

TEST(Visibility, NarrowConeSeesCentralPart) {
  std::vector<double> p;
  std::vector<std::uint32_t> t;
  add_plate(p, t, 0.02, 0.02, 40, true);
  VisibilityMap map(p, t, std::vector<std::uint8_t>(t.size() / 3, 1));
  // Half angle atan(0.5): a disc of radius 10 mm on a 40 x 40 mm plate at 20 mm: pi*100/1600.
  map.observe({.tip_m = {0, 0, 0}, .dir = {0, 0, 1}, .half_fov_rad = std::atan(0.5), .max_range_m = 0.1}, p);
  EXPECT_NEAR(map.seen_fraction(), M_PI * 100.0 / 1600.0, 0.01);
}

TEST(Visibility, BackFacingAndOutOfRangeAreNotSeen) {
  std::vector<double> p;
  std::vector<std::uint32_t> t;
  add_plate(p, t, 0.02, 0.01, 4, false);  // normal +z, away from viewer
  VisibilityMap map(p, t, std::vector<std::uint8_t>(t.size() / 3, 1));
  map.observe({.tip_m = {0, 0, 0}, .dir = {0, 0, 1}, .half_fov_rad = 0.8, .max_range_m = 0.1}, p);
  EXPECT_EQ(map.seen_fraction(), 0.0);
  std::vector<double> q;
  std::vector<std::uint32_t> u;
  add_plate(q, u, 0.2, 0.01, 4, true);
  VisibilityMap far(q, u, std::vector<std::uint8_t>(u.size() / 3, 1));
  far.observe({.tip_m = {0, 0, 0}, .dir = {0, 0, 1}, .half_fov_rad = 0.8, .max_range_m = 0.1}, q);
  EXPECT_EQ(far.seen_fraction(), 0.0);
}

TEST(Visibility, OccluderHidesWhatIsBehindIt) {
  std::vector<double> p;
  std::vector<std::uint32_t> t;
  add_plate(p, t, 0.03, 0.01, 8, true);  // counted back wall
  const std::size_t wall = t.size() / 3;
  add_plate(p, t, 0.01, 0.02, 2, true);  // uncounted occluder in front, larger than the wall's view
  std::vector<std::uint8_t> counted(t.size() / 3, 0);
  std::fill(counted.begin(), counted.begin() + static_cast<long>(wall), 1);
  VisibilityMap map(p, t, counted);
  const ViewCone cone{.tip_m = {0, 0, 0}, .dir = {0, 0, 1}, .half_fov_rad = 0.8, .max_range_m = 0.1};
  map.observe(cone, p);
  EXPECT_EQ(map.seen_fraction(), 0.0);
  EXPECT_FALSE(map.point_visible(cone, {0, 0, 0.03}, p));
  EXPECT_TRUE(map.point_visible(cone, {0, 0, 0.005}, p));
}

// Brute force: does the segment from o to o + d cross any triangle (Möller–Trumbore, same
// end margins as the map)?
bool brute_force_blocked(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const std::vector<double>& p,
                         const std::vector<std::uint32_t>& t) {
  for (std::size_t k = 0; k + 2 < t.size(); k += 3) {
    const Eigen::Vector3d a(p[3 * t[k]], p[3 * t[k] + 1], p[3 * t[k] + 2]);
    const Eigen::Vector3d b(p[3 * t[k + 1]], p[3 * t[k + 1] + 1], p[3 * t[k + 1] + 2]);
    const Eigen::Vector3d c(p[3 * t[k + 2]], p[3 * t[k + 2] + 1], p[3 * t[k + 2] + 2]);
    const Eigen::Vector3d e1 = b - a, e2 = c - a, q = d.cross(e2);
    const double det = e1.dot(q);
    if (std::abs(det) < 1e-20) continue;
    const Eigen::Vector3d s = o - a;
    const double u = s.dot(q) / det;
    const Eigen::Vector3d r = s.cross(e1);
    const double v = d.dot(r) / det, h = e2.dot(r) / det;
    if (u >= 0.0 && v >= 0.0 && u + v <= 1.0 && h > 1e-4 && h < 1.0 - 1e-4) return true;
  }
  return false;
}

TEST(Visibility, TheGridWalkFindsEveryOccluderABruteForceSearchFinds) {
  // 400 small triangles scattered in a 40 mm box (a fine grid, so segments cross many cells and
  // clip their corners), 3000 random sight lines: blocked exactly when some triangle crosses them.
  std::vector<double> p;
  std::vector<std::uint32_t> t;
  std::uint64_t state = 12345;
  const auto uniform = [&] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(state >> 11) * 0x1.0p-53;
  };
  for (int i = 0; i < 400; ++i) {
    const Eigen::Vector3d c(0.04 * uniform(), 0.04 * uniform(), 0.04 * uniform());
    const auto base = static_cast<std::uint32_t>(p.size() / 3);
    for (int v = 0; v < 3; ++v)
      p.insert(p.end(), {c.x() + 0.003 * (uniform() - 0.5), c.y() + 0.003 * (uniform() - 0.5),
                         c.z() + 0.003 * (uniform() - 0.5)});
    t.insert(t.end(), {base, base + 1, base + 2});
  }
  const std::vector<std::uint8_t> counted(t.size() / 3, 1);
  const VisibilityMap map(p, t, counted);
  int blocked = 0;
  for (int i = 0; i < 3000; ++i) {
    const Eigen::Vector3d from(0.04 * uniform(), 0.04 * uniform(), 0.04 * uniform());
    const Eigen::Vector3d to(0.04 * uniform(), 0.04 * uniform(), 0.04 * uniform());
    const double dist = (to - from).norm();
    // point_visible looks along the whole cone; stop 1 mm short of the point, as it does.
    const ViewCone cone{.tip_m = from, .dir = (to - from) / dist, .half_fov_rad = 0.5, .max_range_m = 1.0};
    const Eigen::Vector3d end = from + (to - from) * (1.0 - std::min(0.5, 1e-3 / dist));
    const bool expect_blocked = brute_force_blocked(from, end - from, p, t);
    blocked += expect_blocked ? 1 : 0;
    ASSERT_EQ(map.point_visible(cone, to, p), !expect_blocked) << "sight line " << i;
  }
  EXPECT_GT(blocked, 300);  // both outcomes are well represented
  EXPECT_LT(blocked, 2700);
}

}  // namespace
}  // namespace hysim::engine
