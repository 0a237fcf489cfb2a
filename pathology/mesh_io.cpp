#include "pathology/mesh_io.hpp"

// OpenMesh's property containers trip GCC 12's -Wmaybe-uninitialized (a false positive in
// third-party templates instantiated here).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include <unistd.h>
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>
#include <algorithm>
#include <array>
#include <atomic>
#include <cctype>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "base/number.hpp"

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

// A unique temporary name beside the target, with the target's extension (OpenMesh picks the
// writer by extension).
std::filesystem::path temporary_path(const std::filesystem::path& target) {
  static std::atomic<unsigned> counter{0};
  std::string name = ".";  // built with += : GCC 12 warns falsely on "literal" + string&& at -O2
  name += target.stem().string();
  name += ".tmp-";
  name += std::to_string(::getpid());
  name += "-";
  name += std::to_string(counter.fetch_add(1));
  name += target.extension().string();
  return target.parent_path() / name;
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
  // Write beside the target, then rename: readers never see a partial file.
  const auto temporary = temporary_path(path);
  bool written = false;
  try {
    written = OpenMesh::IO::write_mesh(om, temporary.string(), options, 9);
  } catch (const std::exception&) {
    written = false;
  }
  std::error_code ec;
  if (!written) {
    std::filesystem::remove(temporary, ec);
    return fail(quoted(path) + ": cannot write the file (is the folder missing or read-only?)");
  }
  std::filesystem::rename(temporary, path, ec);
  if (ec) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    return fail(quoted(path) + ": cannot move the written file into place: " + ec.message());
  }
  return Status::ok();
}

namespace {

// OpenMesh reads an OBJ face with an index of 0, a negative (relative) index or one past the
// vertices as a missing face, and an OFF file shorter than its header's counts as a smaller
// mesh: both then fail later as "mesh is open". These checks name the line and the index first.
Status check_obj_indices(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::uint64_t vertices = 0, number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.size() > 1 && line[0] == 'v' && (line[1] == ' ' || line[1] == '\t')) ++vertices;
    if (line.size() < 2 || line[0] != 'f' || (line[1] != ' ' && line[1] != '\t')) continue;
    std::istringstream words(line.substr(2));
    for (std::string word; words >> word;) {
      const std::string index = word.substr(0, word.find('/'));
      const auto r = base::parse_signed(index);
      const std::string where = quoted(path) + ":" + std::to_string(number) + ": face index '" + index + "'";
      const std::string allowed = " (allowed: 1 to " + std::to_string(vertices) + ", the vertices defined above)";
      if (!r) return fail(where + " " + std::string(base::describe(r.problem)) + allowed);
      if (r.value == 0) return fail(where + " is 0: OBJ indices start at 1" + allowed);
      if (r.value < 0) return fail(where + " is relative (negative), which is not read" + allowed);
      if (static_cast<std::uint64_t>(r.value) > vertices) return fail(where + " is past the last vertex" + allowed);
    }
  }
  return Status::ok();
}

Status check_off_counts(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<std::string> tokens;  // header and counts only: the first non-comment words
  std::string line;
  std::uint64_t lines_after = 0, number = 0, counts_line = 0;
  std::uint64_t nv = 0, nf = 0;
  bool have_counts = false;
  while (std::getline(in, line)) {
    ++number;
    const std::string body = line.substr(0, line.find('#'));
    if (body.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (!have_counts) {
      if (body.find("BINARY") != std::string::npos) return Status::ok();  // counts are checked by the reader
      std::istringstream words(body);
      for (std::string w; words >> w;) tokens.push_back(w);
      if (!tokens.empty() && tokens[0].find("OFF") != std::string::npos) tokens.erase(tokens.begin());
      if (tokens.size() >= 3) {
        const auto v = base::parse_unsigned(tokens[0]), f = base::parse_unsigned(tokens[1]);
        if (!v || !f)
          return fail(quoted(path) + ":" + std::to_string(number) + ": the counts '" + tokens[0] + " " + tokens[1] +
                      "' are not whole numbers (allowed: VERTICES FACES EDGES after the OFF header)");
        nv = v.value, nf = f.value, have_counts = true, counts_line = number;
      }
      continue;
    }
    ++lines_after;
  }
  if (have_counts && lines_after < nv + nf)
    return fail(quoted(path) + ":" + std::to_string(counts_line) + ": the header counts " + std::to_string(nv) +
                " vertices and " + std::to_string(nf) + " faces, but the file has " + std::to_string(lines_after) +
                " lines of them (allowed: a complete OFF file)");
  return Status::ok();
}

// A binary STL states its triangle count in bytes 80-83 and is exactly 84 + 50 per triangle long;
// an ASCII one starts with "solid" (some binary writers put "solid" in the header too, so the size
// decides). An ASCII PLY's header counts its vertices and faces, one line each after end_header.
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

Status check_ply_counts(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::uint64_t expected = 0, number = 0, after = 0;
  bool ascii = false, header = true;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (header) {
      std::istringstream words(line);
      std::string w, kind, count;
      words >> w;
      if (w == "format") {
        words >> kind;
        ascii = kind == "ascii";
        if (!ascii) return Status::ok();  // binary: OpenMesh reads it by the counts and fails short
      } else if (w == "element") {
        words >> kind >> count;
        const auto n = base::parse_unsigned(count);
        if (!n)
          return fail(quoted(path) + ":" + std::to_string(number) + ": element " + kind + " count '" + count + "' " +
                      std::string(base::describe(n.problem)) + " (allowed: a whole number)");
        expected += n.value;
      } else if (w == "end_header") {
        header = false;
      }
      continue;
    }
    if (line.find_first_not_of(" \t") != std::string::npos) ++after;
  }
  if (ascii && !header && after < expected)
    return fail(quoted(path) + ": the header counts " + std::to_string(expected) +
                " vertex and face lines, the file has " + std::to_string(after) + " (allowed: a complete PLY file)");
  return Status::ok();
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
  if (*format == MeshFormat::obj)
    if (auto s = check_obj_indices(path); !s) return s.error();
  if (*format == MeshFormat::off)
    if (auto s = check_off_counts(path); !s) return s.error();
  if (*format == MeshFormat::stl)
    if (auto s = check_stl_count(path, bytes); !s) return s.error();
  if (*format == MeshFormat::ply)
    if (auto s = check_ply_counts(path); !s) return s.error();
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
