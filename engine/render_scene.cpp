#include "engine/render_scene.hpp"

#include <cassert>

namespace hysim::engine {
namespace {

render::Tissue to_render(pathology::Tissue t) {
  switch (t) {
    case physics::Material::endometrium:
      return render::Tissue::endometrium;
    case physics::Material::myometrium:
      return render::Tissue::myometrium;
    case physics::Material::myoma:
      return render::Tissue::myoma;
    case physics::Material::polyp:
      return render::Tissue::polyp;
  }
  return render::Tissue::endometrium;
}

render::Ostium to_ostium(const pathology::Landmark& l) {
  render::Ostium o;
  for (int k = 0; k < 3; ++k) o.centre_m[k] = static_cast<float>(l.position_m[k]);
  o.radius_m = kOstiumRadiusM;
  return o;
}

}  // namespace

std::vector<std::uint32_t> triangle_indices(const pathology::TriangleMesh& mesh) {
  std::vector<std::uint32_t> out;
  out.reserve(3 * mesh.triangle_count());
  for (const auto& t : mesh.triangles) out.insert(out.end(), t.begin(), t.end());
  return out;
}

RenderScene to_render_scene(const pathology::TriangleMesh& mesh) {
  RenderScene s;
  update_positions(s, mesh);
  s.indices = triangle_indices(mesh);
  s.tissue.assign(mesh.vertex_count(), render::Tissue::endometrium);
  if (mesh.tissue.size() == mesh.vertex_count())
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) s.tissue[v] = to_render(mesh.tissue[v]);
  return s;
}

RenderScene to_render_scene(const pathology::Organ& organ) {
  RenderScene s = to_render_scene(organ.mesh);
  s.ostia = {to_ostium(organ.left_ostium), to_ostium(organ.right_ostium)};
  return s;
}

void update_positions(RenderScene& scene, const pathology::TriangleMesh& mesh) {
  scene.positions_m.resize(3 * mesh.vertex_count());
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v)
    for (int k = 0; k < 3; ++k) scene.positions_m[3 * v + k] = static_cast<float>(mesh.vertices_m[v][k]);
}

}  // namespace hysim::engine
