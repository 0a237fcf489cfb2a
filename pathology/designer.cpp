// Pathology designer: parameters -> NURBS profile -> grid surface, skeleton and springs ->
// smoothed perturbation along the normals (paper section 3). docs/pathology-designer.md explains
// the choices and the sources of the ranges.
#include "pathology/designer.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "base/random.hpp"
#include "pathology/perturbation.hpp"
#include "pathology/profile.hpp"
#include "physics/material.hpp"

namespace hysim::pathology {

using physics::Material;
using physics::SpringKind;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kMm = 1e-3;  // [m] per millimetre

// Fraction of the profile parameter over which the perturbation ramps up from the rim, so the rim
// stays exactly on Σ (the socket ellipse fusion needs).
constexpr double kRimTaper = 0.15;

std::string number(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

// "--flag V is out of range: must be in [lo, hi] mm (why)"
Error range_error(const char* flag, double value_user, const std::string& range, const std::string& why = {}) {
  std::string message = std::string(flag) + " " + number(value_user) + " is out of range: must be in " + range;
  if (!why.empty()) message += " (" + why + ")";
  return fail(message);
}

Status check_finite(const char* flag, double value_user) {
  if (!std::isfinite(value_user)) return fail(std::string(flag) + " " + number(value_user) + " is not a finite number");
  return Status::ok();
}

// Closed interval [lo, hi] in millimetres, or half-open with `hi_open`.
Status check_mm(const char* flag, double value_m, double lo_mm, double hi_mm, bool hi_open = false,
                const std::string& why = {}) {
  const double v = value_m / kMm;
  if (auto s = check_finite(flag, v); !s) return s;
  const bool ok = v >= lo_mm && (hi_open ? v < hi_mm : v <= hi_mm);
  if (!ok) {
    std::string range = "[";  // built with += : GCC 12 warns falsely on "literal" + string&& at -O2
    range += number(lo_mm);
    range += ", ";
    range += number(hi_mm);
    range += hi_open ? ") mm" : "] mm";
    return range_error(flag, v, range, why);
  }
  return Status::ok();
}

double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

// Area-weighted vertex normals (unit; +z if a vertex has no area around it).
std::vector<Vec3> vertex_normals(const TriangleMesh& mesh) {
  std::vector<Vec3> n(mesh.vertices_m.size(), Vec3::Zero());
  for (const Triangle& t : mesh.triangles) {
    const Vec3& a = mesh.vertices_m[t[0]];
    const Vec3& b = mesh.vertices_m[t[1]];
    const Vec3& c = mesh.vertices_m[t[2]];
    const Vec3 area_normal = (b - a).cross(c - a);  // 2 × area × unit normal
    for (auto v : t) n[v] += area_normal;
  }
  for (Vec3& v : n) {
    const double len = v.norm();
    v = len > 0.0 ? Vec3(v / len) : Vec3::UnitZ();
  }
  return n;
}

// Stiffness factors of the spring classes per material, relative to the lattice spring of the mean
// grid edge. Paper: surface < surface-skeleton < skeleton. The myoma's dense fibrotic core keeps
// its shape (Table 1), so its inner springs are relatively stronger than a polyp's.
struct SpringFactors {
  double surface, surface_skeleton, skeleton, shear;
};
SpringFactors spring_factors(Material material) {
  if (material == Material::myoma) return {1.0, 3.0, 10.0, 0.5};
  return {1.0, 1.5, 3.0, 0.5};
}

}  // namespace

const char* to_string(PathologyType type) { return type == PathologyType::myoma ? "myoma" : "polyp"; }
const char* to_string(PolypBase base) { return base == PolypBase::sessile ? "sessile" : "pedunculated"; }

int figo_type(const MyomaParams& m) {
  if (m.figo >= 0) return m.figo;
  return m.intramural_fraction < 0.5 ? 1 : 2;
}

std::vector<PerturbationOctave> default_octaves(PathologyType type) {
  // Myomas: a few broad, gentle bumps on the sphere; polyps: a lumpier, finer surface.
  if (type == PathologyType::myoma) return {{0.04, 0.25}, {0.015, 0.08}};
  return {{0.08, 0.20}, {0.03, 0.07}};
}

PathologyParams with_defaults(const PathologyParams& params) {
  PathologyParams p = params;
  if (!p.octaves) p.octaves = default_octaves(p.type);
  MyomaParams& m = p.myoma;
  if (m.figo == 0) {
    m.intramural_fraction = 0.0;
    if (!m.stalk_width_m) m.stalk_width_m = 0.4 * m.diameter_m;
    if (!m.stalk_length_m) m.stalk_length_m = 0.25 * m.diameter_m;
  } else if (m.figo == 1) {
    m.intramural_fraction = 0.25;  // middle of FIGO 1's [0, 0.5)
  } else if (m.figo == 2) {
    m.intramural_fraction = 0.60;  // FIGO 2 is >= 0.5; 0.6 keeps a clearly visible dome
  }
  PolypParams& q = p.polyp;
  if (q.base == PolypBase::pedunculated) {
    if (!q.stalk_width_m) q.stalk_width_m = std::max(0.3 * std::max(q.width1_m, q.width2_m), 0.2e-3);
    if (!q.stalk_length_m) q.stalk_length_m = 0.35 * q.length_m;
  }
  return p;
}

Status validate(const PathologyParams& p) {
  if (p.rings < 4 || p.rings > 512)
    return fail("--resolution " + std::to_string(p.rings) + "x" + std::to_string(p.points) +
                " is out of range: rings must be in [4, 512]");
  if (p.points < 8 || p.points > 512)
    return fail("--resolution " + std::to_string(p.rings) + "x" + std::to_string(p.points) +
                " is out of range: points per ring must be in [8, 512]");
  if (p.type == PathologyType::myoma) {
    const MyomaParams& m = p.myoma;
    if (auto s = check_mm("--diameter-mm", m.diameter_m, 2.0, 100.0); !s) return s;
    if (m.figo < -1 || m.figo > 2) return range_error("--figo", m.figo, "{0, 1, 2}");
    if (m.figo == -1) {
      if (auto s = check_finite("--intramural-fraction", m.intramural_fraction); !s) return s;
      if (!(m.intramural_fraction >= 0.0 && m.intramural_fraction < 0.95))
        return range_error("--intramural-fraction", m.intramural_fraction, "[0, 0.95)");
    }
    const double d_mm = m.diameter_m / kMm;
    if (m.figo == 0) {
      if (!m.stalk_width_m || !m.stalk_length_m) return fail("--figo 0 needs a stalk width and length");
      if (auto s = check_mm("--stalk-width-mm", *m.stalk_width_m, 0.5, d_mm, true,
                            "narrower than --diameter-mm " + number(d_mm));
          !s)
        return s;
      if (auto s = check_mm("--stalk-length-mm", *m.stalk_length_m, 0.5, d_mm, false,
                            "at most --diameter-mm " + number(d_mm));
          !s)
        return s;
    } else {
      if (m.stalk_width_m) return fail("--stalk-width-mm applies only to --figo 0 (pedunculated) myomas");
      if (m.stalk_length_m) return fail("--stalk-length-mm applies only to --figo 0 (pedunculated) myomas");
    }
  } else {
    const PolypParams& q = p.polyp;
    if (auto s = check_mm("--length-mm", q.length_m, 1.0, 60.0); !s) return s;
    const double l_mm = q.length_m / kMm;
    const double w_hi = std::min(40.0, l_mm);
    const std::string w_why = "at most 40 mm and at most --length-mm " + number(l_mm) + ": a polyp is elongated";
    if (auto s = check_mm("--width-mm", q.width1_m, 0.5, w_hi, false, w_why); !s) return s;
    if (auto s = check_mm("--width-mm", q.width2_m, 0.5, w_hi, false, w_why); !s) return s;
    if (auto s = check_finite("--split-tip", q.split_tip); !s) return s;
    if (!(q.split_tip >= 0.0 && q.split_tip <= 0.3)) return range_error("--split-tip", q.split_tip, "[0, 0.3]");
    if (q.base == PolypBase::pedunculated) {
      if (!q.stalk_width_m || !q.stalk_length_m) return fail("--base pedunculated needs a stalk width and length");
      const double w_mm = std::max(q.width1_m, q.width2_m) / kMm;
      if (auto s = check_mm("--stalk-width-mm", *q.stalk_width_m, 0.2, w_mm, true,
                            "narrower than the body, --width-mm " + number(w_mm));
          !s)
        return s;
      if (auto s = check_mm("--stalk-length-mm", *q.stalk_length_m, 0.2, 0.8 * l_mm, false,
                            "at most 0.8 x --length-mm " + number(l_mm) + ", the body needs the rest");
          !s)
        return s;
    } else {
      if (q.stalk_width_m) return fail("--stalk-width-mm applies only to --base pedunculated polyps");
      if (q.stalk_length_m) return fail("--stalk-length-mm applies only to --base pedunculated polyps");
    }
  }
  if (!p.octaves) return fail("--octaves: no perturbation octaves set (call with_defaults)");
  if (p.octaves->size() > 8) return fail("--octaves: at most 8 octaves, got " + std::to_string(p.octaves->size()));
  double total = 0.0;
  for (const PerturbationOctave& o : *p.octaves) {
    const std::string pair = number(o.amplitude) + ":" + number(o.filter_length);
    if (!std::isfinite(o.amplitude) || !(o.amplitude >= 0.0 && o.amplitude <= 0.25))
      return fail("--octaves " + pair + ": amplitude " + number(o.amplitude) +
                  " is out of range: must be in [0, 0.25]");
    if (!std::isfinite(o.filter_length) || !(o.filter_length >= 0.01 && o.filter_length <= 0.5))
      return fail("--octaves " + pair + ": filter length " + number(o.filter_length) +
                  " is out of range: must be in [0.01, 0.5]");
    total += o.amplitude;
  }
  if (total > 0.25 + 1e-12)
    return fail("--octaves: the amplitudes sum to " + number(total) + ", out of range: must be in [0, 0.25]");
  return Status::ok();
}

Expected<Pathology> generate(const PathologyParams& input) {
  const PathologyParams params = with_defaults(input);
  if (auto s = validate(params); !s) return s.error();
  auto designed = design_profile(params);
  if (!designed) return designed.error();
  const Profile& profile = *designed;
  const std::uint32_t rings = params.rings, points = params.points;
  const Material material = params.type == PathologyType::myoma ? Material::myoma : Material::polyp;

  Pathology out;
  out.type = params.type;
  out.params = params;
  TriangleMesh& mesh = out.surface;
  const std::size_t nv = static_cast<std::size_t>(rings) * points + 1;
  const auto pole = static_cast<std::uint32_t>(nv - 1);
  auto vid = [points](std::uint32_t j, std::uint32_t i) { return j * points + (i % points); };

  // Grid vertices: ring j at t_j = j / rings, point i at phi_i = 2 pi i / points; pole at t = 1.
  std::vector<double> cos_phi(points), sin_phi(points);
  for (std::uint32_t i = 0; i < points; ++i) {
    const double phi = 2.0 * kPi * i / points;
    cos_phi[i] = std::cos(phi);
    sin_phi[i] = std::sin(phi);
  }
  mesh.vertices_m.resize(nv);
  out.skeleton_m.resize(rings);
  std::vector<double> ring_t(rings);
  for (std::uint32_t j = 0; j < rings; ++j) {
    ring_t[j] = static_cast<double>(j) / rings;
    const Vec2 c = profile.curve.evaluate(ring_t[j]);
    const double z = j == 0 ? 0.0 : c.y();  // the rim lies exactly on Σ
    out.skeleton_m[j] = Vec3(0.0, 0.0, z);
    for (std::uint32_t i = 0; i < points; ++i)
      mesh.vertices_m[vid(j, i)] = Vec3(c.x() * cos_phi[i], profile.aspect_y * c.x() * sin_phi[i], z);
  }
  mesh.vertices_m[pole] = Vec3(0.0, 0.0, profile.height_m);
  mesh.tissue.assign(nv, material);

  // Triangles: two per grid quad (counter-clockwise seen from outside), a fan at the pole.
  mesh.triangles.reserve(2 * static_cast<std::size_t>(rings - 1) * points + points);
  for (std::uint32_t j = 0; j + 1 < rings; ++j)
    for (std::uint32_t i = 0; i < points; ++i) {
      const std::uint32_t a = vid(j, i), b = vid(j, i + 1), c = vid(j + 1, i + 1), d = vid(j + 1, i);
      mesh.triangles.push_back({a, b, c});
      mesh.triangles.push_back({a, c, d});
    }
  for (std::uint32_t i = 0; i < points; ++i) mesh.triangles.push_back({vid(rings - 1, i), vid(rings - 1, i + 1), pole});
  out.rim.resize(points);
  for (std::uint32_t i = 0; i < points; ++i) out.rim[i] = vid(0, i);

  // Local radius r(p): distance to the vertex's skeleton point; the pole takes its ring's mean.
  out.local_radius_m.resize(nv);
  for (std::uint32_t j = 0; j < rings; ++j)
    for (std::uint32_t i = 0; i < points; ++i)
      out.local_radius_m[vid(j, i)] = (mesh.vertices_m[vid(j, i)] - out.skeleton_m[j]).norm();
  double last_ring_r = 0.0;
  for (std::uint32_t i = 0; i < points; ++i) last_ring_r += out.local_radius_m[vid(rings - 1, i)];
  out.local_radius_m[pole] = last_ring_r / points;

  // Nominal sizes (before perturbation).
  out.nominal_height_m = profile.height_m;
  out.nominal_max_width_m = 2.0 * profile.max_rho_m * std::max(1.0, profile.aspect_y);
  out.socket_semi_axis_x_m = profile.curve.evaluate(0.0).x();
  out.socket_semi_axis_y_m = profile.aspect_y * out.socket_semi_axis_x_m;

  // Perturbation d(p) = r(p) · taper(t) · sum_k a_k x_k along the undistorted normals.
  const base::Rng rng = base::Rng(params.seed).stream("pathology");
  const std::vector<double> relative =
      relative_displacement(rings, points, *params.octaves, rng.stream("perturbation"));
  const std::vector<Vec3> normals0 = vertex_normals(mesh);
  out.displacement_m.assign(nv, 0.0);
  double pole_relative = 0.0;
  for (std::uint32_t j = 0; j < rings; ++j) {
    const double taper = smoothstep(ring_t[j] / kRimTaper);
    for (std::uint32_t i = 0; i < points; ++i) {
      const std::uint32_t v = vid(j, i);
      out.displacement_m[v] = taper * out.local_radius_m[v] * relative[v];
      if (j + 1 == rings) pole_relative += relative[v] / points;
    }
  }
  out.displacement_m[pole] = out.local_radius_m[pole] * pole_relative;
  for (std::size_t v = 0; v < nv; ++v) mesh.vertices_m[v] += out.displacement_m[v] * normals0[v];
  // Split tip (polyps, the paper's "tip seems to split"): a vertical cleft across the tip along phi0,
  // deepest at the pole. It lowers points by depth · w(z) · g(phi) with w rising over a zone of 2 ·
  // depth, so z still rises along every meridian (slope of the lowering <= 0.75) and nothing folds.
  if (params.type == PathologyType::polyp && params.polyp.split_tip > 0.0) {
    base::Rng split = rng.stream("split");
    const double phi0 = 2.0 * kPi * split.uniform01();
    const double depth = params.polyp.split_tip * params.polyp.length_m;
    const double zone = 2.0 * depth;
    for (std::uint32_t j = 0; j < rings; ++j) {
      const double w = smoothstep((out.skeleton_m[j].z() - (profile.height_m - zone)) / zone);
      if (w <= 0.0) continue;
      for (std::uint32_t i = 0; i < points; ++i) {
        const double phi = 2.0 * kPi * i / points;
        mesh.vertices_m[vid(j, i)].z() -= depth * w * 0.5 * (1.0 + std::cos(2.0 * (phi - phi0)));
      }
    }
    mesh.vertices_m[pole].z() -= depth;
  }
  out.normals = vertex_normals(mesh);

  // Measured sizes.
  Vec3 lo = mesh.vertices_m[0], hi = mesh.vertices_m[0];
  for (const Vec3& v : mesh.vertices_m) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  out.height_m = hi.z();
  out.max_width_m = std::max(hi.x() - lo.x(), hi.y() - lo.y());

  // Mass-spring model: surface vertices (same indices), then skeleton points. The flat arrays are
  // filled directly at their exact sizes (what ModelBuilder would do, without regrowth and the copy
  // in build(); tests run the result through ModelBuilder::build's checks).
  const physics::MaterialPreset& preset = physics::preset(material);
  // The cap's fan triangles touch the origin and add nothing to the divergence sum, so the open
  // surface's sum is the capped volume.
  const double volume_m3 = enclosed_volume_m3(mesh);
  const std::size_t node_count = nv + rings;
  const double node_mass = preset.density_kg_m3 * volume_m3 / static_cast<double>(node_count);
  for (const Vec3& v : mesh.vertices_m)
    if (!v.allFinite()) return fail("pathology: a vertex is not finite (parameters out of the tested range)");
  if (!(node_mass > 0.0) || !std::isfinite(node_mass)) return fail("pathology: the designed volume is not positive");
  physics::Model& model = out.model;
  model.rest_position_m.resize(3 * node_count);
  for (std::size_t n = 0; n < node_count; ++n) {
    const Vec3& q = n < nv ? mesh.vertices_m[n] : out.skeleton_m[n - nv];
    for (int c = 0; c < 3; ++c) model.rest_position_m[3 * n + static_cast<std::size_t>(c)] = q[c];
  }
  model.inv_mass_per_kg.assign(node_count, 1.0 / node_mass);
  model.node_material.assign(node_count, material);
  const auto skeleton0 = static_cast<std::uint32_t>(nv);
  for (std::uint32_t v : out.rim) model.inv_mass_per_kg[v] = 0.0;  // held by the wall
  model.inv_mass_per_kg[skeleton0] = 0.0;

  const std::size_t spring_count = static_cast<std::size_t>(rings) * points * 2        // ring + meridian edges
                                   + 2 * static_cast<std::size_t>(rings - 1) * points  // quad diagonals
                                   + nv                                                // surface-skeleton
                                   + (rings - 1);                                      // skeleton
  model.spring_a.reserve(spring_count);
  model.spring_b.reserve(spring_count);
  model.spring_kind.reserve(spring_count);
  auto add = [&model](std::uint32_t a, std::uint32_t b, SpringKind kind) {
    model.spring_a.push_back(a);
    model.spring_b.push_back(b);
    model.spring_kind.push_back(kind);
  };
  // Grid edges: along each ring, along each meridian, meridians into the pole.
  for (std::uint32_t j = 0; j < rings; ++j)
    for (std::uint32_t i = 0; i < points; ++i) {
      add(vid(j, i), vid(j, i + 1), SpringKind::surface);
      add(vid(j, i), j + 1 < rings ? vid(j + 1, i) : pole, SpringKind::surface);
    }
  // Both diagonals of each quad: in-plane shear stiffness, without which a quad lattice is a mechanism.
  for (std::uint32_t j = 0; j + 1 < rings; ++j)
    for (std::uint32_t i = 0; i < points; ++i) {
      add(vid(j, i), vid(j + 1, i + 1), SpringKind::surface_shear);
      add(vid(j, i + 1), vid(j + 1, i), SpringKind::surface_shear);
    }
  for (std::uint32_t j = 0; j < rings; ++j)
    for (std::uint32_t i = 0; i < points; ++i) add(vid(j, i), skeleton0 + j, SpringKind::surface_skeleton);
  add(pole, skeleton0 + rings - 1, SpringKind::surface_skeleton);
  for (std::uint32_t j = 0; j + 1 < rings; ++j) add(skeleton0 + j, skeleton0 + j + 1, SpringKind::skeleton);

  // Rest lengths in the designed shape; stiffness from the mean grid edge (k = E h per class factor).
  const std::size_t s_count = model.spring_a.size();
  model.spring_rest_m.resize(s_count);
  double mean_edge = 0.0;
  std::size_t surface_edges = 0;
  for (std::size_t s = 0; s < s_count; ++s) {
    const Vec3 d = model.rest_position(model.spring_a[s]) - model.rest_position(model.spring_b[s]);
    model.spring_rest_m[s] = d.norm();
    if (model.spring_kind[s] == SpringKind::surface) {
      mean_edge += model.spring_rest_m[s];
      ++surface_edges;
    }
  }
  mean_edge /= static_cast<double>(surface_edges);
  const double k0 = physics::lattice_spring_stiffness(material, mean_edge);
  const SpringFactors f = spring_factors(material);
  double k_of[physics::kSpringKindCount] = {};
  double c_of[physics::kSpringKindCount] = {};
  k_of[static_cast<std::size_t>(SpringKind::surface)] = f.surface * k0;
  k_of[static_cast<std::size_t>(SpringKind::surface_skeleton)] = f.surface_skeleton * k0;
  k_of[static_cast<std::size_t>(SpringKind::skeleton)] = f.skeleton * k0;
  k_of[static_cast<std::size_t>(SpringKind::surface_shear)] = f.shear * k0;
  // A fraction of critical damping for two nodes of mass m on a spring k: c = 2 zeta sqrt(k m / 2).
  for (std::size_t k = 0; k < physics::kSpringKindCount; ++k)
    c_of[k] = 2.0 * preset.damping_ratio * std::sqrt(k_of[k] * node_mass / 2.0);
  model.spring_k_n_per_m.resize(s_count);
  model.spring_c_n_s_per_m.resize(s_count);
  model.spring_material.assign(s_count, material);
  for (std::size_t s = 0; s < s_count; ++s) {
    const auto kind = static_cast<std::size_t>(model.spring_kind[s]);
    model.spring_k_n_per_m[s] = k_of[kind];
    model.spring_c_n_s_per_m[s] = c_of[kind];
  }
  return out;
}

TriangleMesh capped_surface(const Pathology& pathology) {
  TriangleMesh mesh = pathology.surface;
  const auto centre = static_cast<std::uint32_t>(mesh.vertices_m.size());
  mesh.vertices_m.push_back(Vec3::Zero());
  if (!mesh.tissue.empty()) mesh.tissue.push_back(mesh.tissue.front());
  const std::size_t n = pathology.rim.size();
  // The disc faces -z: seen from below, the rim (CCW from +z) runs clockwise, so reverse it.
  for (std::size_t i = 0; i < n; ++i) mesh.triangles.push_back({centre, pathology.rim[(i + 1) % n], pathology.rim[i]});
  return mesh;
}

double enclosed_volume_m3(const TriangleMesh& mesh) {
  double six_volume = 0.0;
  for (const Triangle& t : mesh.triangles)
    six_volume += mesh.vertices_m[t[0]].dot(mesh.vertices_m[t[1]].cross(mesh.vertices_m[t[2]]));
  return six_volume / 6.0;
}

}  // namespace hysim::pathology
