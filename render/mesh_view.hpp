// The plain mesh the renderer draws: borrowed arrays, no physics types (render never includes them).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

namespace hysim::render {

//! Tissue label per vertex; selects colour and shading.
enum class Tissue : std::uint8_t { endometrium, myometrium, myoma, polyp, instrument };
inline constexpr std::size_t kTissueCount = 5;

//! A tubal ostium: the renderer draws a dark funnel-shaped opening around it on the cavity wall.
struct Ostium {
  float centre_m[3] = {0.0f, 0.0f, 0.0f};  //!< [m] centre of the opening, on the cavity surface
  float radius_m = 0.0015f;                //!< [m] radius of the dark opening (about 1-2 mm)
};

//! At most this many ostia are drawn (a uterus has two; check_mesh_view rejects more).
inline constexpr std::size_t kMaxOstia = 4;

//! A small free piece of tissue in the fluid (a resection chip), drawn as a sphere.
struct Blob {
  float centre_m[3] = {0.0f, 0.0f, 0.0f};  //!< [m]
  float radius_m = 0.001f;                 //!< [m] in (0, 20) mm
  Tissue tissue = Tissue::polyp;
};

//! At most this many blobs are drawn (check_mesh_view rejects more).
inline constexpr std::size_t kMaxBlobs = 1024;

struct MeshView {
  std::span<const float> positions_m;      //!< [m] 3 per vertex, xyz interleaved
  std::span<const float> normals;          //!< unit, 3 per vertex (may be empty: renderer computes)
  std::span<const std::uint32_t> indices;  //!< 3 per triangle
  std::span<const Tissue> tissue;          //!< 1 per vertex (may be empty: all endometrium)
  std::span<const Ostium> ostia{};         //!< landmarks drawn as dark openings (may be empty), <= kMaxOstia
  std::span<const Blob> blobs{};           //!< free pieces drawn as spheres (may be empty), <= kMaxBlobs

  std::size_t vertex_count() const { return positions_m.size() / 3; }
  std::size_t triangle_count() const { return indices.size() / 3; }
};

//! Empty when the view is consistent; otherwise what is wrong with it.
std::string check_mesh_view(const MeshView& mesh);

}  // namespace hysim::render
