// Owning triangle meshes built by the renderer and its tests: ellipsoids, cylinders, the
// instrument and the scope; `view()` lends them out as a MeshView.
#pragma once

#include <cstdint>
#include <glm/vec3.hpp>
#include <span>
#include <vector>

#include "render/mesh_view.hpp"
#include "render/renderer.hpp"

namespace hysim::render {

struct SceneMesh {
  std::vector<float> positions_m;      //!< [m] 3 per vertex
  std::vector<float> normals;          //!< 3 per vertex, unit
  std::vector<std::uint32_t> indices;  //!< 3 per triangle
  std::vector<Tissue> tissue;          //!< 1 per vertex
  std::vector<Ostium> ostia;

  MeshView view() const { return {positions_m, normals, indices, tissue, ostia}; }
  std::size_t vertex_count() const { return tissue.size(); }

  //! Closed ellipsoid [m]; normals point out. rings >= 3, segments >= 3.
  void add_ellipsoid(const glm::vec3& centre_m, const glm::vec3& radii_m, Tissue label, int rings = 24,
                     int segments = 32);
  //! Open cylinder from a to b [m] with the given radius; normals point out.
  void add_cylinder(const glm::vec3& a_m, const glm::vec3& b_m, float radius_m, Tissue label, int segments = 16);
  //! Appends another mesh (indices shifted, ostia kept).
  void append(const SceneMesh& other);
};

//! The instrument in the scope's shaft frame (x right, y up, z along the shaft) [m], emerging from
//! the working channel 2.4 mm below the optic. Empty for InstrumentKind::none.
SceneMesh instrument_mesh(const Instrument& instrument);

//! The scope sheath (5 mm, 80 mm long, behind the tip) in the same shaft frame, for the outside view.
SceneMesh scope_mesh();

//! A test and demo phantom: an ellipsoidal uterine cavity [m] around the z axis (cervix at z = 0,
//! fundus towards -z), endometrium inside, with both tubal ostia near the fundus.
struct PhantomOptions {
  float width_m = 0.030f;   //!< [m] inner cavity width (x)
  float depth_m = 0.020f;   //!< [m] antero-posterior (y)
  float length_m = 0.050f;  //!< [m] cervix to fundus (z)
  int rings = 64;
  int segments = 96;
};
SceneMesh make_cavity_phantom(const PhantomOptions& options = {});

//! Unit vertex normals of a triangle mesh (3 floats per vertex into `normals`): area-weighted face
//! normals, except at a vertex whose incident faces are folded over against its neighbours (its
//! normal points against the mean of its neighbours' normals, as where a pole's thin triangles
//! crumple under deformation): there the neighbours' mean, so no vertex normal flips and no
//! interpolated normal passes through zero (docs/render.md, "Normals"). Deterministic.
void compute_vertex_normals(std::span<const float> positions_m, std::span<const std::uint32_t> indices,
                            std::vector<float>& normals);

//! Whether the triangles form closed, consistently oriented surfaces: every directed edge (a, b)
//! occurs once and its reverse (b, a) once. Only then is a winding number an inside test.
bool closed_oriented(std::span<const std::uint32_t> indices);

//! Generalised winding number of a point [m] with respect to the triangles (sum of signed solid
//! angles over 4 pi): about 0 outside a closed oriented surface, +1 inside a solid whose faces
//! wind counter-clockwise seen from outside it, -1 inside one wound the other way.
double winding_number(std::span<const float> positions_m, std::span<const std::uint32_t> indices,
                      const glm::vec3& point_m);

//! Signed volume [m^3] the triangles enclose: positive when they wind counter-clockwise seen from
//! outside the solid (its normals face out), negative when wound the other way.
double signed_volume_m3(std::span<const float> positions_m, std::span<const std::uint32_t> indices);

}  // namespace hysim::render
