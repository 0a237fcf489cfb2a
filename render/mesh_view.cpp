#include "render/mesh_view.hpp"

#include <cmath>
#include <cstddef>

namespace hysim::render {

std::string check_mesh_view(const MeshView& mesh) {
  if (mesh.positions_m.size() % 3 != 0) return "positions: size is not a multiple of 3";
  if (mesh.indices.size() % 3 != 0) return "indices: size is not a multiple of 3";
  const std::size_t n = mesh.vertex_count();
  if (!mesh.normals.empty() && mesh.normals.size() != 3 * n) return "normals: size differs from 3 per vertex";
  if (!mesh.tissue.empty() && mesh.tissue.size() != n) return "tissue: size differs from 1 per vertex";
  if (mesh.ostia.size() > kMaxOstia)
    return "ostia: " + std::to_string(mesh.ostia.size()) + " given, at most " + std::to_string(kMaxOstia);
  for (const Ostium& o : mesh.ostia)
    if (!std::isfinite(o.centre_m[0]) || !std::isfinite(o.centre_m[1]) || !std::isfinite(o.centre_m[2]) ||
        !(o.radius_m > 0.0f && o.radius_m < 0.02f))
      return "ostia: centre must be finite and radius in (0, 20) mm";
  if (mesh.blobs.size() > kMaxBlobs)
    return "blobs: " + std::to_string(mesh.blobs.size()) + " given, at most " + std::to_string(kMaxBlobs);
  for (const Blob& b : mesh.blobs)
    if (!std::isfinite(b.centre_m[0]) || !std::isfinite(b.centre_m[1]) || !std::isfinite(b.centre_m[2]) ||
        !(b.radius_m > 0.0f && b.radius_m < 0.02f) || static_cast<std::size_t>(b.tissue) >= kTissueCount)
      return "blobs: centre must be finite, radius in (0, 20) mm and the tissue known";
  for (const float p : mesh.positions_m)
    if (!std::isfinite(p)) return "positions: not finite";
  for (std::size_t i = 0; i < mesh.indices.size(); ++i)
    if (mesh.indices[i] >= n)
      return "indices[" + std::to_string(i) + "] = " + std::to_string(mesh.indices[i]) + ": out of range [0, " +
             std::to_string(n) + ")";
  return {};
}

}  // namespace hysim::render
