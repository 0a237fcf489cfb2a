// Hand-made meshes with known topology and geometry for the pathology tests.
#pragma once

#include "pathology/mesh.hpp"

namespace hysim::pathology::testing {

//! Axis-aligned box [lo, hi], 8 vertices, 12 outward triangles.
TriangleMesh box_mesh(const Vec3& lo, const Vec3& hi);
//! Regular-ish tetrahedron with outward triangles.
TriangleMesh tetra_mesh();
//! Open cylinder of radius r [m], height h [m], `segments` around, `rings` vertex rings, outward.
TriangleMesh open_cylinder(double r, double h, int segments, int rings);
//! UV sphere of radius r [m] centred at c, outward, poles on the z axis.
TriangleMesh uv_sphere(const Vec3& c, double r, int rings, int segments);
//! Concatenation of two meshes (indices of b shifted).
TriangleMesh concat(const TriangleMesh& a, const TriangleMesh& b);

}  // namespace hysim::pathology::testing
