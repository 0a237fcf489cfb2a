#include "pathology/mesh_io.hpp"

// OpenMesh's property containers trip GCC 12's -Wmaybe-uninitialized (a false positive in
// third-party templates instantiated here).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "base/number.hpp"
#include "base/output_files.hpp"
#include "pathology/ply_check.hpp"

namespace hysim::pathology {

namespace {

struct DoubleTraits : OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
};
using OmMesh = OpenMesh::TriMesh_ArrayKernelT<DoubleTraits>;

constexpr double kMmPerM = 1000.0;
constexpr const char* kTissueProperty = "tissue";

// OpenMesh reports problems on its own streams; hysim reports them as values instead.
void silence_openmesh() {
  omerr().disable();
  omlog().disable();
  omout().disable();
}

std::string quoted(const std::filesystem::path& path) {
  std::string out = "'";  // built with += : GCC 12 warns falsely on "literal" + string&& at -O2
  out += path.string();
  out += "'";
  return out;
}

std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// The whitespace-separated words of a text mesh line, '#' comments dropped.
std::vector<std::string> words_of(const std::string& line) {
  std::istringstream in(line.substr(0, line.find('#')));
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

}  // namespace

Expected<MeshFormat> mesh_format_from_path(const std::filesystem::path& path) {
  const std::string ext = lower_extension(path);
  if (ext == ".ply") return MeshFormat::ply;
  if (ext == ".obj") return MeshFormat::obj;
  if (ext == ".off") return MeshFormat::off;
  if (ext == ".stl") return MeshFormat::stl;
  return fail(quoted(path) + ": unsupported mesh file extension '" + ext + "' (use .ply, .obj, .off or .stl)");
}

Status write_mesh(const std::filesystem::path& path, const TriangleMesh& mesh) {
  silence_openmesh();
  auto format = mesh_format_from_path(path);
  if (!format) return format.error();
  if (!mesh.tissue.empty() && mesh.tissue.size() != mesh.vertices_m.size())
    return fail(quoted(path) + ": mesh has " + std::to_string(mesh.tissue.size()) + " tissue labels for " +
                std::to_string(mesh.vertices_m.size()) + " vertices");
  // Build the OpenMesh copy in millimetres.
  OmMesh om;
  om.reserve(mesh.vertices_m.size(), 3 * mesh.triangles.size(), mesh.triangles.size());
  std::vector<OmMesh::VertexHandle> handles;
  handles.reserve(mesh.vertices_m.size());
  for (const Vec3& v : mesh.vertices_m) {
    if (!v.allFinite()) return fail(quoted(path) + ": refusing to write a vertex with a non-finite coordinate");
    handles.push_back(om.add_vertex(OmMesh::Point(v.x() * kMmPerM, v.y() * kMmPerM, v.z() * kMmPerM)));
  }
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const Triangle& t = mesh.triangles[f];
    for (auto index : t)
      if (index >= handles.size())
        return fail(quoted(path) + ": triangle " + std::to_string(f) + " names vertex " + std::to_string(index) +
                    " of " + std::to_string(handles.size()));
    if (!om.add_face(handles[t[0]], handles[t[1]], handles[t[2]]).is_valid())
      return fail(quoted(path) + ": triangle " + std::to_string(f) + " makes the mesh non-manifold");
  }
  OpenMesh::IO::Options options = OpenMesh::IO::Options::Default;
  OpenMesh::VPropHandleT<unsigned char> tissue;
  if (*format == MeshFormat::ply || *format == MeshFormat::stl) options += OpenMesh::IO::Options::Binary;
  if (*format == MeshFormat::ply) options += OpenMesh::IO::Options::LSB;
  if (*format == MeshFormat::ply && !mesh.tissue.empty()) {
    om.add_property(tissue, kTissueProperty);
    om.property(tissue).set_persistent(true);
    for (std::size_t i = 0; i < handles.size(); ++i)
      om.property(tissue, handles[i]) = static_cast<unsigned char>(mesh.tissue[i]);
    options += OpenMesh::IO::Options::Custom;
  }
  // Write beside the target, then rename: readers never see a partial file. The temporary keeps
  // the extension, by which OpenMesh picks the writer.
  base::OutputSet output;
  const auto temporary = output.stage(path);
  bool written = false;
  try {
    written = OpenMesh::IO::write_mesh(om, temporary.string(), options, 9);
  } catch (const std::exception&) {
    written = false;
  }
  if (!written) return fail(quoted(path) + ": cannot write the file (is the folder missing or read-only?)");
  if (const auto error = output.commit()) return fail(*error);
  return Status::ok();
}

