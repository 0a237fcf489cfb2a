// Triangle mesh files (.ply, .obj, .off, .stl) through OpenMesh IO. Files hold millimetres, memory
// holds metres. PLY (binary little endian) carries a per-vertex uchar `tissue` property when the mesh
// has labels. Writes are atomic: a temporary file in the same folder is renamed over the target, so a
// failed write never leaves a partial file.
#pragma once

#include <cstdint>
#include <filesystem>

#include "base/expected.hpp"
#include "pathology/mesh.hpp"

namespace hysim::pathology {

enum class MeshFormat { ply, obj, off, stl };

//! The format named by the file's extension (case-insensitive); the error lists the supported ones.
Expected<MeshFormat> mesh_format_from_path(const std::filesystem::path& path);

//! Writes `mesh` ([m] -> [mm]); errors name the file and the reason. Tissue labels are kept in PLY only.
Status write_mesh(const std::filesystem::path& path, const TriangleMesh& mesh);

//! Reads a mesh ([mm] -> [m]); polygons are triangulated. Errors name the file and what is wrong
//! (missing, unknown extension, unparsable, empty, non-finite coordinates, bad tissue label).
//! Largest mesh file read [bytes].
inline constexpr std::uintmax_t kMaxMeshBytes = 1ull << 30;
Expected<TriangleMesh> read_mesh(const std::filesystem::path& path);

}  // namespace hysim::pathology
