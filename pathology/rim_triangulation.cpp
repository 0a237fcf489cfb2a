// Dynamic-programming rim triangulation (see rim_triangulation.hpp).
#include "pathology/rim_triangulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

namespace hysim::pathology {

std::vector<double> rim_angle_matrix(std::span<const Vec2> organ, std::span<const Vec2> pathology,
                                     std::span<const Vec2> normals) {
  const std::size_t m = organ.size(), n = pathology.size();
  std::vector<double> a(m * n);
  for (std::size_t i = 0; i < m; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      const Vec2 v = organ[i] - pathology[j];
      const double c = v.x() * normals[j].y() - v.y() * normals[j].x();
      a[i * n + j] = std::abs(std::atan2(c, v.dot(normals[j])));  // in [0, pi]
    }
  }
  return a;
}

std::array<std::uint32_t, 2> nearest_rim_pair(std::span<const Vec2> organ, std::span<const Vec2> pathology) {
  std::array<std::uint32_t, 2> best{0, 0};
  double best_d = std::numeric_limits<double>::infinity();
  for (std::uint32_t i = 0; i < organ.size(); ++i) {
    for (std::uint32_t j = 0; j < pathology.size(); ++j) {
      const double d = (organ[i] - pathology[j]).squaredNorm();
      if (d < best_d) best_d = d, best = {i, j};
    }
  }
  return best;
}

RimStrip strip_from_path(std::span<const bool> advance_pathology, std::uint32_t m, std::uint32_t n,
                         std::uint32_t start_organ, std::uint32_t start_pathology, std::span<const double> angles) {
  RimStrip strip;
  strip.start_organ = start_organ;
  strip.start_pathology = start_pathology;
  std::uint32_t i = 0, j = 0;
  auto P = [&](std::uint32_t k) { return (start_organ + k) % m; };
  auto Q = [&](std::uint32_t k) { return m + (start_pathology + k) % n; };
  strip.cost = angles[P(0) * n + (Q(0) - m)];
  for (bool step_q : advance_pathology) {
    strip.connections.push_back({P(i), Q(j) - m});
    if (step_q) {
      strip.triangles.push_back({Q(j + 1), Q(j), P(i)});
      ++j;
    } else {
      strip.triangles.push_back({P(i), P(i + 1), Q(j)});
      ++i;
    }
    strip.cost += angles[P(i) * n + (Q(j) - m)];
  }
  return strip;
}

RimStrip triangulate_rims(std::span<const Vec2> organ, std::span<const Vec2> pathology, std::span<const Vec2> normals) {
  const auto m = static_cast<std::uint32_t>(organ.size());
  const auto n = static_cast<std::uint32_t>(pathology.size());
  const std::vector<double> angles = rim_angle_matrix(organ, pathology, normals);
  // Plain variables, not a structured binding: clang 14 (the fuzz build) cannot capture those.
  const auto start = nearest_rim_pair(organ, pathology);
  const std::uint32_t s_organ = start[0], s_path = start[1];
  // A in path coordinates: node (i, j), i in [0, m], j in [0, n], wrapping to the start pair.
  auto A = [&](std::uint32_t i, std::uint32_t j) { return angles[((s_organ + i) % m) * n + (s_path + j) % n]; };
  const std::size_t cols = n + 1;
  std::vector<double> B((m + 1) * cols, std::numeric_limits<double>::infinity());
  B[0] = A(0, 0);
  for (std::uint32_t i = 0; i <= m; ++i) {
    for (std::uint32_t j = 0; j <= n; ++j) {
      if (i == 0 && j == 0) continue;
      double prev = std::numeric_limits<double>::infinity();
      if (i > 0) prev = std::min(prev, B[(i - 1) * cols + j]);
      if (j > 0) prev = std::min(prev, B[i * cols + j - 1]);
      B[i * cols + j] = A(i, j) + prev;
    }
  }
  // Backtrack from (m, n): always step to the cheaper predecessor (ties: the organ rim).
  std::vector<bool> reversed;
  reversed.reserve(m + n);
  std::uint32_t i = m, j = n;
  while (i > 0 || j > 0) {
    const double up = i > 0 ? B[(i - 1) * cols + j] : std::numeric_limits<double>::infinity();
    const double left = j > 0 ? B[i * cols + j - 1] : std::numeric_limits<double>::infinity();
    if (up <= left) {
      reversed.push_back(false);
      --i;
    } else {
      reversed.push_back(true);
      --j;
    }
  }
  // std::vector<bool> is not contiguous: copy the path into a plain bool array for the span.
  std::unique_ptr<bool[]> path(new bool[reversed.size()]);
  for (std::size_t k = 0; k < reversed.size(); ++k) path[k] = reversed[reversed.size() - 1 - k];
  return strip_from_path(std::span<const bool>(path.get(), reversed.size()), m, n, s_organ, s_path, angles);
}

}  // namespace hysim::pathology