namespace {

// OpenMesh reads an OBJ face with an index of 0, a negative (relative) index or one past the
// vertices as a missing face, and an OFF file shorter than its header's counts as a smaller
// mesh: both then fail later as "mesh is open". These checks name the line and the index first.
Status read_obj(const std::filesystem::path& path, TriangleMesh& mesh) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::uint64_t counts[3] = {0, 0, 0};  // v, vt, vn lines so far
  std::uint64_t number = 0;
  const char* kNames[3] = {"vertex", "texture coordinate", "normal"};
  while (std::getline(in, line)) {
    ++number;
    std::vector<std::string> w = words_of(line);
    if (w.empty()) continue;
    const std::string at = quoted(path) + ":" + std::to_string(number) + ": ";
    if (w[0] == "v" || w[0] == "vt" || w[0] == "vn") {
      const std::size_t need = w[0] == "vt" ? 1 : 3;
      if (w.size() < need + 1) return fail(at + "'" + w[0] + "' needs " + std::to_string(need) + " coordinates");
      double xyz[3] = {0, 0, 0};
      for (std::size_t k = 1; k <= need; ++k) {
        const auto r = base::parse_real(w[k]);
        if (!r)
          return fail(at + "coordinate '" + w[k] + "' " + std::string(base::describe(r.problem)) +
                      " (allowed: a finite decimal number)");
        xyz[k - 1] = r.value;
      }
      if (w[0] == "v") mesh.vertices_m.emplace_back(xyz[0] / kMmPerM, xyz[1] / kMmPerM, xyz[2] / kMmPerM);
      ++counts[w[0] == "v" ? 0 : w[0] == "vt" ? 1 : 2];
      continue;
    }
    if (w[0] != "f") continue;
    if (w.size() != 4)
      return fail(at + "face " + std::to_string(mesh.triangles.size()) + " has " + std::to_string(w.size() - 1) +
                  " vertices: it is not a triangle (allowed: f i j k)");
    Triangle tri{};
    for (std::size_t t = 1; t < w.size(); ++t) {
      // i, i/j, i//k or i/j/k: each part an index into what was defined above.
      std::size_t start = 0;
      for (int part = 0; part < 3; ++part) {
        const std::size_t slash = std::min(w[t].find('/', start), w[t].size());
        const std::string index = w[t].substr(start, slash - start);
        const bool last = slash >= w[t].size();
        if (!(index.empty() && part > 0)) {
          const auto r = base::parse_signed(index);
          const std::string where = at + "face index '" + index + "'";
          const std::string allowed =
              " (allowed: 1 to " + std::to_string(counts[part]) + ", the " + kNames[part] + "s defined above)";
          if (!r) return fail(where + " " + std::string(base::describe(r.problem)) + allowed);
          if (r.value == 0) return fail(where + " is 0: OBJ indices start at 1" + allowed);
          if (r.value < 0) return fail(where + " is relative (negative), which is not read" + allowed);
          if (static_cast<std::uint64_t>(r.value) > counts[part])
            return fail(where + " is past the last " + kNames[part] + allowed);
          if (part == 0) tri[t - 1] = static_cast<std::uint32_t>(r.value - 1);
        }
        if (last) break;
        if (part == 2) return fail(at + "face vertex '" + w[t] + "' has more than three parts (allowed: i/j/k)");
        start = slash + 1;
      }
    }
    mesh.triangles.push_back(tri);
  }
  return Status::ok();
}

// An ASCII OFF file is checked line by line before OpenMesh reads it (OpenMesh trusts a face's
// vertex count and reserves it, and reads a short file as a smaller mesh): the OFF keyword, the
// counts "V F E", V vertex lines of three finite reals, F face lines "N i1 .. iN" with
// 3 <= N <= kMaxOffFaceVertices and every index below V.
constexpr std::uint64_t kMaxOffFaceVertices = 64;

