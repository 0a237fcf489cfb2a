#include "engine/scene_setup.hpp"

#include <algorithm>
#include <cstdio>

#include "base/random.hpp"
#include "pathology/scene.hpp"
#include "physics/step.hpp"
#include "scenarios/pathology_params.hpp"

namespace hysim::engine {

CoarseCollision coarse_collision_surface(const pathology::TriangleMesh& mesh, const PathologySurface& surface) {
  CoarseCollision out;
  const std::uint32_t p = surface.ring_points;
  if (p < 8 || p % 2 != 0 || surface.count < 1 || (surface.count - 1) % p != 0) return out;
  const std::uint32_t rings = (surface.count - 1) / p;
  if (rings < 4 || surface.first + surface.count > mesh.vertex_count()) return out;
  std::vector<std::uint32_t> kept;  // coarse rings
  for (std::uint32_t r = 0; r < rings; r += 2) kept.push_back(r);
  if (kept.back() != rings - 1) kept.push_back(rings - 1);
  const auto at = [&](std::uint32_t ring, std::uint32_t i) { return surface.first + ring * p + (i % p); };
  const std::uint32_t tip = surface.first + surface.count - 1;
  const auto own = [&](std::uint32_t v) { return v >= surface.first && v < surface.first + surface.count; };
  const auto normal = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    return Vec3((mesh.vertices_m[b] - mesh.vertices_m[a]).cross(mesh.vertices_m[c] - mesh.vertices_m[a]));
  };
  // Area-weighted normals of the fine surface alone, per vertex.
  std::vector<Vec3> fine(surface.count, Vec3::Zero());
  for (const auto& t : mesh.triangles) {
    if (!own(t[0]) || !own(t[1]) || !own(t[2])) continue;
    const Vec3 n = normal(t[0], t[1], t[2]);
    for (const auto v : t) fine[v - surface.first] += n;
  }
  // Patches: a quad of two triangles between coarse rings (a triangle at the tip), with the fine
  // vertices it covers.
  struct Patch {
    std::vector<std::array<std::uint32_t, 3>> triangles;
    std::vector<std::uint32_t> covered;
  };
  std::vector<Patch> patches;
  for (std::size_t k = 0; k < kept.size(); ++k)
    for (std::uint32_t i = 0; i < p; i += 2) {
      Patch patch;
      const std::uint32_t r0 = kept[k], r1 = k + 1 < kept.size() ? kept[k + 1] : rings;
      if (k + 1 < kept.size()) {
        patch.triangles.push_back({at(r0, i), at(r0, i + 2), at(r1, i + 2)});
        patch.triangles.push_back({at(r0, i), at(r1, i + 2), at(r1, i)});
      } else {
        patch.triangles.push_back({at(r0, i), at(r0, i + 2), tip});
        patch.covered.push_back(tip);
      }
      for (std::uint32_t r = r0; r <= std::min(r1, rings - 1); ++r)
        for (std::uint32_t j = i; j <= i + 2; ++j) patch.covered.push_back(at(r, j));
      patches.push_back(std::move(patch));
    }
  // Orientation of the fine surface against the coarse one over the whole surface.
  double agree = 0.0;
  for (const auto& patch : patches)
    for (const auto& t : patch.triangles) {
      Vec3 n = Vec3::Zero();
      for (const auto v : t) n += fine[v - surface.first];
      agree += normal(t[0], t[1], t[2]).dot(n);
    }
  if (agree < 0.0)
    for (auto& patch : patches)
      for (auto& t : patch.triangles) std::swap(t[1], t[2]);
  // A patch whose coarse face turns more than 60 degrees from the fine surface it covers (a sharp
  // neck, a flared base) keeps its fine triangles instead.
  out.fine_vertex.assign(surface.count, 0);
  for (const auto& patch : patches) {
    Vec3 n = Vec3::Zero();
    for (const auto v : patch.covered) n += fine[v - surface.first];
    // The base band (rings 0-2) stays fine: the rim's flare or a myoma's overhang bends it most,
    // and the strip that joins it to the lining is fine too.
    bool follows = n.norm() > 0.0 && &patch - patches.data() >= static_cast<std::ptrdiff_t>(p / 2);
    for (const auto& t : patch.triangles) {
      const Vec3 c = normal(t[0], t[1], t[2]);
      follows = follows && c.norm() > 0.0 && c.dot(n) > 0.5 * c.norm() * n.norm();
    }
    if (follows) {
      for (const auto& t : patch.triangles) out.triangles.push_back(t);
    } else {
      for (const auto v : patch.covered) out.fine_vertex[v - surface.first] = 1;
    }
  }
  return out;
}

