// Smoothed noise: bounds, zero mean, periodicity in phi, smoothness rising with the filter length,
// independence of octaves, determinism.
#include "pathology/perturbation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace hysim::pathology {
namespace {

// Mean squared difference of neighbours (phi wraps, t does not), relative to the field's variance:
// about 2 for white noise, near 0 for a smooth field.
double roughness(const std::vector<double>& x, std::uint32_t rings, std::uint32_t points) {
  double mean = 0, var = 0, diff = 0;
  std::size_t n = 0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(x.size());
  for (double v : x) var += (v - mean) * (v - mean);
  var /= static_cast<double>(x.size());
  for (std::uint32_t j = 0; j < rings; ++j)
    for (std::uint32_t i = 0; i < points; ++i) {
      const double v = x[j * points + i];
      diff += std::pow(v - x[j * points + (i + 1) % points], 2);
      ++n;
      if (j + 1 < rings) {
        diff += std::pow(v - x[(j + 1) * points + i], 2);
        ++n;
      }
    }
  return diff / static_cast<double>(n) / var;
}

TEST(Perturbation, FieldIsCentredAndScaledToUnitPeak) {
  for (double filter : {0.01, 0.05, 0.2, 0.5}) {
    base::Rng rng(7);
    const auto x = smoothed_noise(48, 32, filter, rng);
    ASSERT_EQ(x.size(), 48u * 32u);
    double mean = 0, peak = 0;
    for (double v : x) {
      mean += v;
      peak = std::max(peak, std::abs(v));
      EXPECT_LE(std::abs(v), 1.0);
    }
    EXPECT_NEAR(mean / static_cast<double>(x.size()), 0.0, 1e-12);
    EXPECT_NEAR(peak, 1.0, 1e-12);
  }
}

TEST(Perturbation, SmoothnessRisesWithFilterLength) {
  const double filters[] = {0.01, 0.03, 0.07, 0.15, 0.3};
  double previous = 1e9;
  for (double filter : filters) {
    double mean_roughness = 0;
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      base::Rng rng(seed);
      mean_roughness += roughness(smoothed_noise(64, 64, filter, rng), 64, 64) / 10;
    }
    EXPECT_LT(mean_roughness, previous) << filter;
    previous = mean_roughness;
  }
  EXPECT_LT(previous, 0.02);
  // Nearly white at the shortest filter (sigma 0.64 cells).
  base::Rng rng(1);
  EXPECT_GT(roughness(smoothed_noise(64, 64, 0.01, rng), 64, 64), 0.5);
}

TEST(Perturbation, PeriodicInPhi) {
  // The seam between the last and the first point of a ring is as smooth as any other neighbour pair.
  double seam = 0, inner = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    base::Rng rng(seed);
    const auto x = smoothed_noise(16, 64, 0.1, rng);
    for (std::uint32_t j = 0; j < 16; ++j) {
      seam += std::abs(x[j * 64 + 63] - x[j * 64]);
      inner += std::abs(x[j * 64 + 31] - x[j * 64 + 32]);
    }
  }
  EXPECT_LT(seam, 2.0 * inner);
  EXPECT_GT(seam, 0.2 * inner);
}

TEST(Perturbation, OctavesSumAmplitudesDeterministically) {
  const std::vector<PerturbationOctave> octaves = {{0.1, 0.2}, {0.05, 0.05}};
  const base::Rng rng(123);
  const auto a = relative_displacement(48, 32, octaves, rng);
  const auto b = relative_displacement(48, 32, octaves, rng);
  EXPECT_EQ(a, b);
  double peak = 0;
  for (double v : a) peak = std::max(peak, std::abs(v));
  EXPECT_LE(peak, 0.15 + 1e-15);
  EXPECT_GT(peak, 0.1);
  // Octave k draws from its own sub-stream: dropping octave 1 leaves octave 0's field as it was.
  const auto first = relative_displacement(48, 32, {octaves[0]}, rng);
  base::Rng own = rng.stream("octave/0");
  const auto expected = smoothed_noise(48, 32, 0.2, own);
  for (std::size_t k = 0; k < first.size(); ++k) EXPECT_DOUBLE_EQ(first[k], 0.1 * expected[k]);
  const auto other = relative_displacement(48, 32, octaves, base::Rng(124));
  EXPECT_NE(a, other);
  const auto none = relative_displacement(48, 32, {}, rng);
  EXPECT_TRUE(std::all_of(none.begin(), none.end(), [](double v) { return v == 0.0; }));
}

}  // namespace
}  // namespace hysim::pathology
