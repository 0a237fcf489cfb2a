// Mesh files: round trips in every format (mm on disk, m in memory), PLY tissue labels, atomic
// writes, deterministic bytes, and read errors that name the file and the problem.
#include "pathology/mesh_io.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "pathology/designer.hpp"
#include "pathology/mesh_check.hpp"

namespace hysim::pathology {
namespace {

namespace fs = std::filesystem;

class MeshIo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("hysim_mesh_io_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::size_t files_in_dir() const {
    return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()));
  }
  static std::string bytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }
  fs::path dir_;
};

Pathology sample(std::uint64_t seed = 3) {
  PathologyParams p;
  p.type = PathologyType::polyp;
  p.seed = seed;
  auto r = generate(p);
  EXPECT_TRUE(r.has_value());
  return *r;
}

TEST_F(MeshIo, RoundTripEveryFormatInMillimetres) {
  const TriangleMesh mesh = capped_surface(sample());
  for (const char* ext : {".ply", ".obj", ".off", ".stl", ".PLY"}) {
    const fs::path file = dir_ / (std::string("m") + ext);
    ASSERT_TRUE(write_mesh(file, mesh).has_value()) << ext;
    auto back = read_mesh(file);
    ASSERT_TRUE(back.has_value()) << ext << ": " << back.error().message;
    EXPECT_EQ(back->vertex_count(), mesh.vertex_count()) << ext;
    ASSERT_EQ(back->triangle_count(), mesh.triangle_count()) << ext;
    const MeshReport report = check_mesh(*back);
    EXPECT_TRUE(report.closed_oriented_manifold()) << ext << ": " << report.summary();
    EXPECT_NEAR(enclosed_volume_m3(*back), enclosed_volume_m3(mesh), 1e-4 * enclosed_volume_m3(mesh)) << ext;
    if (std::string(ext) != ".stl") {  // STL has no shared vertices: OpenMesh re-merges them in its own order
      for (std::size_t v = 0; v < mesh.vertex_count(); ++v)
        EXPECT_NEAR((back->vertices_m[v] - mesh.vertices_m[v]).norm(), 0.0, 1e-8) << ext;  // float in mm
      EXPECT_EQ(back->triangles, mesh.triangles) << ext;
    }
  }
  // Coordinates on disk are millimetres: the OFF text holds the tip height in mm.
  const fs::path off = dir_ / "m.off";
  double height_mm = 0;
  std::ifstream in(off);
  std::string magic;
  std::size_t nv = 0, nf = 0, ne = 0;
  in >> magic >> nv >> nf >> ne;
  for (std::size_t v = 0; v < nv; ++v) {
    double x, y, z;
    in >> x >> y >> z;
    height_mm = std::max(height_mm, z);
  }
  EXPECT_EQ(magic, "OFF");
  double height_m = 0;
  for (const Vec3& v : mesh.vertices_m) height_m = std::max(height_m, v.z());
  EXPECT_NEAR(height_mm, height_m * 1e3, 1e-4);
}

TEST_F(MeshIo, PlyKeepsTissueLabels) {
  TriangleMesh mesh = sample().surface;
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) mesh.tissue[v] = static_cast<Tissue>(v % 4);
  const fs::path file = dir_ / "labels.ply";
  ASSERT_TRUE(write_mesh(file, mesh).has_value());
  EXPECT_NE(bytes(file).find("property uchar tissue"), std::string::npos);
  auto back = read_mesh(file);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->tissue, mesh.tissue);
  // No labels: no property, and none read back.
  mesh.tissue.clear();
  ASSERT_TRUE(write_mesh(file, mesh).has_value());
  EXPECT_EQ(bytes(file).find("tissue"), std::string::npos);
  EXPECT_TRUE(read_mesh(file)->tissue.empty());
}