Expected<physics::Model> session_model(const pathology::TriangleMesh& mesh, const physics::Model& m,
                                       const std::vector<PathologySurface>& pathologies,
                                       const SimulationOptions& options, const std::vector<std::uint8_t>& canal) {
  physics::ModelBuilder b;
  // In a resection every pathology is a body the resection moves (engine/resection.hpp): its
  // surface nodes are placed, not integrated.
  const auto placed = [&](physics::Material material) {
    return material == physics::Material::myoma || (options.resect && material == physics::Material::polyp);
  };
  for (std::size_t i = 0; i < m.node_count(); ++i) {
    const double inv = m.inv_mass_per_kg[i];
    const auto node = b.add_node(m.rest_position(i), inv > 0 ? 1.0 / inv : 1.0, m.node_material[i]);
    // A myoma is a near-rigid fibrotic ball held by the wall (docs/physics.md, "Near-rigid myoma"):
    // its nodes are fixed, so the tool feels the full coupling stiffness on it. Stepped freely, its
    // fine, stiff mesh needed 40 000x mass scaling and crept into the wall for seconds.
    if (inv == 0.0 || placed(m.node_material[i])) b.fix_node(node);
  }
  for (std::size_t s = 0; s < m.spring_count(); ++s)
    b.add_spring({m.spring_a[s], m.spring_b[s], m.spring_rest_m[s], m.spring_k_n_per_m[s], m.spring_c_n_s_per_m[s],
                  m.spring_kind[s], m.spring_material[s]});
  // Which pathology (1-based surface group) each vertex belongs to; 0 for the organ.
  std::vector<std::uint8_t> group(mesh.vertex_count(), 0);
  std::vector<CoarseCollision> coarse_surfaces;
  for (std::size_t k = 0; k < pathologies.size(); ++k) {
    for (std::uint32_t v = pathologies[k].first; v < pathologies[k].first + pathologies[k].count && v < group.size();
         ++v)
      group[v] = static_cast<std::uint8_t>(std::min<std::size_t>(k + 1, 255));
    coarse_surfaces.push_back(coarse_collision_surface(mesh, pathologies[k]));
  }
  // Whether group g collides through a coarse surface (groups from 255 on are shared: fine).
  const auto coarse = [&](std::uint8_t g) {
    return g > 0 && g < 255 && g <= coarse_surfaces.size() && !coarse_surfaces[g - 1].fine_vertex.empty();
  };
  for (const auto& t : mesh.triangles) {
    bool inner = true;
    std::uint8_t g = 0;
    for (const auto v : t) {
      inner &= mesh.tissue[v] != physics::Material::myometrium;
      g = std::max(g, group[v]);
    }
    if (!inner) continue;  // the outer wall is anchored: neither loaded nor touched
    // Only the lining carries the distension pressure: uniform fluid pressure on an immersed, nearly
    // incompressible pathology deforms it not at all, while on a surface-spring model it would crush it.
    // A pathology's own triangles collide through its coarse surface when it has one (the strip,
    // which joins it to the lining, keeps colliding at full resolution).
    bool own = true, fine_kept = true;
    for (const auto v : t) {
      own = own && group[v] == g;
      fine_kept = fine_kept && group[v] == g && coarse(g) &&
                  coarse_surfaces[g - 1].fine_vertex[v - pathologies[g - 1].first] != 0;
    }
    // The cervical canal holds the sheath: the scope pivots about the fulcrum at the external os
    // (engine/scope.hpp), and the canal lining around the shaft is left out of the tool's contact
    // (its ~1 800 triangles were most of a session tick's candidates; docs/session.md).
    bool in_canal = !canal.empty();
    for (const auto v : t) in_canal = in_canal && v < canal.size() && canal[v] != 0;
    const bool collide = !in_canal && (g == 0 || !(own && coarse(g)) || fine_kept);
    b.add_triangle({.a = t[0], .b = t[2], .c = t[1], .pressure = g == 0, .collide = collide, .surface_group = g});
  }
  for (std::size_t k = 0; k < coarse_surfaces.size() && k + 1 < 255; ++k)
    for (const auto& t : coarse_surfaces[k].triangles)
      b.add_triangle({.a = t[0],
                      .b = t[2],
                      .c = t[1],
                      .pressure = false,
                      .collide = true,
                      .surface_group = static_cast<std::uint8_t>(std::min<std::size_t>(k + 1, 255))});
  physics::SolverOptions solver;
  solver.tick_s = options.tick_s;
  solver.coupling_stiffness_n_per_m = options.haptic.coupling_stiffness_n_per_m;
  // The organ is built distended: its rest shape is in equilibrium at the session's start pressure.
  solver.rest_pressure_pa = physics::mmhg_to_pa(options.initial_pressure_mmhg);
  // Without lining-lining contact, opposite walls (cervical canal, cornua) cross below about 30 mmHg:
  // the load stops at half the start pressure (the view still narrows; see docs/physics.md).
  solver.min_pressure_pa = 0.5 * solver.rest_pressure_pa;
  // Soft tissue is strongly viscous: mass-proportional damping near critical for the foundation mode.
  solver.mass_damping_per_s = 200.0;
  // A polyp pressed against the wall meets a penalty about as stiff as the lining it touches.
  solver.pathology_contact_n_per_m = 50.0;
  // Untouched and at rest (0.1 mm/s: 0.1 um a tick), the scene sleeps until the tool or the pressure
  // moves it: most of an inspection never touches the tissue.
  solver.sleep_speed_m_s = options.physics_sleep ? 1.0e-4 : 0.0;
  return std::move(b).build(solver);
}

