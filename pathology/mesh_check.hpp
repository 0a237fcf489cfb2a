// Topology and geometry checks of a TriangleMesh: counts, Euler characteristic, boundary loops,
// non-manifold edges and vertices, orientation, degenerate triangles, enclosed volume, and an
// independent self-intersection test over a bounding-volume hierarchy (BVH).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "pathology/mesh.hpp"

namespace hysim::pathology {

using Edge = std::array<std::uint32_t, 2>;

//! What check_mesh found. Edges are undirected, stored with the smaller index first.
struct MeshReport {
  std::size_t vertices = 0;                                //!< vertex count (including unused ones)
  std::size_t edges = 0;                                   //!< distinct undirected edges
  std::size_t faces = 0;                                   //!< triangle count
  std::size_t unused_vertices = 0;                         //!< vertices no triangle uses
  std::size_t components = 0;                              //!< edge-connected components of triangles
  std::vector<std::vector<std::uint32_t>> boundary_loops;  //!< ordered along the triangles' direction
  std::vector<Edge> non_manifold_edges;                    //!< edges with more than two triangles
  std::vector<std::uint32_t> non_manifold_vertices;        //!< vertices whose triangles are not one fan
  std::vector<std::uint32_t> degenerate_triangles;         //!< repeated index, or (near) zero area
  std::vector<std::uint32_t> invalid_triangles;            //!< an index out of range
  bool consistently_oriented = true;                       //!< every shared edge is used once in each direction
  std::optional<double> volume_m3;  //!< signed enclosed volume [m^3], only when closed and manifold

  //! V - E + F over used vertices.
  long euler_characteristic() const;
  bool closed() const { return boundary_loops.empty(); }
  bool manifold() const { return non_manifold_edges.empty() && non_manifold_vertices.empty(); }
  //! Closed, 2-manifold, consistently oriented with outward normals (positive volume), valid indices.
  bool closed_oriented_manifold() const;
  //! One line naming the first defect, or "ok".
  std::string summary() const;
};

//! Triangles whose area is below degenerate_ratio * (longest edge)^2 count as degenerate.
inline constexpr double kDefaultDegenerateRatio = 1e-8;

MeshReport check_mesh(const TriangleMesh& mesh, double degenerate_ratio = kDefaultDegenerateRatio);

//! Smallest area / (longest edge)^2 over all triangles (equilateral: sqrt(3)/4 = 0.433); 0 if there
//! are none or one indexes out of range.
double min_triangle_quality(const TriangleMesh& mesh);

//! Result of the self-intersection check.
struct IntersectionReport {
  std::size_t pair_count = 0;                                  //!< intersecting pairs found
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;  //!< first max_pairs of them, i < j
  bool any() const { return pair_count > 0; }
};

//! Every pair of triangles that intersects other than along what they legitimately share: triangles
//! with one common vertex must meet only there, with a common edge only along it (a fold onto each
//! other counts). Uses a median-split AABB tree and exact-sign triangle-triangle tests (edge against
//! triangle via orientation determinants; coplanar pairs in 2D).
IntersectionReport self_intersections(const TriangleMesh& mesh, std::size_t max_pairs = 64);

//! Whether two triangles given by their corners intersect (closed sets, touching counts).
bool triangles_intersect(const Vec3& a0, const Vec3& a1, const Vec3& a2, const Vec3& b0, const Vec3& b1,
                         const Vec3& b2);

}  // namespace hysim::pathology