TEST_F(MeshIo, SameMeshSameBytes) {
  for (const char* ext : {".ply", ".obj", ".off", ".stl"}) {
    const fs::path a = dir_ / (std::string("a") + ext), b = dir_ / (std::string("b") + ext);
    ASSERT_TRUE(write_mesh(a, sample(9).surface).has_value());
    ASSERT_TRUE(write_mesh(b, sample(9).surface).has_value());
    EXPECT_EQ(bytes(a), bytes(b)) << ext;
    ASSERT_TRUE(write_mesh(b, sample(10).surface).has_value());
    EXPECT_NE(bytes(a), bytes(b)) << ext;
  }
}

TEST_F(MeshIo, WritesAreAtomicAndFailuresLeaveNothing) {
  const TriangleMesh mesh = sample().surface;
  const fs::path file = dir_ / "out.ply";
  ASSERT_TRUE(write_mesh(file, mesh).has_value());
  EXPECT_EQ(files_in_dir(), 1u);  // no temporary left
  const std::string before = bytes(file);
  // A failing write leaves the old file untouched and no temporary.
  TriangleMesh bad = mesh;
  bad.vertices_m[5].x() = std::numeric_limits<double>::quiet_NaN();
  const Status s = write_mesh(file, bad);
  ASSERT_FALSE(s.has_value());
  EXPECT_NE(s.error().message.find("out.ply"), std::string::npos);
  EXPECT_EQ(bytes(file), before);
  EXPECT_EQ(files_in_dir(), 1u);
  // Missing folder, unknown extension, index out of range.
  EXPECT_FALSE(write_mesh(dir_ / "missing" / "x.ply", mesh).has_value());
  EXPECT_FALSE(write_mesh(dir_ / "x.vtk", mesh).has_value());
  bad = mesh;
  bad.triangles[0][1] = 1u << 30;
  EXPECT_FALSE(write_mesh(dir_ / "y.ply", bad).has_value());
  EXPECT_EQ(files_in_dir(), 1u);
}

