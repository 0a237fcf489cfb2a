#include "engine/probe_site.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "pathology/mesh_query.hpp"
#include "pathology/uterus.hpp"

namespace hysim::engine {

std::optional<ProbeSite> probe_site(const SessionScene& scene, const SceneTarget& target, pathology::Tissue tissue,
                                    double wanted_room_m) {
  const auto& mesh = scene.mesh;
  const double axis_norm = target.outward.norm();
  if (!(axis_norm > 0.0) || mesh.tissue.size() != mesh.vertex_count()) return std::nullopt;
  const Vec3 axis = target.outward / axis_norm;

  // Unit vertex normals (the mesh is outward: out of the tissue, into the cavity).
  const std::vector<Vec3> normal = pathology::vertex_normals(mesh);
  // The pathology's height below its tip along the axis, over its labelled vertices.
  double height = 0.0;
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v)
    if (mesh.tissue[v] == tissue) height = std::max(height, (target.position_m - mesh.vertices_m[v]).dot(axis));

  const pathology::MeshQuery query(mesh);
  std::optional<ProbeSite> best;
  const auto better = [&](const ProbeSite& a, const ProbeSite& b) {
    const bool a_fits = a.room_m >= wanted_room_m, b_fits = b.room_m >= wanted_room_m;
    if (a_fits != b_fits) return a_fits;
    if (a_fits) return a.axis_angle_deg < b.axis_angle_deg;
    return a.room_m > b.room_m;
  };
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    if (mesh.tissue[v] != tissue || normal[v].squaredNorm() == 0.0) continue;
    if ((target.position_m - mesh.vertices_m[v]).dot(axis) > 0.5 * height) continue;
    const Vec3& n = normal[v];
    // Room: the first surface the normal ray meets (a small start offset skips the vertex's own fan).
    constexpr double start = 1.0e-6;  // [m]
    const auto hit = query.ray(mesh.vertices_m[v], n, start, 1.0);
    ProbeSite site;
    site.point_m = mesh.vertices_m[v];
    site.outward = n;
    site.room_m = hit ? hit->t : 1.0;
    site.axis_angle_deg = std::acos(std::clamp(n.dot(axis), -1.0, 1.0)) * 180.0 / std::numbers::pi;
    if (!best || better(site, *best)) best = site;
  }
  return best;
}

}  // namespace hysim::engine
