// The plain mesh the renderer draws: borrowed arrays, no physics types (render never includes them).
#pragma once

#include <cstdint>
#include <span>
#include <string>

namespace hysim::render {

//! Tissue label per vertex; selects colour and shading.
enum class Tissue : std::uint8_t { endometrium, myometrium, myoma, polyp, instrument };

struct MeshView {
  std::span<const float> positions_m;    //!< [m] 3 per vertex, xyz interleaved
  std::span<const float> normals;        //!< unit, 3 per vertex (may be empty: renderer computes)
  std::span<const std::uint32_t> indices;  //!< 3 per triangle
  std::span<const Tissue> tissue;        //!< 1 per vertex (may be empty: all endometrium)

  std::size_t vertex_count() const { return positions_m.size() / 3; }
  std::size_t triangle_count() const { return indices.size() / 3; }
};

//! Empty when the view is consistent; otherwise what is wrong with it.
std::string check_mesh_view(const MeshView& mesh);

}  // namespace hysim::render