TEST_F(MeshIo, ReadErrorsNameTheFileAndTheProblem) {
  auto expect_error = [](const fs::path& p, const std::string& what) {
    auto r = read_mesh(p);
    ASSERT_FALSE(r.has_value()) << p;
    EXPECT_NE(r.error().message.find(p.filename().string()), std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find(what), std::string::npos) << r.error().message;
  };
  expect_error(dir_ / "nothing.ply", "no such file");
  expect_error(dir_ / "mesh.xyz", "unsupported");
  std::ofstream(dir_ / "empty.obj").close();
  expect_error(dir_ / "empty.obj", "empty");
  std::ofstream(dir_ / "garbage.ply") << "this is not a ply file\n";
  expect_error(dir_ / "garbage.ply", "does not start with 'ply'");
  std::ofstream(dir_ / "novert.off") << "OFF\n0 0 0\n";
  auto r = read_mesh(dir_ / "novert.off");
  EXPECT_FALSE(r.has_value());
  // A tissue label outside the materials, in binary PLY (what write_mesh produces).
  {
    std::ofstream out(dir_ / "label.ply", std::ios::binary);
    out << "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
           "property float z\nproperty uchar tissue\nelement face 1\nproperty list uchar int vertex_indices\n"
           "end_header\n";
    const float corners[3][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    const unsigned char labels[3] = {1, 9, 2};
    for (int v = 0; v < 3; ++v) {
      out.write(reinterpret_cast<const char*>(corners[v]), sizeof corners[v]);
      out.write(reinterpret_cast<const char*>(&labels[v]), 1);
    }
    const unsigned char count = 3;
    const std::int32_t face[3] = {0, 1, 2};
    out.write(reinterpret_cast<const char*>(&count), 1);
    out.write(reinterpret_cast<const char*>(face), sizeof face);
  }
  expect_error(dir_ / "label.ply", "tissue label 9");
  fs::create_directories(dir_ / "folder.ply");
  expect_error(dir_ / "folder.ply", "not a regular file");
}

// The PLY body is walked as the header declares it before OpenMesh reads it: OpenMesh trusts a
// list's length and pushes that many corners (the fuzzer's face of 31111111111111111 corners ran
// it out of memory).
TEST_F(MeshIo, PlyBodiesAreCheckedAgainstTheirHeader) {
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 4\nproperty list uchar int vertex_indices\nend_header\n";
  const std::string vertices = "0 0 0\n80 0 0\n0 50 0\n0 0 50\n";
  const auto expect_error = [&](const std::string& name, const std::string& body, const std::string& what) {
    std::ofstream(dir_ / name, std::ios::binary) << head << vertices << body;
    auto r = read_mesh(dir_ / name);
    ASSERT_FALSE(r.has_value()) << name;
    EXPECT_NE(r.error().message.find(name + "':"), std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find(what), std::string::npos) << r.error().message;
  };
  expect_error("long.ply", "3 0 1 3\n31111111111111111 0 3 2\n3 1 2 3\n3 0 2 1\n",
               "ply':15: face 1: 'vertex_indices' has length '31111111111111111' (allowed: 0 to 255");
  expect_error("short_line.ply", "3 0 1 3\n3 0 3\n3 1 2 3\n3 0 2 1\n", "ply':15: face 1: the line ends before");
  expect_error("extra.ply", "3 0 1 3\n3 0 3 2 1\n3 1 2 3\n3 0 2 1\n", "the line has 5 values, the header declares 4");
  expect_error("word.ply", "3 0 1 3\n3 0 x 2\n3 1 2 3\n3 0 2 1\n", "'vertex_indices' value 'x' is not an integer");
  expect_error("corner.ply", "3 0 1 3\n3 0 4 2\n3 1 2 3\n3 0 2 1\n", "corner '4' is not a vertex (allowed: 0 to 3)");
  expect_error("few.ply", "3 0 1 3\n", "the header counts 8 vertex and face lines, the file has 5");
  std::ofstream(dir_ / "coord.ply", std::ios::binary) << head << "0 0 0\n80 0 nan\n";
  auto r = read_mesh(dir_ / "coord.ply");
  ASSERT_FALSE(r.has_value());
  EXPECT_NE(r.error().message.find("coord.ply':11: vertex 1: 'z' value 'nan' is not a finite number"),
            std::string::npos)
      << r.error().message;

  // Binary: a list length beyond the allowed, and a file that ends inside an element.
  const auto binary = [&](const std::string& name, std::uint32_t corners, bool truncate) {
    const bool uchar = corners < 256;
    std::ofstream out(dir_ / name, std::ios::binary);
    out << "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
           "property float z\nelement face 1\nproperty list "
        << (uchar ? "uchar" : "uint") << " int vertex_indices\nend_header\n";
    const float xyz[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    out.write(reinterpret_cast<const char*>(xyz), sizeof xyz);
    const auto count = static_cast<unsigned char>(corners);
    if (uchar)
      out.write(reinterpret_cast<const char*>(&count), 1);
    else
      out.write(reinterpret_cast<const char*>(&corners), sizeof corners);
    const std::int32_t face[3] = {0, 1, 2};
    out.write(reinterpret_cast<const char*>(face), truncate ? 8 : sizeof face);
  };
  binary("huge.ply", 0x7fffffffu, false);
  r = read_mesh(dir_ / "huge.ply");
  ASSERT_FALSE(r.has_value());
  EXPECT_NE(r.error().message.find("face 0's 'vertex_indices' has length 2147483647 (allowed: 0 to 255)"),
            std::string::npos)
      << r.error().message;
  binary("cut.ply", 3, true);
  r = read_mesh(dir_ / "cut.ply");
  ASSERT_FALSE(r.has_value());
  EXPECT_NE(r.error().message.find("the file ends inside face 0's 'vertex_indices'"), std::string::npos)
      << r.error().message;
  binary("whole.ply", 3, false);
  r = read_mesh(dir_ / "whole.ply");
  ASSERT_TRUE(r.has_value()) << r.error().message;
  EXPECT_EQ(r->triangles.size(), 1u);
}

}  // namespace
}  // namespace hysim::pathology
