// relax(): the quasi-static spring solver fusion uses, against analytic equilibria.
#include "physics/relax.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace hysim::physics {
namespace {

TEST(Relax, ZeroLengthSpringsPullANodeToTheStiffnessWeightedMean) {
  // One free node on zero-length springs k_i to fixed nodes x_i: equilibrium sum k_i x_i / sum k_i.
  SpringNetwork net;
  net.position_m = {{0.01, 0, 0}, {0, 0.02, 0}, {0, 0, 0.03}, {0.5, 0.5, 0.5}};
  net.fixed = {1, 1, 1, 0};
  const double k[3] = {10.0, 30.0, 60.0};
  for (std::uint32_t i = 0; i < 3; ++i) net.springs.push_back({i, 3, 0.0, k[i]});
  const RelaxResult r = relax(net, 100, 1e-12);
  const Vec3 expected = (k[0] * net.position_m[0] + k[1] * net.position_m[1] + k[2] * net.position_m[2]) / 100.0;
  EXPECT_LT((net.position_m[3] - expected).norm(), 1e-12);
  EXPECT_LT(r.residual_n, 1e-9);
  EXPECT_LE(r.iterations, 3);  // exact in one sweep: the minimiser does not depend on directions
  EXPECT_FALSE(r.abandoned);
}

TEST(Relax, AChainBetweenTwoWallsStretchesLikeSpringsInSeries) {
  // Fixed ends 0 and 0.1 m, springs of rest 0.01 m and stiffness k_j in series: all carry the same
  // tension T = (L - sum rest) / sum(1 / k_j), and spring j stretches by T / k_j.
  const int n = 6;
  const double k[n] = {50, 100, 200, 100, 50, 400}, rest = 0.01, length = 0.1;
  SpringNetwork net;
  for (int i = 0; i <= n; ++i) {
    // Start off the line and unevenly spaced: the solver must find both the line and the spacing.
    net.position_m.push_back({length * i / n + (i % 2 ? 0.004 : 0.0), i == 0 || i == n ? 0.0 : 0.003, 0.0});
    net.fixed.push_back(i == 0 || i == n ? 1 : 0);
  }
  net.position_m[n] = {length, 0, 0};
  double compliance = 0.0;
  for (int j = 0; j < n; ++j) {
    net.springs.push_back({static_cast<std::uint32_t>(j), static_cast<std::uint32_t>(j + 1), rest, k[j]});
    compliance += 1.0 / k[j];
  }
  const RelaxResult r = relax(net, 20000, 1e-13);
  const double tension = (length - n * rest) / compliance;
  for (int j = 0; j < n; ++j) {
    const double got = (net.position_m[j + 1] - net.position_m[j]).norm() - rest;
    EXPECT_NEAR(got, tension / k[j], 1e-9) << "spring " << j;
    EXPECT_NEAR(net.position_m[j].y(), 0.0, 1e-9);
  }
  EXPECT_LT(r.residual_n, 1e-6);
  EXPECT_LT(r.iterations, 20000);  // converged, not cut off
}

TEST(Relax, FixedNodesStayAndAnAbandonStopsEarly) {
  SpringNetwork net;
  net.position_m = {{0, 0, 0}, {0.02, 0, 0}, {0.05, 0.01, 0}};
  net.fixed = {1, 0, 1};
  net.springs = {{0, 1, 0.0, 100.0}, {1, 2, 0.0, 100.0}};
  const std::vector<Vec3> before = net.position_m;
  int asked = 0;
  const RelaxResult r = relax(
      net, 1000, 0.0,
      [&] {
        ++asked;
        return true;
      },
      1);
  EXPECT_TRUE(r.abandoned);
  EXPECT_EQ(r.iterations, 1);
  EXPECT_EQ(asked, 1);
  EXPECT_EQ(net.position_m[0], before[0]);
  EXPECT_EQ(net.position_m[2], before[2]);
  EXPECT_LT((net.position_m[1] - 0.5 * (before[0] + before[2])).norm(), 1e-15);
}

}  // namespace
}  // namespace hysim::physics