Status read_off(const std::filesystem::path& path, TriangleMesh& mesh) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::uint64_t number = 0, counts_line = 0, nv = 0, nf = 0, vertices = 0, faces = 0;
  bool keyword = false, have_counts = false;
  const auto bad = [&](const std::string& what) {
    return fail(quoted(path) + ":" + std::to_string(number) + ": " + what +
                " (allowed: 'OFF', then 'VERTICES FACES EDGES', a line 'x y z' per vertex and 'N i1 ... iN' per "
                "face, 3 <= N <= " +
                std::to_string(kMaxOffFaceVertices) + ", indices from 0)");
  };
  while (std::getline(in, line)) {
    ++number;
    std::vector<std::string> w = words_of(line);
    if (w.empty()) continue;
    if (!keyword) {
      if (w[0] != "OFF") return bad("the file does not start with 'OFF'");
      if (w.size() > 1 && w[1] == "BINARY") return bad("binary OFF is not read");
      keyword = true;
      w.erase(w.begin());
      if (w.empty()) continue;
    }
    if (!have_counts) {
      if (w.size() != 3) return bad("the counts line has " + std::to_string(w.size()) + " values");
      const auto v = base::parse_unsigned(w[0]), f = base::parse_unsigned(w[1]), e = base::parse_unsigned(w[2]);
      if (!v || !f || !e) return bad("the counts '" + w[0] + " " + w[1] + " " + w[2] + "' are not whole numbers");
      nv = v.value, nf = f.value, have_counts = true, counts_line = number;
      continue;
    }
    if (vertices < nv) {
      if (w.size() < 3) return bad("vertex " + std::to_string(vertices) + " has fewer than 3 coordinates");
      double xyz[3] = {0, 0, 0};
      for (std::size_t k = 0; k < 3; ++k) {
        const auto r = base::parse_real(w[k]);
        if (!r) return bad("vertex coordinate '" + w[k] + "' " + std::string(base::describe(r.problem)));
        xyz[k] = r.value;
      }
      mesh.vertices_m.emplace_back(xyz[0] / kMmPerM, xyz[1] / kMmPerM, xyz[2] / kMmPerM);
      ++vertices;
      continue;
    }
    if (faces < nf) {
      const auto n = base::parse_unsigned(w[0], 3, kMaxOffFaceVertices);
      if (!n || w.size() < n.value + 1)
        return bad("face " + std::to_string(faces) + " vertex count '" + w[0] + "' is not 3 to " +
                   std::to_string(kMaxOffFaceVertices) + " followed by that many indices");
      if (n.value != 3)
        return bad("face " + std::to_string(faces) + " has " + w[0] + " vertices: it is not a triangle");
      Triangle tri{};
      for (std::uint64_t k = 1; k <= n.value; ++k) {
        const auto i = base::parse_unsigned(w[k], 0, nv == 0 ? 0 : nv - 1);
        if (!i || nv == 0)
          return bad("face " + std::to_string(faces) + " index '" + w[k] + "' is not a vertex 0 to " +
                     std::to_string(nv == 0 ? 0 : nv - 1));
        tri[k - 1] = static_cast<std::uint32_t>(i.value);
      }
      mesh.triangles.push_back(tri);
      ++faces;
      continue;
    }
  }
  if (!have_counts) return bad("the file has no counts line");
  if (vertices < nv || faces < nf) {
    number = counts_line;
    return bad("the header counts " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
               " faces, but the file has " + std::to_string(vertices) + " and " + std::to_string(faces));
  }
  return Status::ok();
}

// A binary STL states its triangle count in bytes 80-83 and is exactly 84 + 50 per triangle long;
// an ASCII one starts with "solid" (some binary writers put "solid" in the header too, so the size
// decides).
Status check_stl_count(const std::filesystem::path& path, std::uintmax_t bytes) {
  std::ifstream in(path, std::ios::binary);
  std::array<unsigned char, 84> head{};
  in.read(reinterpret_cast<char*>(head.data()), head.size());
  const bool ascii = std::string(reinterpret_cast<const char*>(head.data()), 5) == "solid";
  if (in.gcount() < 84) {
    if (ascii) return Status::ok();
    return fail(quoted(path) + ": a binary STL needs an 84-byte header, the file has " + std::to_string(bytes) +
                " bytes");
  }
  std::uint64_t count = 0;
  for (int i = 0; i < 4; ++i) count |= static_cast<std::uint64_t>(head[80 + i]) << (8 * i);
  if (84 + 50 * count == bytes || ascii) return Status::ok();
  return fail(quoted(path) + ": the binary STL header counts " + std::to_string(count) + " triangles (" +
              std::to_string(84 + 50 * count) + " bytes), but the file has " + std::to_string(bytes) +
              " bytes (allowed: a complete STL file)");
}

}  // namespace

