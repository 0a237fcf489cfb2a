#include "render/mesh_view.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace hysim::render {
namespace {

TEST(MeshView, AcceptsConsistentTriangle) {
  const std::vector<float> p{0, 0, 0, 1, 0, 0, 0, 1, 0};
  const std::vector<std::uint32_t> i{0, 1, 2};
  const MeshView mesh{.positions_m = p, .normals = {}, .indices = i, .tissue = {}};
  EXPECT_EQ(check_mesh_view(mesh), "");
  EXPECT_EQ(mesh.vertex_count(), 3u);
  EXPECT_EQ(mesh.triangle_count(), 1u);
}

TEST(MeshView, NamesWhatIsWrong) {
  const std::vector<float> p{0, 0, 0, 1, 0, 0, 0, 1, 0};
  const std::vector<std::uint32_t> bad{0, 1, 3};
  EXPECT_NE(check_mesh_view({.positions_m = p, .normals = {}, .indices = bad, .tissue = {}}).find("indices[2] = 3"),
            std::string::npos);
  const std::vector<float> nan{0, 0, NAN, 1, 0, 0, 0, 1, 0};
  const std::vector<std::uint32_t> ok{0, 1, 2};
  EXPECT_NE(check_mesh_view({.positions_m = nan, .normals = {}, .indices = ok, .tissue = {}}).find("not finite"),
            std::string::npos);
  const std::vector<Tissue> tissue{Tissue::polyp};
  EXPECT_NE(check_mesh_view({.positions_m = p, .normals = {}, .indices = ok, .tissue = tissue}).find("tissue"),
            std::string::npos);
}

}  // namespace
}  // namespace hysim::render