DrawnScene draw_session_scene(const scenarios::CaseSpec& spec, std::uint64_t seed, const SimulationOptions& options) {
  DrawnScene d;
  for (int attempt = 0; attempt < kDrawAttempts; ++attempt) {
    const std::uint64_t draw_seed = attempt == 0 ? seed : base::derive_seed(seed, "redraw/" + std::to_string(attempt));
    auto session = scenarios::resolve(spec, draw_seed);
    if (!session) {
      if (d.first_error.empty()) d.first_error = session.error().message;
      continue;
    }
    d.session = std::move(*session);
    d.setup = build_session_scene(d.session, options);
    d.redraws = attempt;
    if (d.setup.scene) {
      // The redraw is part of the case the trainee meets: the printout and the report state it.
      if (attempt > 0)
        d.setup.scene->summary += "case drawn again " + std::to_string(attempt) + " time" + (attempt > 1 ? "s" : "") +
                                  ": the first draw cannot be built (" + d.first_error + ")\n";
      return d;
    }
    if (d.first_error.empty()) d.first_error = d.setup.error->message;
    if (d.setup.error->kind == ErrorKind::internal) break;  // the program's failure, not the draw's
  }
  if (d.first_error.empty()) d.first_error = "no session could be drawn";
  if (!d.setup.error) d.setup.error = fail(ErrorKind::does_not_fit, d.first_error);
  return d;
}

namespace {
// The cervical canal's length [mm]: the scope's tip is in the canal below it.
double canal_length_mm(const scenarios::Session& session) {
  const auto canal = session.organ.find("cervical_canal_length");
  return canal != session.organ.end() ? canal->second : 30.0;
}
}  // namespace

Expected<pathology::SceneRequest> session_scene_request(const scenarios::Session& session) {
  pathology::SceneRequest request;
  request.seed = base::derive_seed(session.seed, "scene");
  pathology::OrganParams organ;
  for (const auto& [name, value] : session.organ) {
    const Status set = pathology::set_organ_param(organ, name, value);
    if (!set) return prefixed("organ." + name + ": ", set.error());
  }
  request.organ_params = organ;
  for (const auto& p : session.pathologies) {
    pathology::PathologyRequest r;
    r.params = scenarios::to_designer(p);
    r.params->seed = base::derive_seed(session.seed, "pathology/" + std::to_string(request.pathologies.size()));
    const auto region = pathology::region_from_string(p.region);
    if (!region) return fail(ErrorKind::bad_input, "pathology location: " + region.error().message);
    r.region = *region;
    request.pathologies.push_back(r);
  }
  // An explicit count, so a normal cavity stays normal (no pathology drawn by the seed).
  request.count = static_cast<std::uint32_t>(session.pathologies.size());
  request.verify = false;  // the fused mesh is checked by the scene tests; not per session load
  return request;
}

ScopeConfig session_scope(const pathology::TriangleMesh& mesh, const pathology::Organ& organ,
                          const scenarios::Session& session) {
  // The scope pivots at the external os (organ frame origin) and enters along the cervical canal:
  // the organ's axis, which the version angle tilts about x through the os (it entered along +z,
  // so at 20 degrees of anteversion the tip started 11 mm off the canal, inside the wall).
  double deepest = 0.0;
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v)
    if (mesh.tissue[v] != physics::Material::myometrium) deepest = std::max(deepest, mesh.vertices_m[v].norm());
  ScopeConfig scope;
  scope.fulcrum_m = Vec3::Zero();
  scope.entry_axis = organ.axis.normalized();
  scope.anterior = Vec3::UnitY();  // scope_pose() keeps its part across the axis: the tilted anterior
  scope.max_insertion_m = deepest;
  // Rate-driven sessions start with the tip just past the internal os, at the isthmus.
  scope.start_insertion_m = canal_length_mm(session) * 1e-3 + kStartPastInternalOsM;
  return scope;
}