Expected<TriangleMesh> read_mesh(const std::filesystem::path& path) {
  silence_openmesh();
  auto format = mesh_format_from_path(path);
  if (!format) return format.error();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return fail(quoted(path) + ": no such file");
  if (!std::filesystem::is_regular_file(path, ec)) return fail(quoted(path) + ": not a regular file");
  const auto bytes = std::filesystem::file_size(path, ec);
  if (bytes == 0) return fail(quoted(path) + ": the file is empty");
  if (bytes > kMaxMeshBytes)
    return fail(quoted(path) + ": the file is " + std::to_string(bytes) + " bytes (allowed: at most " +
                std::to_string(kMaxMeshBytes) + ")");
  // OBJ and OFF are read here, every line checked; OpenMesh 9's readers of them hang, assert or
  // reserve unchecked counts on hostile files. PLY (header and body checked first, pathology/ply_check.hpp) and STL go
  // to OpenMesh.
  if (*format == MeshFormat::obj || *format == MeshFormat::off) {
    TriangleMesh mesh;
    if (auto s = *format == MeshFormat::obj ? read_obj(path, mesh) : read_off(path, mesh); !s) return s.error();
    if (mesh.vertices_m.empty()) return fail(quoted(path) + ": the mesh has no vertices");
    if (mesh.triangles.empty()) return fail(quoted(path) + ": the mesh has no faces");
    return mesh;
  }
  if (*format == MeshFormat::stl)
    if (auto s = check_stl_count(path, bytes); !s) return s.error();
  if (*format == MeshFormat::ply)
    if (auto s = check_ply_file(path); !s) return s.error();
  OmMesh om;
  OpenMesh::IO::Options options = OpenMesh::IO::Options::Custom;
  bool read = false;
  try {
    read = OpenMesh::IO::read_mesh(om, path.string(), options);
  } catch (const std::exception&) {
    read = false;
  }
  if (!read) return fail(quoted(path) + ": cannot parse the file as " + lower_extension(path).substr(1) + " mesh");
  if (om.n_vertices() == 0) return fail(quoted(path) + ": the mesh has no vertices");
  if (om.n_faces() == 0) return fail(quoted(path) + ": the mesh has no faces");
  TriangleMesh mesh;
  mesh.vertices_m.reserve(om.n_vertices());
  for (auto v : om.vertices()) {
    const auto& p = om.point(v);
    const Vec3 position(p[0] / kMmPerM, p[1] / kMmPerM, p[2] / kMmPerM);
    if (!position.allFinite())
      return fail(quoted(path) + ": vertex " + std::to_string(v.idx()) + " has a non-finite coordinate");
    mesh.vertices_m.push_back(position);
  }
  mesh.triangles.reserve(om.n_faces());
  for (auto f : om.faces()) {
    Triangle t{};
    int k = 0;
    for (auto v : om.fv_range(f)) {
      if (k < 3) t[static_cast<std::size_t>(k)] = static_cast<std::uint32_t>(v.idx());
      ++k;
    }
    if (k != 3) return fail(quoted(path) + ": face " + std::to_string(f.idx()) + " is not a triangle");
    mesh.triangles.push_back(t);
  }
  OpenMesh::VPropHandleT<unsigned char> tissue;
  if (om.get_property_handle(tissue, kTissueProperty)) {
    mesh.tissue.reserve(om.n_vertices());
    for (auto v : om.vertices()) {
      const unsigned label = om.property(tissue, v);
      if (label >= physics::kMaterialCount)
        return fail(quoted(path) + ": vertex " + std::to_string(v.idx()) + " has tissue label " +
                    std::to_string(label) + ", allowed 0.." + std::to_string(physics::kMaterialCount - 1));
      mesh.tissue.push_back(static_cast<Tissue>(label));
    }
  }
  return mesh;
}

}  // namespace hysim::pathology
