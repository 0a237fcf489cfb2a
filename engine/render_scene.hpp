// From the pathology module's meshes to render's plain MeshView: float positions [m], per-vertex
// tissue labels and the tubal ostia as landmarks. Owns the arrays the view borrows.
#pragma once

#include <vector>

#include "pathology/mesh.hpp"
#include "pathology/uterus.hpp"
#include "render/mesh_view.hpp"

namespace hysim::engine {

struct RenderScene {
  std::vector<float> positions_m;      //!< [m] 3 per vertex
  std::vector<std::uint32_t> indices;  //!< 3 per triangle
  std::vector<render::Tissue> tissue;  //!< 1 per vertex (endometrium where the mesh has no labels)
  std::vector<render::Ostium> ostia;   //!< the organ's tubal ostia, if known

  render::MeshView view() const { return {positions_m, {}, indices, tissue, ostia}; }
};

//! Tubal ostium radius drawn when the organ gives only the centre [m] (ostia are about 1-2 mm wide).
inline constexpr float kOstiumRadiusM = 0.0015f;

//! Copies a mesh; normals are left to the renderer (recomputed per upload).
RenderScene to_render_scene(const pathology::TriangleMesh& mesh);
//! The mesh's triangles as a flat index list, 3 per triangle (GL order; also the visibility map's).
std::vector<std::uint32_t> triangle_indices(const pathology::TriangleMesh& mesh);

//! Copies the organ's mesh and adds both ostia.
RenderScene to_render_scene(const pathology::Organ& organ);

//! Refreshes positions only (same topology), e.g. from a deformed physics snapshot each frame.
void update_positions(RenderScene& scene, const pathology::TriangleMesh& mesh);

}  // namespace hysim::engine
