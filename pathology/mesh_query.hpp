// Geometric queries on a triangle mesh through an AABB tree: closest point with a signed distance
// (angle-weighted pseudonormals, Baerentzen & Aanaes 2005: exact sign for closed oriented meshes)
// and first hit of a ray.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <vector>

#include "pathology/mesh.hpp"

namespace hysim::pathology {

//! Moeller-Trumbore: the ray parameter s of the hit origin + s * direction on triangle abc (either
//! side), or NaN when the ray misses it or is parallel to it.
double ray_triangle(const Vec3& origin, const Vec3& direction, const Vec3& a, const Vec3& b, const Vec3& c);

class MeshQuery {
 public:
  //! Copies what it needs of `mesh`; later edits of the mesh are not seen.
  explicit MeshQuery(const TriangleMesh& mesh);

  struct Closest {
    Vec3 point = Vec3::Zero();       //!< closest surface point [m]
    std::uint32_t triangle = 0;      //!< triangle it lies on
    double distance_m = 0.0;         //!< unsigned distance [m]
    double signed_distance_m = 0.0;  //!< negative inside a closed outward mesh [m]
  };
  //! Closest point on the surface; the mesh must have at least one triangle.
  Closest closest(const Vec3& x) const;

  struct Hit {
    double t = 0.0;              //!< ray parameter: hit = origin + t * direction
    std::uint32_t triangle = 0;  //!< triangle hit
  };
  //! First triangle hit with t in (t_min, t_max); direction need not be unit.
  std::optional<Hit> ray(const Vec3& origin, const Vec3& direction, double t_min, double t_max) const;

  //! Whether x is inside the closed mesh: parity of ray crossings, majority of three directions.
  bool inside(const Vec3& x) const;

  std::size_t triangle_count() const { return tris_.size(); }
  //! Unit normal of a triangle (zero for a degenerate one).
  const Vec3& face_normal(std::uint32_t triangle) const { return face_normal_[triangle]; }

 private:
  struct Node {
    Eigen::AlignedBox3d box;
    std::uint32_t left = 0;
    std::uint32_t count = 0;
  };
  void build(std::uint32_t node, std::uint32_t begin, std::uint32_t end);
  std::size_t crossings(const Vec3& origin, const Vec3& direction) const;

  std::vector<Vec3> vertices_;
  std::vector<Triangle> tris_;
  std::vector<Vec3> face_normal_;                 // unit
  std::vector<Vec3> vertex_pseudo_;               // angle-weighted
  std::vector<std::array<Vec3, 3>> edge_pseudo_;  // per triangle edge k = (v_k, v_k+1)
  std::vector<Eigen::AlignedBox3d> tri_box_;      // build scratch
  std::vector<Vec3> centre_;                      // build scratch: sum of the corners
  std::vector<std::uint32_t> items_;
  std::vector<Node> nodes_;
};

}  // namespace hysim::pathology
