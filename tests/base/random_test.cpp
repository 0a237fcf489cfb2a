#include "base/random.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace hysim::base {
namespace {

TEST(SplitMix64, MatchesReferenceOutput) {
  // First output of the reference splitmix64.c for state 0.
  std::uint64_t state = 0;
  EXPECT_EQ(splitmix64(state), 0xE220A8397B1DCDAFULL);
}

TEST(Rng, XoshiroStepMatchesReferenceByHand) {
  // Seeded state is splitmix64's first four outputs; the first xoshiro256** output is
  // rotl(s1 * 5, 7) * 9 of that state (reference xoshiro256starstar.c).
  std::uint64_t st = 42;
  std::uint64_t s[4];
  for (auto& w : s) w = splitmix64(st);
  const std::uint64_t x = s[1] * 5;
  const std::uint64_t expected = ((x << 7) | (x >> 57)) * 9;
  Rng rng(42);
  EXPECT_EQ(rng.next(), expected);
}

TEST(Rng, SameSeedSameBitsOtherSeedOtherBits) {
  Rng a(7), b(7), c(8);
  bool differs = false;
  for (int i = 0; i < 1000; ++i) {
    const auto va = a.next();
    EXPECT_EQ(va, b.next());
    differs |= va != c.next();
  }
  EXPECT_TRUE(differs);
}

TEST(Rng, UniformMomentsAndRange) {
  Rng rng(1);
  const int n = 200000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = rng.uniform01();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum2 += u * u;
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  EXPECT_NEAR(mean, 0.5, 4 * std::sqrt(1.0 / 12 / n));
  EXPECT_NEAR(var, 1.0 / 12, 0.002);
}

TEST(Rng, SymmetricCoversMinusOneToOne) {
  Rng rng(2);
  double lo = 1, hi = -1, sum = 0;
  for (int i = 0; i < 100000; ++i) {
    const double x = rng.symmetric();
    ASSERT_GE(x, -1.0);
    ASSERT_LE(x, 1.0);
    lo = std::min(lo, x);
    hi = std::max(hi, x);
    sum += x;
  }
  EXPECT_LT(lo, -0.999);
  EXPECT_GT(hi, 0.999);
  EXPECT_NEAR(sum / 100000, 0.0, 0.01);
}

TEST(Rng, BelowIsUniformOverResidues) {
  Rng rng(3);
  std::vector<int> counts(7, 0);
  const int n = 70000;
  for (int i = 0; i < n; ++i) ++counts[rng.below(7)];
  for (const int c : counts) EXPECT_NEAR(c, n / 7.0, 5 * std::sqrt(n / 7.0));
}

TEST(Rng, NormalMoments) {
  Rng rng(4);
  const int n = 200000;
  double sum = 0, sum2 = 0, sum4 = 0;
  for (int i = 0; i < n; ++i) {
    const double z = rng.normal();
    sum += z;
    sum2 += z * z;
    sum4 += z * z * z * z;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sum2 / n, 1.0, 0.01);
  EXPECT_NEAR(sum4 / n, 3.0, 0.06);  // kurtosis of a Gaussian
}

TEST(Rng, StreamsAreIndependentAndStable) {
  const Rng root(99);
  Rng organ1 = root.stream("organ"), organ2 = root.stream("organ"), path = root.stream("pathology/0");
  EXPECT_EQ(organ1.next(), organ2.next());
  EXPECT_NE(organ1.next(), path.next());
  EXPECT_NE(derive_seed(99, "organ"), derive_seed(100, "organ"));
}

}  // namespace
}  // namespace hysim::base