SceneSetup build_session_scene(const scenarios::Session& session, const SimulationOptions& options) {
  auto request = session_scene_request(session);
  if (!request) return {std::nullopt, request.error()};
  auto built = pathology::build_scene(*request);
  if (!built.scene) return {std::nullopt, *built.error};
  pathology::Scene& scene = *built.scene;

  SessionScene out;
  std::vector<PathologySurface> surfaces;
  for (const auto& p : scene.pathologies) surfaces.push_back({p.first_vertex, p.vertex_count, p.params.points});
  std::vector<std::uint8_t> canal_vertex(scene.mesh.vertex_count(), 0);
  for (std::size_t v = 0; v < canal_vertex.size() && v < scene.region.size(); ++v)
    canal_vertex[v] = scene.region[v] == pathology::Region::cervical_canal ? 1 : 0;
  auto model = session_model(scene.mesh, scene.model, surfaces, options, canal_vertex);
  if (!model) return {std::nullopt, fail(ErrorKind::internal, "session physics model: " + model.error().message)};
  out.model = std::move(*model);
  out.mesh = std::move(scene.mesh);
  // Coverage counts the cavity lining and the pathologies (not the outer wall or the canal).
  out.cavity_triangle.resize(out.mesh.triangle_count(), 0);
  for (std::size_t t = 0; t < out.mesh.triangle_count(); ++t) {
    bool inner = true, canal = true;
    for (const auto v : out.mesh.triangles[t]) {
      inner &= out.mesh.tissue[v] != physics::Material::myometrium;
      canal &= scene.region[v] == pathology::Region::cervical_canal;
    }
    out.cavity_triangle[t] = inner && !canal ? 1 : 0;
  }
  out.targets.push_back({"left tubal ostium", scene.organ.left_ostium.position_m});
  out.targets.push_back({"right tubal ostium", scene.organ.right_ostium.position_m});
  int index = 0;
  for (const auto& p : scene.pathologies) {
    // The pathology's target is its most protruding surface point (its tip).
    Vec3 tip = p.origin_m;
    double best = -1e30;
    for (std::uint32_t v = p.first_vertex; v < p.first_vertex + p.vertex_count && v < out.mesh.vertex_count(); ++v) {
      const double h = (out.mesh.vertices_m[v] - p.origin_m).dot(p.axis);
      if (h > best) best = h, tip = out.mesh.vertices_m[v];
    }
    const std::string name = std::string(pathology::to_string(p.type)) + " " + std::to_string(++index) + " (" +
                             pathology::to_string(p.region) + ")";
    out.targets.push_back({name, tip, p.axis});
    char line[256];
    if (p.type == pathology::PathologyType::myoma)
      std::snprintf(line, sizeof line, "%s: diameter %.1f mm, FIGO %d, at (%.1f, %.1f, %.1f) mm\n", name.c_str(),
                    p.params.myoma.diameter_m * 1e3, pathology::figo_type(p.params.myoma), p.origin_m.x() * 1e3,
                    p.origin_m.y() * 1e3, p.origin_m.z() * 1e3);
    else
      std::snprintf(line, sizeof line, "%s: length %.1f mm, widths %.1f x %.1f mm, %s, at (%.1f, %.1f, %.1f) mm\n",
                    name.c_str(), p.params.polyp.length_m * 1e3, p.params.polyp.width1_m * 1e3,
                    p.params.polyp.width2_m * 1e3, pathology::to_string(p.params.polyp.base), p.origin_m.x() * 1e3,
                    p.origin_m.y() * 1e3, p.origin_m.z() * 1e3);
    out.summary += line;
  }
  if (scene.pathologies.empty()) out.summary = "normal cavity (no pathology)\n";
  if (options.resect) {
    std::vector<std::string> names;
    for (std::size_t t = 2; t < out.targets.size(); ++t) names.push_back(out.targets[t].name);
    const double canal_m = (canal_length_mm(session)) * 1e-3;
    ResectionConfig config;
    config.electrode = options.energy != scenarios::Energy::cold;
    auto resection = Resection::build(out.mesh, out.model, scene.pathologies, names, canal_m, config);
    if (!resection) return {std::nullopt, resection.error()};
    out.resection = std::move(*resection);
  }
  // What the scene could not build as drawn (a shrunk or dropped drawn pathology): the printout and
  // the report state it.
  for (const std::string& note : pathology::outcome_notes(scene)) out.summary += note + "\n";
  out.scope = session_scope(out.mesh, scene.organ, session);
  return {std::move(out), std::nullopt};
}

}  // namespace hysim::engine
