// The scene pipeline (see scene.hpp and docs/fusion.md).
#include "pathology/scene.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "pathology/mesh_check.hpp"
#include "pathology/mesh_query.hpp"
#include "physics/material.hpp"

namespace hysim::pathology {
namespace {

using Clock = std::chrono::steady_clock;
double since_ms(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

double log_uniform(base::Rng& rng, double lo, double hi) { return lo * std::exp(rng.uniform01() * std::log(hi / lo)); }

// Vertices of a region that can hold a pathology origin, in index order.
std::vector<std::uint32_t> region_vertices(const WorkMesh& w, Region region) {
  std::vector<std::uint32_t> out;
  for (std::uint32_t v = 0; v < w.mesh.vertex_count(); ++v)
    if (w.cavity[v] && !w.locked[v] && w.region[v] == region) out.push_back(v);
  return out;
}

// Per-vertex lumped area [m^2] (a third of each incident triangle).
std::vector<double> vertex_areas(const TriangleMesh& m) {
  std::vector<double> area(m.vertex_count(), 0.0);
  for (const Triangle& t : m.triangles) {
    const double a =
        0.5 * (m.vertices_m[t[1]] - m.vertices_m[t[0]]).cross(m.vertices_m[t[2]] - m.vertices_m[t[0]]).norm();
    for (auto v : t) area[v] += a / 3.0;
  }
  return area;
}

// Free depth [m] in front of every free cavity vertex: the first surface its normal ray meets
// (infinity for other vertices, or when the ray leaves the mesh).
std::vector<double> free_depths(const WorkMesh& w, const std::vector<Vec3>& normals) {
  std::vector<double> depth(w.mesh.vertex_count(), std::numeric_limits<double>::infinity());
  const MeshQuery query(w.mesh);
  for (std::uint32_t v = 0; v < w.mesh.vertex_count(); ++v) {
    if (!w.cavity[v] || w.locked[v] || normals[v].squaredNorm() == 0.0) continue;
    const auto hit = query.ray(w.mesh.vertices_m[v], normals[v], 1e-6, 1.0);
    if (hit) depth[v] = hit->t;
  }
  return depth;
}

// Stage: the organ: the given one, or built from given or seed-drawn parameters.
Expected<Organ> scene_organ(const SceneRequest& request, const base::Rng& root) {
  if (request.organ) return *request.organ;
  base::Rng organ_rng = root.stream("organ");
  const OrganParams params = request.organ_params ? *request.organ_params : random_organ_params(organ_rng);
  return build_organ(params);
}

// Stage: the list of pathologies: given ones, then seed-drawn ones up to the count, each at the
// request's location unless it has its own.
Expected<std::vector<PathologyRequest>> wanted_pathologies(const SceneRequest& request) {
  std::vector<PathologyRequest> wanted = request.pathologies;
  std::size_t total = wanted.size();
  if (request.count) {
    if (*request.count < wanted.size())
      return fail(ErrorKind::bad_input, "--pathologies " + std::to_string(*request.count) + " is smaller than the " +
                                            std::to_string(wanted.size()) + " pathologies given");
    total = *request.count;
  } else if (wanted.empty()) {
    total = 1;
  }
  while (wanted.size() < total) wanted.push_back({});
  for (auto& w : wanted)
    if (!w.region && request.location) w.region = request.location;
  return wanted;
}

// What placing one pathology gave: the fused pathology (or none), how the request fared, and a
// failure that ends the whole scene (anything but a place that does not fit).
struct PlacedPathology {
  std::optional<FusedPathology> fused;
  PathologyOutcome outcome;
  std::string last_error;      // why the last place failed
  std::optional<Error> fatal;  // not a misfit: the scene fails with it
};

// Stage: design the pathology and fuse it at the first of up to 12 places that holds it; a drawn one
// is shrunk every third failed place. `work` changes only when a place succeeds.
PlacedPathology place_pathology(WorkMesh& work, const PathologyRequest& want, PathologyParams params, bool drawn,
                                base::Rng& place_rng, FusionStages* stages, SceneTimings& timings) {
  PlacedPathology out;
  const auto fatal = [&](Error error) {
    out.fatal = std::move(error);
    return std::move(out);
  };
  PathologyOutcome& outcome = out.outcome;
  outcome.drawn = drawn;
  outcome.requested = params;
  std::string last_error;
  bool placed = false;
  const int attempts = 12;
  // A given polyp that no place holds straight gets as many places again, bent along the cavity
  // where it does not stand straight (issue #17; docs/fusion.md). Only then: every scene that built
  // before stays bit for bit, and a drawn polyp is still shrunk or dropped as before.
  const int tries = !drawn && params.type == PathologyType::polyp ? 2 * attempts : attempts;
  // Free depth in front of each vertex (ray along its normal), computed once the first try has
  // failed: later tries then pick among the region's points with room for the pathology, so a
  // tall myoma or polyp on a flattened cavity's anterior or posterior wall (8-14 mm deep) is
  // moved to where the cavity is deep instead of failing at random points.
  std::vector<double> room;
  // Every try fuses into a copy, so the mesh, and its normals, stay as they are until one succeeds.
  const auto normals = vertex_normals(work.mesh);
  for (int attempt = 0; attempt < tries && !placed; ++attempt) {
    const bool bend = attempt >= attempts;
    auto td = Clock::now();
    if (drawn && attempt > 0 && attempt % 3 == 0) {
      // Sized to fit: shrink a drawn pathology that keeps failing (stated in the outcome).
      params.myoma.diameter_m = std::max(0.003, kShrinkFactor * params.myoma.diameter_m);
      params.polyp.length_m = std::max(0.002, kShrinkFactor * params.polyp.length_m);
      params.polyp.width1_m *= kShrinkFactor;
      params.polyp.width2_m *= kShrinkFactor;
      ++outcome.shrinks;
      params.myoma.stalk_width_m.reset();
      params.myoma.stalk_length_m.reset();
      params.polyp.stalk_width_m.reset();
      params.polyp.stalk_length_m.reset();
      params = with_defaults(params);
    }
    outcome.attempts = attempt + 1;
    auto designed = generate(params);
    timings.design_ms += since_ms(td);
    if (!designed) return fatal(designed.error());
    const Region region = want.region ? *want.region : random_region(place_rng, params.type);
    auto candidates = region_vertices(work, region);
    if (candidates.empty()) {
      if (want.region)
        return fatal(
            fail(ErrorKind::does_not_fit, std::string("no free cavity surface left in region ") + to_string(region)));
      continue;
    }
    if (attempt > 0 && params.type == PathologyType::polyp && !bend) {  // a myoma makes its own room; a bent
      // polyp needs a free path, not room along the normal
      if (room.empty()) room = free_depths(work, normals);
      // Room for the height with the margin fusion's own check asks (90 %) and some for sigma.
      const double needed = designed->height_m / 0.8;
      std::vector<std::uint32_t> roomy;
      for (const auto c : candidates)
        if (room[c] >= needed) roomy.push_back(c);
      if (!roomy.empty()) candidates = std::move(roomy);
    }
    const std::uint32_t v = candidates[place_rng.below(candidates.size())];
    Placement place;
    place.vertex = v;
    place.origin_m = work.mesh.vertices_m[v];
    // Average normal over the base area: robust against one tilted vertex.
    Vec3 n = Vec3::Zero();
    const double reach = std::max(designed->socket_semi_axis_x_m, designed->socket_semi_axis_y_m);
    for (std::uint32_t u = 0; u < work.mesh.vertex_count(); ++u)
      if (work.cavity[u] && (work.mesh.vertices_m[u] - place.origin_m).norm() < reach) n += normals[u];
    place.normal = n.norm() > 0 ? Vec3(n.normalized()) : normals[v];
    // The pathology's first width lies along a seed-drawn direction in the tangent plane.
    const Vec3 e1 = place.normal.unitOrthogonal(), e2 = place.normal.cross(e1);
    const double spin = 2.0 * std::numbers::pi * place_rng.uniform01();
    place.reference = std::cos(spin) * e1 + std::sin(spin) * e2;
    place.region = region;
    place.bend_if_needed = bend;
    WorkMesh trial = work;
    auto tf = Clock::now();
    auto fused = fuse_pathology(trial, *designed, place, stages);
    timings.fusion_ms += since_ms(tf);
    if (!fused) {
      last_error = fused.error().message;
      if (outcome.first_failure.empty()) outcome.first_failure = last_error;
      if (fused.error().kind != ErrorKind::does_not_fit) return fatal(fused.error());
      continue;
    }
    work = std::move(trial);
    out.fused = std::move(*fused);
    placed = true;
  }
  if (!placed && outcome.first_failure.empty()) outcome.first_failure = last_error;
  out.last_error = last_error;
  return out;
}

// Stage: the combined physics model: mesh vertices, then each pathology's skeleton, the organ's edge
// springs, the wall's foundation and the pathologies' springs; `skeleton_first` gets the first node
// of each skeleton.
Expected<physics::Model> scene_model(const WorkMesh& work, const std::vector<FusedPathology>& pathologies,
                                     std::vector<std::uint32_t>& skeleton_first) {
  physics::ModelBuilder builder;
  const std::vector<double> area = vertex_areas(work.mesh);
  const double sheet_m = 1e-3;  // lumped thickness of a surface node [m]
  // Wall thickness under each cavity vertex [m]: the distance to its outer-wall partner.
  const auto wall_depth = [&](std::size_t v) {
    const std::int32_t partner = work.wall_partner[v];
    return work.cavity[v] && partner >= 0
               ? (work.mesh.vertices_m[v] - work.mesh.vertices_m[static_cast<std::size_t>(partner)]).norm()
               : 0.0;
  };
  for (std::size_t v = 0; v < work.mesh.vertex_count(); ++v) {
    const Tissue tissue = work.mesh.tissue[v];
    // A cavity vertex carries the wall column beneath it: a third of its mass moves with the surface
    // (the equivalent mass of a column fixed at the outer wall).
    const double depth = std::max(sheet_m, wall_depth(v) / 3.0);
    const double mass = std::max(1e-9, physics::preset(tissue).density_kg_m3 * area[v] * depth);
    builder.add_node(work.mesh.vertices_m[v], mass, tissue);
    if (!work.cavity[v] && (tissue == Tissue::endometrium || tissue == Tissue::myometrium)) {
      builder.fix_node(static_cast<std::uint32_t>(v));  // the outer wall is anchored
    }
  }
  for (const auto& f : pathologies) {
    skeleton_first.push_back(static_cast<std::uint32_t>(builder.node_count()));
    double mean_mass = 0;
    for (std::uint32_t v = f.first_vertex; v < f.first_vertex + f.vertex_count; ++v)
      mean_mass += physics::preset(work.mesh.tissue[v]).density_kg_m3 * area[v] * sheet_m;
    mean_mass = std::max(1e-9, mean_mass / std::max<std::uint32_t>(1, f.vertex_count));
    const Tissue tissue = f.type == PathologyType::myoma ? Tissue::myoma : Tissue::polyp;
    for (const auto& s : f.skeleton_m) builder.add_node(s, mean_mass, tissue);
  }
  auto damping = [&](double k, std::uint32_t a, std::uint32_t b, Tissue material) {
    const auto& model_so_far = builder;
    (void)model_so_far;
    const double m = std::max(1e-9, 0.5 * physics::preset(material).density_kg_m3 * (area[a] + area[b]) * sheet_m);
    return 2.0 * physics::preset(material).damping_ratio * std::sqrt(k * m);
  };
  // Organ edges (not the pathology's own, not the strip: those are the designer's and fusion springs).
  const auto nv = static_cast<std::uint32_t>(work.mesh.vertex_count());
  std::vector<std::uint8_t> is_pathology(nv, 0);
  for (const auto& f : pathologies)
    for (std::uint32_t v = f.first_vertex; v < f.first_vertex + f.vertex_count; ++v) is_pathology[v] = 1;
  // Each undirected edge once: in a closed, consistently oriented mesh it is used once in each
  // direction, so the use from the smaller index to the larger one names it (no hash, no sort).
  for (const Triangle& t : work.mesh.triangles) {
    for (std::uint32_t e = 0; e < 3; ++e) {
      const std::uint32_t a = t[e], b = t[(e + 1) % 3];
      if (a > b || is_pathology[a] || is_pathology[b]) continue;
      const double len = (work.mesh.vertices_m[a] - work.mesh.vertices_m[b]).norm();
      const Tissue material = work.cavity[a] && work.cavity[b] ? Tissue::endometrium : Tissue::myometrium;
      const double k = physics::lattice_spring_stiffness(material, len);
      builder.add_spring({a, b, len, k, damping(k, a, b, material), physics::SpringKind::organ_edge, material});
    }
  }
  // Anchors: the myometrium under each cavity vertex as an elastic foundation (Winkler): a
  // zero-length spring to a fixed node at the vertex's rest position, k = E A / L for the wall column
  // of area A and depth L. Isotropic, so the lining can neither balloon nor swing sideways (a single
  // spring to the outer wall is a pendulum with no lateral stiffness).
  const double e_wall = physics::preset(Tissue::myometrium).youngs_modulus_pa;
  // A zero-length spring from node v to a new fixed node at `at`.
  const auto add_foundation = [&](std::uint32_t v, const Vec3& at, double k, double c) {
    const std::uint32_t ground = builder.add_node(at, 1.0, Tissue::myometrium);
    builder.fix_node(ground);
    builder.add_spring({v, ground, 0.0, k, c, physics::SpringKind::anchor, Tissue::myometrium});
  };
  // Dashpot of a foundation spring k over a wall column of area A and depth L (its third moves).
  const auto foundation_damping = [&](double k, double column_area, double depth) {
    const double mass =
        physics::preset(Tissue::myometrium).density_kg_m3 * column_area * std::max(sheet_m, depth / 3.0);
    return 2.0 * physics::preset(Tissue::myometrium).damping_ratio * std::sqrt(k * mass);
  };
  for (std::uint32_t v = 0; v < nv; ++v) {
    const double depth = wall_depth(v);
    if (depth <= 0.0) continue;
    const double k = e_wall * area[v] / depth;
    add_foundation(v, work.mesh.vertices_m[v], k, foundation_damping(k, area[v], depth));
  }
  // Mean wall depth under each pathology's organ rim [m] (0: none known), and its hole's area [m^2].
  std::vector<double> hole_depth(pathologies.size(), 0.0);
  for (std::size_t p = 0; p < pathologies.size(); ++p) {
    std::size_t counted = 0;
    for (const std::uint32_t v : pathologies[p].organ_rim)
      if (wall_depth(v) > 0.0) hole_depth[p] += wall_depth(v), ++counted;
    if (counted > 0) hole_depth[p] /= static_cast<double>(counted);
  }
  const auto hole_area = [](const FusedPathology& f) {
    return std::numbers::pi * f.hole_semi_axes_m[0] * f.hole_semi_axes_m[1];
  };
  // The base of each pathology sits over the hole fusion cut in the lining: the wall beneath it is a
  // foundation too, its stiffness E A_hole / L shared by the pathology's rim points (without it the
  // pathology floats on the rim's few, small foundation springs and is pushed away by a touch).
  for (std::size_t p = 0; p < pathologies.size(); ++p) {
    const auto& f = pathologies[p];
    if (f.pathology_rim.empty() || hole_depth[p] <= 0.0) continue;
    const double share = hole_area(f) / static_cast<double>(f.pathology_rim.size());
    const double k = e_wall * share / hole_depth[p];
    const double c = foundation_damping(k, share, hole_depth[p]);
    for (const std::uint32_t v : f.pathology_rim) add_foundation(v, work.mesh.vertices_m[v], k, c);
  }
  for (std::size_t p = 0; p < pathologies.size(); ++p) {
    const auto& f = pathologies[p];
    auto node = [&](std::uint32_t id) { return id & kSkeletonNode ? skeleton_first[p] + (id & ~kSkeletonNode) : id; };
    // The skeleton chain stands for the whole body's cross-section: as a rod it is k = E A / l with
    // A the area of its ring (the designer's lattice rule k = E l made the chain of a 10 mm polyp
    // about 0.4 N/m along its axis instead of E A / L ~ 45 N/m). The ring radius is the mean rest
    // length of the ring's surface-skeleton springs.
    const std::size_t skeleton_count = f.skeleton_m.size();
    std::vector<double> radius_sum(skeleton_count, 0.0);
    std::vector<int> radius_count(skeleton_count, 0);
    for (const auto& s : f.springs) {
      if (s.kind != physics::SpringKind::surface_skeleton) continue;
      const std::uint32_t sk = (s.a & kSkeletonNode) ? s.a : s.b;
      if (!(sk & kSkeletonNode) || (sk & ~kSkeletonNode) >= skeleton_count) continue;
      radius_sum[sk & ~kSkeletonNode] += s.rest_m;
      ++radius_count[sk & ~kSkeletonNode];
    }
    const auto ring_area = [&](std::uint32_t id) {
      const std::uint32_t j = id & ~kSkeletonNode;
      if (!(id & kSkeletonNode) || j >= skeleton_count || radius_count[j] == 0) return 0.0;
      const double r = radius_sum[j] / radius_count[j];
      return std::numbers::pi * r * r;
    };
    for (const auto& s : f.springs) {
      double k = s.k_n_per_m, c = s.c_n_s_per_m;
      if (s.kind == physics::SpringKind::skeleton && s.rest_m > 0.0) {
        const double section = 0.5 * (ring_area(s.a) + ring_area(s.b));
        const double rod = physics::preset(s.material).youngs_modulus_pa * section / s.rest_m;
        if (rod > k) {
          c *= std::sqrt(rod / k);  // the same damping ratio
          k = rod;
        }
      }
      builder.add_spring({node(s.a), node(s.b), s.rest_m, k, c, s.kind, s.material});
      // Each surface point also braces against the neighbouring skeleton points: a spring only to its
      // own ring's point is perpendicular to the axis and gives no axial stiffness (a dent at the tip
      // would cost nothing).
      if (s.kind == physics::SpringKind::surface_skeleton) {
        const std::uint32_t sk = (s.a & kSkeletonNode) ? s.a : s.b, v = (s.a & kSkeletonNode) ? s.b : s.a;
        if (!(sk & kSkeletonNode) || (v & kSkeletonNode)) continue;
        const std::uint32_t j = sk & ~kSkeletonNode;
        for (const std::uint32_t nj : {j - 1, j + 1}) {
          if (j == 0 && nj == j - 1) continue;
          if (nj >= skeleton_count) continue;
          const double rest = (work.mesh.vertices_m[v] - f.skeleton_m[nj]).norm();
          if (rest <= 0.0) continue;
          builder.add_spring({v, skeleton_first[p] + nj, rest, s.k_n_per_m, s.c_n_s_per_m,
                              physics::SpringKind::surface_skeleton, s.material});
        }
      }
    }
    // The skeleton's root is the stalk's (or base's) attachment in the wall: it rests on the wall's
    // foundation like the rim, with the stiffness of the wall under the hole.
    if (skeleton_count > 0 && hole_depth[p] > 0.0)
      add_foundation(skeleton_first[p], f.skeleton_m.front(), e_wall * hole_area(f) / hole_depth[p], 0.0);
  }
  auto model = std::move(builder).build(physics::SolverOptions{});
  if (!model) return fail(ErrorKind::internal, "scene physics model: " + model.error().message);
  return std::move(*model);
}

// Stage: the whole scene is one closed, oriented manifold without degenerate triangles or
// self-intersections.
Status verify_scene(const Scene& scene) {
  const MeshReport report = check_mesh(scene.mesh);
  if (!report.closed_oriented_manifold() || !report.degenerate_triangles.empty())
    return fail(ErrorKind::internal, "fused scene is not a valid closed mesh: " + report.summary());
  const IntersectionReport hits = self_intersections(scene.mesh, 1);
  if (hits.any()) {
    const bool several = scene.pathologies.size() > 1;
    return fail(several ? ErrorKind::does_not_fit : ErrorKind::internal,
                std::string(several ? "the pathologies collide with each other or the cavity: "
                                    : "the fused scene intersects itself: ") +
                    std::to_string(hits.pair_count) + " triangle pairs" +
                    (several ? " (use fewer, smaller or farther apart pathologies)" : ""));
  }
  return Status::ok();
}

}  // namespace

Region random_region(base::Rng& rng, PathologyType type) {
  // Polyps: mostly fundal, usually cornual (paper 2.2); myomas: corpus walls and fundus.
  static constexpr std::array<double, kRegionCount> polyp = {0.35, 0.15, 0.15, 0.10, 0.10, 0.05, 0.05, 0.05, 0.0};
  static constexpr std::array<double, kRegionCount> myoma = {0.25, 0.0, 0.0, 0.25, 0.25, 0.10, 0.10, 0.05, 0.0};
  const auto& weights = type == PathologyType::polyp ? polyp : myoma;
  double u = rng.uniform01();
  for (std::size_t i = 0; i < kRegionCount; ++i) {
    if (u < weights[i]) return static_cast<Region>(i);
    u -= weights[i];
  }
  return Region::fundus;
}

PathologyParams random_pathology_params(base::Rng& rng, const Organ& organ) {
  PathologyParams p;
  p.seed = rng.next();
  // The cavity's smaller size bounds what fits (ap_depth is the tightest at most places).
  const double room = organ.free_depth_m > 0.0 ? organ.free_depth_m : organ.params.ap_depth_m;
  if (rng.uniform01() < 0.45) {
    p.type = PathologyType::myoma;
    // FIGO 0 : 1 : 2 = 86 : 298 : 81 (Lasmar et al. 2011).
    const double u = rng.uniform01() * 465.0;
    p.myoma.figo = u < 86.0 ? 0 : (u < 384.0 ? 1 : 2);
    const double protrusion = p.myoma.figo == 0 ? 1.25 : (p.myoma.figo == 1 ? 0.75 : 0.4);
    const double largest = std::clamp(0.8 * room / protrusion, 0.004, 0.04);
    p.myoma.diameter_m = log_uniform(rng, std::min(0.004, 0.9 * largest), largest);
  } else {
    p.type = PathologyType::polyp;
    const double largest = std::clamp(0.8 * room, 0.003, 0.015);  // rarely over 15 mm (paper 2.2)
    p.polyp.length_m = log_uniform(rng, std::min(0.003, 0.9 * largest), largest);
    p.polyp.width1_m = p.polyp.length_m * rng.uniform(0.35, 0.7);
    p.polyp.width2_m = p.polyp.width1_m * rng.uniform(0.7, 1.0);
    p.polyp.base = rng.uniform01() < 0.5 ? PolypBase::pedunculated : PolypBase::sessile;
    if (rng.uniform01() < 0.15) p.polyp.split_tip = rng.uniform(0.05, 0.2);
  }
  return with_defaults(p);
}

std::string size_text(const PathologyParams& p) {
  char text[64];
  if (p.type == PathologyType::myoma)
    std::snprintf(text, sizeof text, "diameter %.1f mm", p.myoma.diameter_m * 1e3);
  else
    std::snprintf(text, sizeof text, "length %.1f mm", p.polyp.length_m * 1e3);
  return text;
}

std::vector<std::string> outcome_notes(const Scene& scene) {
  std::vector<std::string> notes;
  for (std::size_t k = 0; k < scene.outcomes.size(); ++k) {
    const PathologyOutcome& o = scene.outcomes[k];
    const std::string name = "pathology " + std::to_string(k + 1) + ": the drawn " + to_string(o.requested.type) +
                             " of " + size_text(o.requested);
    const std::string why = o.first_failure.empty() ? "" : " (first try: " + o.first_failure + ")";
    if (!o.built) {
      notes.push_back(name + " was dropped: no place in the cavity held it in " + std::to_string(o.attempts) +
                      " tries" + why);
    } else if (o.shrinks > 0) {
      notes.push_back(name + " was shrunk to " + size_text(scene.pathologies[*o.built].params) + " to fit, after " +
                      std::to_string(o.attempts - 1) + " failed places" + why);
    }
  }
  return notes;
}

SceneResult build_scene(const SceneRequest& request) {
  SceneResult result;
  auto bad = [&](Error error) {
    result.error = std::move(error);
    return result;
  };
  Scene scene;
  const base::Rng root(request.seed);
  auto t0 = Clock::now();
  auto organ = scene_organ(request, root);
  if (!organ) return bad(organ.error());
  scene.organ = std::move(*organ);
  scene.timings.organ_ms = since_ms(t0);

  auto listed = wanted_pathologies(request);
  if (!listed) return bad(listed.error());
  std::vector<PathologyRequest> wanted = std::move(*listed);
  base::Rng count_rng = root.stream("count");
  WorkMesh work = WorkMesh::from_organ(scene.organ);
  for (std::size_t k = 0; k < wanted.size(); ++k) {
    const bool drawn = !wanted[k].params.has_value();
    base::Rng prng = root.stream("pathology/" + std::to_string(k));
    base::Rng place_rng = root.stream("placement/" + std::to_string(k));
    const PathologyParams params = drawn ? random_pathology_params(prng, scene.organ) : *wanted[k].params;
    // About 20 % of polyps are multiple: a drawn single polyp gets siblings.
    if (drawn && !request.count && request.pathologies.empty() && k == 0 && params.type == PathologyType::polyp &&
        count_rng.uniform01() < 0.2) {
      const std::size_t extra = 1 + count_rng.below(2);
      for (std::size_t e = 0; e < extra; ++e) wanted.push_back({});
    }
    PlacedPathology placed = place_pathology(work, wanted[k], params, drawn, place_rng,
                                             k == 0 && request.keep_stages ? &scene.stages : nullptr, scene.timings);
    if (placed.fatal) return bad(std::move(*placed.fatal));
    if (placed.fused) {
      placed.outcome.built = scene.pathologies.size();
      scene.pathologies.push_back(std::move(*placed.fused));
    }
    scene.outcomes.push_back(placed.outcome);
    if (placed.outcome.built) continue;
    if (drawn && k > 0 && !request.count && request.pathologies.empty()) continue;  // a sibling polyp
    return bad(fail(ErrorKind::does_not_fit,
                    placed.last_error.empty()
                        ? std::string("pathology ") + std::to_string(k + 1) + " found no place in the cavity"
                        : "pathology " + std::to_string(k + 1) + ": " + placed.last_error));
  }
  compact(work, scene.pathologies);

  auto tm = Clock::now();
  auto model = scene_model(work, scene.pathologies, scene.skeleton_first);
  if (!model) return bad(model.error());
  scene.model = std::move(*model);
  scene.timings.model_ms = since_ms(tm);

  scene.mesh = std::move(work.mesh);
  scene.region = std::move(work.region);
  if (request.verify) {
    auto tv = Clock::now();
    if (auto verified = verify_scene(scene); !verified) return bad(verified.error());
    scene.timings.verify_ms = since_ms(tv);
  }
  result.scene = std::move(scene);
  return result;
}

}  // namespace hysim::pathology
