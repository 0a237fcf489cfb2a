#include "pathology/perturbation.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace hysim::pathology {

namespace {

std::vector<double> gaussian_kernel(double sigma_cells) {
  const double sigma = std::max(sigma_cells, 1e-3);
  const auto radius = static_cast<std::size_t>(std::ceil(3.0 * sigma));
  std::vector<double> w(2 * radius + 1);
  for (std::size_t k = 0; k < w.size(); ++k) {
    const double x = static_cast<double>(k) - static_cast<double>(radius);
    w[k] = std::exp(-0.5 * x * x / (sigma * sigma));
  }
  return w;
}

}  // namespace

std::vector<double> smoothed_noise(std::uint32_t rings, std::uint32_t points, double filter_length, base::Rng& rng) {
  const std::size_t nr = rings, np = points;
  std::vector<double> noise(nr * np);
  for (double& x : noise) x = rng.symmetric();
  // Along phi: periodic (circular) Gaussian; a kernel wider than the ring wraps around.
  const std::vector<double> wp = gaussian_kernel(filter_length * static_cast<double>(np));
  const auto rp = static_cast<std::ptrdiff_t>(wp.size() / 2);
  double sum_wp = 0.0;
  for (double w : wp) sum_wp += w;
  std::vector<double> along_phi(nr * np);
  // Each ring padded with its own wrap-around (index modulo once per ring, not per tap).
  const auto pp = static_cast<std::ptrdiff_t>(np);
  std::vector<double> padded(np + 2 * static_cast<std::size_t>(rp));
  for (std::size_t j = 0; j < nr; ++j) {
    const double* row = &noise[j * np];
    for (std::ptrdiff_t q = -rp; q < pp + rp; ++q) {
      std::ptrdiff_t w = q % pp;
      if (w < 0) w += pp;
      padded[static_cast<std::size_t>(q + rp)] = row[w];
    }
    for (std::size_t i = 0; i < np; ++i) {
      const double* src = &padded[i];
      double acc = 0.0;
      for (std::size_t k = 0; k < wp.size(); ++k) acc += wp[k] * src[k];
      along_phi[j * np + i] = acc / sum_wp;
    }
  }
  // Along t: truncated at the socket and the tip, renormalised, so values stay within [-1, 1].
  const std::vector<double> wt = gaussian_kernel(filter_length * static_cast<double>(nr));
  const auto rt = static_cast<std::ptrdiff_t>(wt.size() / 2);
  const auto rr = static_cast<std::ptrdiff_t>(nr);
  std::vector<double> out(nr * np, 0.0);
  for (std::ptrdiff_t j = 0; j < rr; ++j) {
    const std::ptrdiff_t lo = std::max<std::ptrdiff_t>(0, j - rt), hi = std::min<std::ptrdiff_t>(rr - 1, j + rt);
    double norm = 0.0;
    for (std::ptrdiff_t q = lo; q <= hi; ++q) norm += wt[static_cast<std::size_t>(q - j + rt)];
    double* dst = &out[static_cast<std::size_t>(j) * np];
    for (std::ptrdiff_t q = lo; q <= hi; ++q) {
      const double w = wt[static_cast<std::size_t>(q - j + rt)] / norm;
      const double* src = &along_phi[static_cast<std::size_t>(q) * np];
      for (std::size_t i = 0; i < np; ++i) dst[i] += w * src[i];
    }
  }
  // Centre (no systematic growth or shrinkage of the requested size) and scale to max |x| = 1.
  double mean = 0.0;
  for (double x : out) mean += x;
  mean /= static_cast<double>(out.size());
  double peak = 0.0;
  for (double& x : out) {
    x -= mean;
    peak = std::max(peak, std::abs(x));
  }
  if (peak > 0.0)
    for (double& x : out) x = std::clamp(x / peak, -1.0, 1.0);
  return out;
}

std::vector<double> relative_displacement(std::uint32_t rings, std::uint32_t points,
                                          const std::vector<PerturbationOctave>& octaves, const base::Rng& rng) {
  std::vector<double> field(static_cast<std::size_t>(rings) * points, 0.0);
  for (std::size_t k = 0; k < octaves.size(); ++k) {
    base::Rng stream = rng.stream("octave/" + std::to_string(k));
    const std::vector<double> x = smoothed_noise(rings, points, octaves[k].filter_length, stream);
    for (std::size_t n = 0; n < field.size(); ++n) field[n] += octaves[k].amplitude * x[n];
  }
  return field;
}

}  // namespace hysim::pathology
