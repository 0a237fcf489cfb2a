// A plain triangle mesh in SI units, with an optional tissue label per vertex: what the designer,
// the organ model and fusion produce, what mesh files are read into and written from.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "physics/model.hpp"

namespace hysim::pathology {

using Vec3 = Eigen::Vector3d;
using Triangle = std::array<std::uint32_t, 3>;
//! Tissue labels are the physics materials: endometrium, myometrium (outer wall), myoma, polyp.
using Tissue = physics::Material;

struct TriangleMesh {
  std::vector<Vec3> vertices_m;     //!< [m]
  std::vector<Triangle> triangles;  //!< counter-clockwise seen from outside: right-hand normal points out
  std::vector<Tissue> tissue;       //!< empty, or one label per vertex

  std::size_t vertex_count() const { return vertices_m.size(); }
  std::size_t triangle_count() const { return triangles.size(); }
};

}  // namespace hysim::pathology
