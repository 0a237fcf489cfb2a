// Paper section 4: connects the organ's hole rim R_organ (m points, projected onto the socket plane
// Sigma) and the pathology's rim R_pathology (n points with outward normals) by the cheapest
// monotone strip of exactly m + n triangles, found by dynamic programming over
// A_ij = angle(n_j, q_j -> p_i).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace hysim::pathology {

using Vec2 = Eigen::Vector2d;

//! A strip between the rims. Triangle corners: organ rim point i is index i, pathology rim point j is
//! index m + j (0-based in the inputs' order). Triangles are counter-clockwise seen from +z when both
//! rims are counter-clockwise and the organ rim lies outside the pathology rim.
struct RimStrip {
  std::vector<std::array<std::uint32_t, 3>> triangles;    //!< exactly m + n
  std::vector<std::array<std::uint32_t, 2>> connections;  //!< (i, j) pairs joined, m + n of them
  double cost = 0.0;                                      //!< sum of A over the path [rad]
  std::uint32_t start_organ = 0;                          //!< p_0: organ index of the start pair
  std::uint32_t start_pathology = 0;                      //!< q_0: pathology index of the start pair
};

//! The cost matrix A (m x n, row-major): angle between the pathology normal n_j and q_j -> p_i [rad].
std::vector<double> rim_angle_matrix(std::span<const Vec2> organ, std::span<const Vec2> pathology,
                                     std::span<const Vec2> normals);

//! The start pair: the organ and pathology points nearest to each other (lowest indices on ties).
std::array<std::uint32_t, 2> nearest_rim_pair(std::span<const Vec2> organ, std::span<const Vec2> pathology);

//! DP over B_ij = A_ij + min(B_i-1,j, B_i,j-1) from the start pair around both rims and back, then
//! backtracking from B_mn. Both rims must be counter-clockwise seen from +z; m, n >= 3.
RimStrip triangulate_rims(std::span<const Vec2> organ, std::span<const Vec2> pathology, std::span<const Vec2> normals);

//! The strip of a given monotone path (false = advance on the organ rim, true = on the pathology
//! rim), starting at (start_organ, start_pathology); for tests and the brute-force comparison.
RimStrip strip_from_path(std::span<const bool> advance_pathology, std::uint32_t m, std::uint32_t n,
                         std::uint32_t start_organ, std::uint32_t start_pathology, std::span<const double> angles);

}  // namespace hysim::pathology
