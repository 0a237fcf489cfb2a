// The parametric uterus and organs read from mesh files (see uterus.hpp and docs/fusion.md).
#include "pathology/uterus.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "pathology/mesh_check.hpp"
#include "pathology/mesh_io.hpp"
#include "pathology/mesh_query.hpp"

namespace hysim::pathology {
namespace {

constexpr double kPi = std::numbers::pi;

constexpr const char* kRegionNames[kRegionCount] = {"fundus",     "left-cornu", "right-cornu",
                                                    "anterior",   "posterior",  "left-wall",
                                                    "right-wall", "isthmus",    "cervical-canal"};

const OrganParamInfo kTable[] = {
    {"cavity_length", 25.0, 50.0, 35.0, "mm",
     "clinical-facts.md: uterus 70-80 mm fundus to external os (multiparous 73 +- 13) minus cervix ~30 mm and "
     "fundal wall 11-14 mm",
     &OrganParams::cavity_length_m, 1e-3},
    {"fundal_width", 18.0, 45.0, 28.0, "mm",
     "clinical-facts.md: cavity width at the fundus mean 27 (nulliparous) to 32 mm (Obstet Gynecol "
     "2010;116:305-310); upper end towards the intercornual range 31-61 mm",
     &OrganParams::fundal_width_m, 1e-3},
    {"cornual_depth", 2.0, 10.0, 5.0, "mm",
     "estimate (no figure in clinical-facts.md): depth of the funnel-shaped cornual recess holding the tubal "
     "ostium, measured above the fundal midline",
     &OrganParams::cornual_depth_m, 1e-3},
    {"ap_depth", 4.0, 22.0, 10.0, "mm",
     "clinical-facts.md: distended cavity 0.6-11.4 mL at 20 kPa (Bajka et al., Surg Endosc 2009); with the "
     "default length and width this depth range spans about that volume range",
     &OrganParams::ap_depth_m, 1e-3},
    {"cervical_canal_length", 20.0, 40.0, 30.0, "mm", "clinical-facts.md: cervix about 30 mm long",
     &OrganParams::cervical_canal_length_m, 1e-3},
    {"cervical_canal_diameter", 4.0, 10.0, 6.0, "mm",
     "estimate (no figure in clinical-facts.md): the distended canal passes hysteroscope sheaths of 3-5.5 mm",
     &OrganParams::cervical_canal_diameter_m, 1e-3},
    {"wall_thickness", 6.0, 20.0, 12.0, "mm", "clinical-facts.md: fundal wall mean 11-14 mm, range 6-20 mm",
     &OrganParams::wall_thickness_m, 1e-3},
    {"version_angle", -60.0, 60.0, 20.0, "deg",
     "clinical-facts.md: about 80 % anteverted (> 0), 20 % retroverted (< 0); the magnitude range is an "
     "estimate",
     &OrganParams::version_angle_deg, 1.0},
};

std::string format_number(double v) {
  std::ostringstream out;
  out.precision(6);
  out << v;
  return out.str();
}

// Cumulative arc-length parameterisation of the ellipse (a, b): N angles at equal arc length,
// symmetric about both axes (N a multiple of 4).
std::vector<double> equal_arc_angles(double a, double b, std::uint32_t n) {
  const int samples = 512;
  std::vector<double> cumulative(samples + 1, 0.0);
  for (int k = 1; k <= samples; ++k) {
    const double phi = 0.5 * kPi * (k - 0.5) / samples;
    cumulative[static_cast<std::size_t>(k)] = cumulative[static_cast<std::size_t>(k - 1)] +
                                              std::hypot(a * std::sin(phi), b * std::cos(phi)) * 0.5 * kPi / samples;
  }
  const std::uint32_t quarter = n / 4;
  std::vector<double> first(quarter + 1);
  for (std::uint32_t i = 0; i <= quarter; ++i) {
    const double target = cumulative.back() * i / quarter;
    const auto it = std::lower_bound(cumulative.begin(), cumulative.end(), target);
    const auto k = static_cast<std::size_t>(std::clamp<std::ptrdiff_t>(it - cumulative.begin(), 1, samples));
    const double f = (target - cumulative[k - 1]) / std::max(1e-300, cumulative[k] - cumulative[k - 1]);
    first[i] = 0.5 * kPi * (static_cast<double>(k - 1) + std::clamp(f, 0.0, 1.0)) / samples;
  }
  first[0] = 0.0;
  first[quarter] = 0.5 * kPi;
  std::vector<double> phi(n);
  for (std::uint32_t i = 0; i < quarter; ++i) {
    phi[i] = first[i];
    phi[quarter + i] = kPi - first[quarter - i];
    phi[2 * quarter + i] = kPi + first[i];
    phi[3 * quarter + i] = 2.0 * kPi - first[quarter - i];
  }
  return phi;
}

double ellipse_perimeter(double a, double b) {  // Ramanujan's second approximation
  const double h = (a - b) * (a - b) / ((a + b) * (a + b));
  return kPi * (a + b) * (1.0 + 3.0 * h / (10.0 + std::sqrt(4.0 - 3.0 * h)));
}

struct Ring {
  double a;     // half-width along x [m]
  double b;     // half-depth along y [m]
  double z;     // height on the axis [m]
  double lift;  // cornual lift amplitude [m], times cos^4(phi)
  enum Part : std::uint8_t { canal, body, cap } part;
  double u;  // position within its part, [0, 1)
};

// The cornual horn: z(theta) = h_cap sin(theta) + lift * bump(theta) along phi = 0.
constexpr double kHornEnd = 0.7;  // [rad] cap latitude where the cornual lift ends
double horn_bump(double theta) { return theta < kHornEnd ? std::sin(kPi * theta / kHornEnd) : 0.0; }

struct HornShape {
  double lift;   // [m]
  double theta;  // latitude of the ostium [rad]
};

// Lift amplitude that puts the ostium cornual_depth above the fundal midline (the cap's pole).
HornShape solve_horn(double h_cap, double cornual_depth) {
  auto peak = [&](double lift, double* theta_at) {
    double best = -1.0, best_t = 0.0;
    for (int k = 0; k <= 2000; ++k) {
      const double t = kHornEnd * k / 2000.0;
      const double v = h_cap * std::sin(t) + lift * horn_bump(t);
      if (v > best) best = v, best_t = t;
    }
    if (theta_at) *theta_at = best_t;
    return best - h_cap;
  };
  double lo = 0.0, hi = cornual_depth + 2.0 * h_cap + 1e-3;
  for (int it = 0; it < 80; ++it) {
    const double mid = 0.5 * (lo + hi);
    (peak(mid, nullptr) < cornual_depth ? lo : hi) = mid;
  }
  HornShape horn{0.5 * (lo + hi), 0.0};
  peak(horn.lift, &horn.theta);
  return horn;
}

Region wall_region(double x, double y, double a, double b) {
  if (std::abs(x) / std::max(a, 1e-12) >= std::abs(y) / std::max(b, 1e-12)) {
    return x < 0 ? Region::left_wall : Region::right_wall;
  }
  return y > 0 ? Region::anterior : Region::posterior;
}

Eigen::Matrix3d version_rotation(double angle_deg) {
  return Eigen::AngleAxisd(-angle_deg * kPi / 180.0, Vec3::UnitX()).toRotationMatrix();
}

}  // namespace

const char* to_string(Region region) {
  const auto i = static_cast<std::size_t>(region);
  return i < kRegionCount ? kRegionNames[i] : "unknown";
}

Expected<Region> region_from_string(std::string_view name) {
  for (std::size_t i = 0; i < kRegionCount; ++i)
    if (name == kRegionNames[i]) return static_cast<Region>(i);
  std::string list;
  for (std::size_t i = 0; i < kRegionCount; ++i) list += std::string(i ? ", " : "") + kRegionNames[i];
  return fail("unknown region '" + std::string(name) + "' (use one of: " + list + ")");
}

std::span<const OrganParamInfo> organ_param_table() { return kTable; }

const OrganParamInfo* find_organ_param(std::string_view name) {
  for (const auto& row : kTable)
    if (name == row.name) return &row;
  return nullptr;
}

double organ_param_value(const OrganParams& params, const OrganParamInfo& info) {
  return params.*(info.field) / info.to_si;
}

Status set_organ_param(OrganParams& params, std::string_view name, double value_in_unit) {
  const OrganParamInfo* info = find_organ_param(name);
  if (!info) {
    std::string list;
    for (const auto& row : kTable) list += std::string(list.empty() ? "" : ", ") + row.name;
    return fail("unknown organ parameter '" + std::string(name) + "' (use one of: " + list + ")");
  }
  if (!std::isfinite(value_in_unit) || value_in_unit < info->min || value_in_unit > info->max) {
    return fail(std::string(info->name) + " " + format_number(value_in_unit) + " is out of range: must be in [" +
                format_number(info->min) + ", " + format_number(info->max) + "] " + info->unit);
  }
  params.*(info->field) = value_in_unit * info->to_si;
  return Status::ok();
}

Status validate(const OrganParams& p) {
  for (const auto& row : kTable) {
    const double v = organ_param_value(p, row);
    // Compare with a relative slack so that mm -> m -> mm round trips do not fail at the bounds.
    const double slack = 1e-9 * std::max(1.0, std::abs(v));
    if (!std::isfinite(v) || v < row.min - slack || v > row.max + slack) {
      return fail(std::string(row.name) + " " + format_number(v) + " is out of range: must be in [" +
                  format_number(row.min) + ", " + format_number(row.max) + "] " + row.unit);
    }
  }
  if (p.points_per_ring < 16 || p.points_per_ring > 512 || p.points_per_ring % 4 != 0) {
    return fail("organ points_per_ring " + std::to_string(p.points_per_ring) +
                " is out of range: must be a multiple of 4 in [16, 512]");
  }
  if (p.cornual_depth_m > 0.3 * p.cavity_length_m) {
    return fail("cornual_depth " + format_number(p.cornual_depth_m * 1e3) + " mm is inconsistent: must be at most " +
                "0.3 x cavity_length = " + format_number(0.3 * p.cavity_length_m * 1e3) + " mm");
  }
  if (p.cervical_canal_diameter_m > 0.5 * p.fundal_width_m) {
    return fail("cervical_canal_diameter " + format_number(p.cervical_canal_diameter_m * 1e3) +
                " mm is inconsistent: must be at most half the fundal_width = " +
                format_number(0.5 * p.fundal_width_m * 1e3) + " mm");
  }
  if (p.ap_depth_m > p.fundal_width_m) {
    return fail("ap_depth " + format_number(p.ap_depth_m * 1e3) +
                " mm is inconsistent: must be at most the fundal_width = " + format_number(p.fundal_width_m * 1e3) +
                " mm (the distended cavity is wider than deep)");
  }
  return Status::ok();
}

OrganParams random_organ_params(base::Rng& rng) {
  for (int attempt = 0; attempt < 64; ++attempt) {
    OrganParams p;
    for (const auto& row : kTable) {
      double v = row.default_value;
      if (std::string_view(row.name) == "version_angle") {
        // 80 % anteverted (clinical-facts.md); magnitude around 20 deg, sd 12 deg, within [2, 60].
        const double sign = rng.uniform01() < 0.8 ? 1.0 : -1.0;
        double m = 0.0;
        do m = 20.0 + 12.0 * rng.normal();
        while (m < 2.0 || m > row.max);
        v = sign * m;
      } else {
        const double sd = (row.max - row.min) / 6.0;
        do v = row.default_value + sd * rng.normal();
        while (v < row.min || v > row.max);
      }
      p.*(row.field) = v * row.to_si;
    }
    if (validate(p)) return p;
  }
  return OrganParams{};
}

std::vector<Vec3> vertex_normals(const TriangleMesh& mesh) {
  std::vector<Vec3> n(mesh.vertex_count(), Vec3::Zero());
  for (const Triangle& t : mesh.triangles) {
    const Vec3 f = (mesh.vertices_m[t[1]] - mesh.vertices_m[t[0]]).cross(mesh.vertices_m[t[2]] - mesh.vertices_m[t[0]]);
    for (auto v : t) n[v] += f;
  }
  for (auto& v : n) {
    const double len = v.norm();
    if (len > 0) v /= len;
  }
  return n;
}

Expected<Organ> build_organ(const OrganParams& params) {
  if (Status ok = validate(params); !ok) return ok.error();
  const double L = params.cavity_length_m;
  const double Lc = params.cervical_canal_length_m;
  const double rc = 0.5 * params.cervical_canal_diameter_m;
  const double r_os = 0.8 * rc;  // the external and internal os are narrower than the fusiform canal
  const double B = 0.5 * params.ap_depth_m;
  const double t = params.wall_thickness_m;
  const double h_cap = 0.6 * B;  // fundal dome height
  const HornShape horn = solve_horn(h_cap, params.cornual_depth_m);
  const double A = 0.5 * params.fundal_width_m / std::cos(horn.theta);  // ostia at x = +-fundal_width/2
  const std::uint32_t n = params.points_per_ring;
  const double h = ellipse_perimeter(A, B) / n;  // target edge length [m]
  const double z_b = Lc + L - h_cap;             // top of the body, base of the fundal dome

  // Rings of the cavity surface from the external os up to (not including) the fundal pole.
  std::vector<Ring> rings;
  const auto n_canal = static_cast<int>(std::max(3.0, std::ceil(Lc / h)));
  for (int k = 0; k < n_canal; ++k) {
    const double z = Lc * k / n_canal;
    const double r = rc * (0.8 + 0.2 * std::sin(kPi * z / Lc));
    rings.push_back({r, r, z, 0.0, Ring::canal, static_cast<double>(k) / n_canal});
  }
  const auto n_body = static_cast<int>(std::max(3.0, std::ceil((z_b - Lc) / h)));
  for (int k = 0; k < n_body; ++k) {
    const double u = static_cast<double>(k) / n_body;
    const double s = std::sin(0.5 * kPi * u);
    rings.push_back(
        {r_os + (A - r_os) * std::pow(s, 1.5), r_os + (B - r_os) * s, Lc + u * (z_b - Lc), 0.0, Ring::body, u});
  }
  double horn_arc = 0.0;  // arc length of the cap along phi = 0, to size its ring count
  for (int k = 1; k <= 400; ++k) {
    auto pt = [&](double th) {
      return Eigen::Vector2d(A * std::cos(th), h_cap * std::sin(th) + horn.lift * horn_bump(th));
    };
    horn_arc += (pt(0.5 * kPi * k / 400) - pt(0.5 * kPi * (k - 1) / 400)).norm();
  }
  const auto n_cap = static_cast<int>(std::max(4.0, std::ceil(horn_arc / h)));
  std::vector<double> cap_theta;
  for (int k = 0; k < n_cap; ++k) {
    const double th = 0.5 * kPi * k / n_cap;
    cap_theta.push_back(th);
    rings.push_back({A * std::cos(th), B * std::cos(th), z_b + h_cap * std::sin(th), horn.lift * horn_bump(th),
                     Ring::cap, static_cast<double>(k) / n_cap});
  }
  const double h_outer = h_cap + t + 1.2 * horn.lift;  // outer dome clears the cornual horns

  // Each ring spaces its points at equal arc length around its own ellipse (no slivers in the
  // round canal, none at the narrow ends of the flat cavity).
  std::vector<std::vector<double>> ring_phi;
  ring_phi.reserve(rings.size());
  for (const Ring& r : rings) ring_phi.push_back(equal_arc_angles(r.a, r.b, n));
  const auto K = static_cast<std::uint32_t>(rings.size());
  const auto n_annulus = static_cast<std::uint32_t>(std::max(0.0, std::ceil(t / h) - 1.0));

  Organ organ;
  organ.params = params;
  organ.source = "parametric";
  TriangleMesh& m = organ.mesh;
  // Vertex blocks: cavity rings, cavity pole, outer rings, outer pole, annulus rings.
  const std::uint32_t inner0 = 0, inner_pole = K * n, outer0 = inner_pole + 1, outer_pole = outer0 + K * n,
                      annulus0 = outer_pole + 1;
  const std::uint32_t total = annulus0 + n_annulus * n;
  m.vertices_m.resize(total);
  m.tissue.assign(total, Tissue::myometrium);
  organ.region.assign(total, Region::cervical_canal);
  organ.cavity.assign(total, 0);
  organ.wall_partner.assign(total, -1);

  for (std::uint32_t k = 0; k < K; ++k) {
    const Ring& r = rings[k];
    const std::vector<double>& phi = ring_phi[k];
    for (std::uint32_t i = 0; i < n; ++i) {
      const double c = std::cos(phi[i]), s = std::sin(phi[i]);
      const double c4 = c * c * c * c;
      const std::uint32_t vi = inner0 + k * n + i, vo = outer0 + k * n + i;
      m.vertices_m[vi] = Vec3(r.a * c, r.b * s, r.z + r.lift * c4);
      if (r.part == Ring::cap) {
        const double th = cap_theta[static_cast<std::size_t>(k) - (K - static_cast<std::size_t>(n_cap))];
        m.vertices_m[vo] = Vec3((A + t) * std::cos(th) * c, (B + t) * std::cos(th) * s, z_b + h_outer * std::sin(th));
      } else {
        m.vertices_m[vo] = Vec3((r.a + t) * c, (r.b + t) * s, r.z);
      }
      m.tissue[vi] = Tissue::endometrium;
      organ.cavity[vi] = 1;
      organ.wall_partner[vi] = static_cast<std::int32_t>(vo);
    }
  }
  m.vertices_m[inner_pole] = Vec3(0, 0, Lc + L);
  m.vertices_m[outer_pole] = Vec3(0, 0, z_b + h_outer);
  m.tissue[inner_pole] = Tissue::endometrium;
  organ.cavity[inner_pole] = 1;
  organ.wall_partner[inner_pole] = static_cast<std::int32_t>(outer_pole);
  for (std::uint32_t j = 0; j < n_annulus; ++j) {
    const double f = static_cast<double>(j + 1) / (n_annulus + 1);
    for (std::uint32_t i = 0; i < n; ++i) {
      const double angle = ring_phi[0][i];
      m.vertices_m[annulus0 + j * n + i] = Vec3((r_os + f * t) * std::cos(angle), (r_os + f * t) * std::sin(angle), 0);
    }
  }

  // Triangles: outer tube outward, cavity tube reversed (its normals face the cavity), poles, annulus.
  auto ring_id = [n](std::uint32_t base, std::uint32_t k, std::uint32_t i) { return base + k * n + (i % n); };
  m.triangles.reserve(4 * static_cast<std::size_t>(K + n_annulus + 1) * n);
  for (std::uint32_t k = 0; k + 1 < K; ++k) {
    for (std::uint32_t i = 0; i < n; ++i) {
      m.triangles.push_back({ring_id(outer0, k, i), ring_id(outer0, k, i + 1), ring_id(outer0, k + 1, i + 1)});
      m.triangles.push_back({ring_id(outer0, k, i), ring_id(outer0, k + 1, i + 1), ring_id(outer0, k + 1, i)});
      m.triangles.push_back({ring_id(inner0, k, i), ring_id(inner0, k + 1, i + 1), ring_id(inner0, k, i + 1)});
      m.triangles.push_back({ring_id(inner0, k, i), ring_id(inner0, k + 1, i), ring_id(inner0, k + 1, i + 1)});
    }
  }
  for (std::uint32_t i = 0; i < n; ++i) {
    m.triangles.push_back({ring_id(outer0, K - 1, i), ring_id(outer0, K - 1, i + 1), outer_pole});
    m.triangles.push_back({ring_id(inner0, K - 1, i), inner_pole, ring_id(inner0, K - 1, i + 1)});
  }
  // Annulus rings j = 0 (cavity ring 0) .. n_annulus + 1 (outer ring 0), facing -z.
  auto annulus_id = [&](std::uint32_t j, std::uint32_t i) {
    if (j == 0) return ring_id(inner0, 0, i);
    if (j == n_annulus + 1) return ring_id(outer0, 0, i);
    return ring_id(annulus0, j - 1, i);
  };
  for (std::uint32_t j = 0; j <= n_annulus; ++j) {
    for (std::uint32_t i = 0; i < n; ++i) {
      m.triangles.push_back({annulus_id(j, i), annulus_id(j + 1, i + 1), annulus_id(j + 1, i)});
      m.triangles.push_back({annulus_id(j, i), annulus_id(j, i + 1), annulus_id(j + 1, i + 1)});
    }
  }

  // Ostia: the cap vertices at the horn's peak latitude on phi = pi (left) and phi = 0 (right).
  std::uint32_t ostium_ring = K - static_cast<std::uint32_t>(n_cap);
  for (std::uint32_t k = K - static_cast<std::uint32_t>(n_cap); k < K; ++k)
    if (m.vertices_m[ring_id(inner0, k, 0)].z() > m.vertices_m[ring_id(inner0, ostium_ring, 0)].z()) ostium_ring = k;
  const std::uint32_t left_vertex = ring_id(inner0, ostium_ring, n / 2);
  const std::uint32_t right_vertex = ring_id(inner0, ostium_ring, 0);

  // Regions of the cavity vertices; outer vertices take their partner's region.
  const double cornu_radius = std::max(0.3 * params.fundal_width_m, params.cornual_depth_m);
  const Vec3 left_pos = m.vertices_m[left_vertex], right_pos = m.vertices_m[right_vertex];
  for (std::uint32_t k = 0; k < K; ++k) {
    const Ring& r = rings[k];
    for (std::uint32_t i = 0; i < n; ++i) {
      const std::uint32_t v = ring_id(inner0, k, i);
      const Vec3& x = m.vertices_m[v];
      Region reg = Region::cervical_canal;
      if (r.part == Ring::body && r.u < 0.25) {
        reg = Region::isthmus;
      } else if (r.part != Ring::canal) {
        if ((x - left_pos).norm() < cornu_radius) {
          reg = Region::left_cornu;
        } else if ((x - right_pos).norm() < cornu_radius) {
          reg = Region::right_cornu;
        } else if (r.part == Ring::cap) {
          reg = Region::fundus;
        } else {
          reg = wall_region(x.x(), x.y(), r.a, r.b);
        }
      }
      organ.region[v] = reg;
      organ.region[ring_id(outer0, k, i)] = reg;
    }
  }
  organ.region[inner_pole] = Region::fundus;
  organ.region[outer_pole] = Region::fundus;

  // Cavity volume before rotation: origin at the external os, so the os disc adds nothing.
  double six_volume = 0.0;
  for (const Triangle& tri : m.triangles) {
    if (tri[0] < outer0 && tri[1] < outer0 && tri[2] < outer0) {
      six_volume += m.vertices_m[tri[0]].dot(m.vertices_m[tri[1]].cross(m.vertices_m[tri[2]]));
    }
  }
  organ.cavity_volume_m3 = std::abs(six_volume) / 6.0;

  // Version: tilt about x through the external os.
  const Eigen::Matrix3d R = version_rotation(params.version_angle_deg);
  for (auto& v : m.vertices_m) v = R * v;
  organ.axis = R * Vec3::UnitZ();
  const std::vector<Vec3> normals = vertex_normals(m);
  organ.left_ostium = {m.vertices_m[left_vertex], normals[left_vertex], left_vertex};
  organ.right_ostium = {m.vertices_m[right_vertex], normals[right_vertex], right_vertex};
  organ.wall_thickness_m = params.wall_thickness_m;
  organ.free_depth_m = params.ap_depth_m;
  return organ;
}

Expected<Organ> organ_from_mesh(TriangleMesh mesh, const std::string& name) {
  const MeshReport report = check_mesh(mesh);
  if (!report.closed_oriented_manifold()) {
    return fail(name + ": not a closed, oriented 2-manifold organ mesh: " + report.summary());
  }
  if (!report.degenerate_triangles.empty()) {
    return fail(name + ": organ mesh has " + std::to_string(report.degenerate_triangles.size()) +
                " degenerate (zero-area) triangle(s), first " + std::to_string(report.degenerate_triangles.front()));
  }
  if (report.components != 1) {
    return fail(name + ": organ mesh has " + std::to_string(report.components) +
                " separate parts; it must be one closed surface");
  }
  if (auto hits = self_intersections(mesh, 1); hits.any()) {
    return fail(name + ": organ mesh intersects itself (" + std::to_string(hits.pair_count) +
                " triangle pairs, first " + std::to_string(hits.pairs[0].first) + " and " +
                std::to_string(hits.pairs[0].second) + ")");
  }
  Organ organ;
  organ.from_file = true;
  organ.source = name;
  const std::size_t nv = mesh.vertex_count();
  const std::vector<Vec3> normals = vertex_normals(mesh);
  const MeshQuery query(mesh);
  Eigen::AlignedBox3d box;
  for (const auto& v : mesh.vertices_m) box.extend(v);
  const double eps = 1e-6 * box.diagonal().norm();
  // Cavity vertices: looking along the outward normal one sees the wall again.
  organ.cavity.assign(nv, 0);
  std::size_t cavity_count = 0;
  for (std::size_t v = 0; v < nv; ++v) {
    if (normals[v].squaredNorm() == 0) continue;
    // Nine rays in a 25 degree cone around the normal, majority vote: a cavity vertex may look out
    // through the os along one line, but not along most of a cone.
    const Vec3 tangent = normals[v].unitOrthogonal();
    const Vec3 bitangent = normals[v].cross(tangent);
    int hits = 0;
    for (int r = 0; r < 9; ++r) {
      const double angle = 2.0 * kPi * (r + 0.37) / 8.0;
      const Vec3 dir = r == 8 ? Vec3(normals[v] + 0.013 * tangent + 0.007 * bitangent)
                              : Vec3(normals[v] + 0.466 * (std::cos(angle) * tangent + std::sin(angle) * bitangent));
      hits += query.ray(mesh.vertices_m[v] + eps * normals[v], dir, 0.0, std::numeric_limits<double>::infinity())
                  .has_value();
    }
    if (hits >= 5) {
      organ.cavity[v] = 1;
      ++cavity_count;
    }
  }
  // A cavity vertex may look straight out of the os (the fundal midpoint down the canal): let clear
  // neighbourhood majorities (>= 3/4) overrule the ray, twice.
  {
    std::vector<std::vector<std::uint32_t>> neighbours(nv);
    for (const Triangle& tri : mesh.triangles)
      for (std::size_t k = 0; k < 3; ++k) neighbours[tri[k]].push_back(tri[(k + 1) % 3]);
    for (int pass = 0; pass < 2; ++pass) {
      std::vector<std::uint8_t> next = organ.cavity;
      for (std::size_t v = 0; v < nv; ++v) {
        if (neighbours[v].empty()) continue;
        std::size_t yes = 0;
        for (auto u : neighbours[v]) yes += organ.cavity[u];
        const double f = static_cast<double>(yes) / static_cast<double>(neighbours[v].size());
        if (f >= 0.75) next[v] = 1;
        if (f <= 0.25) next[v] = 0;
      }
      organ.cavity = std::move(next);
    }
    cavity_count = static_cast<std::size_t>(std::count(organ.cavity.begin(), organ.cavity.end(), 1));
  }
  if (cavity_count == 0) {
    return fail(name +
                ": organ mesh has no cavity: it must be the closed wall of a hollow organ (cavity surface "
                "and outer surface joined at the external os)");
  }
  if (cavity_count == nv) return fail(name + ": organ mesh has no outer surface (every vertex faces a cavity)");
  mesh.tissue.assign(nv, Tissue::myometrium);
  for (std::size_t v = 0; v < nv; ++v)
    if (organ.cavity[v]) mesh.tissue[v] = Tissue::endometrium;

  // Regions from fractions of the cavity's z extent matching the default parametric organ.
  double z0 = std::numeric_limits<double>::infinity(), z1 = -z0;
  Vec3 centroid = Vec3::Zero();
  for (std::size_t v = 0; v < nv; ++v) {
    if (!organ.cavity[v]) continue;
    z0 = std::min(z0, mesh.vertices_m[v].z());
    z1 = std::max(z1, mesh.vertices_m[v].z());
    centroid += mesh.vertices_m[v];
  }
  centroid /= static_cast<double>(cavity_count);
  const double span = z1 - z0;
  double half_width = 0.0, half_depth = 0.0;
  for (std::size_t v = 0; v < nv; ++v) {
    if (!organ.cavity[v]) continue;
    half_width = std::max(half_width, std::abs(mesh.vertices_m[v].x() - centroid.x()));
    half_depth = std::max(half_depth, std::abs(mesh.vertices_m[v].y() - centroid.y()));
  }
  // Ostia: the highest-and-most-lateral cavity vertex on each side.
  std::int64_t left = -1, right = -1;
  double best_left = -std::numeric_limits<double>::infinity(), best_right = best_left;
  for (std::size_t v = 0; v < nv; ++v) {
    if (!organ.cavity[v]) continue;
    const Vec3& x = mesh.vertices_m[v];
    const double lateral = x.x() - centroid.x();
    const double score = (x.z() - z0) + std::abs(lateral);
    if (lateral < 0 && score > best_left) best_left = score, left = static_cast<std::int64_t>(v);
    if (lateral > 0 && score > best_right) best_right = score, right = static_cast<std::int64_t>(v);
  }
  if (left < 0 || right < 0) return fail(name + ": organ cavity has no left and right side to place the ostia");
  const auto lv = static_cast<std::uint32_t>(left), rv = static_cast<std::uint32_t>(right);
  organ.left_ostium = {mesh.vertices_m[lv], normals[lv], lv};
  organ.right_ostium = {mesh.vertices_m[rv], normals[rv], rv};
  const double cornu_radius = 0.6 * half_width;
  organ.region.assign(nv, Region::cervical_canal);
  std::vector<std::uint32_t> outer;
  for (std::size_t v = 0; v < nv; ++v)
    if (!organ.cavity[v]) outer.push_back(static_cast<std::uint32_t>(v));
  organ.wall_partner.assign(nv, -1);
  for (std::size_t v = 0; v < nv; ++v) {
    if (!organ.cavity[v]) continue;
    const Vec3& x = mesh.vertices_m[v];
    const double f = (x.z() - z0) / std::max(span, 1e-12);
    Region reg;
    if (f < 0.45) {
      reg = Region::cervical_canal;
    } else if (f < 0.55) {
      reg = Region::isthmus;
    } else if ((x - organ.left_ostium.position_m).norm() < cornu_radius) {
      reg = Region::left_cornu;
    } else if ((x - organ.right_ostium.position_m).norm() < cornu_radius) {
      reg = Region::right_cornu;
    } else if (f > 0.88) {
      reg = Region::fundus;
    } else {
      reg = wall_region(x.x() - centroid.x(), x.y() - centroid.y(), half_width, half_depth);
    }
    organ.region[v] = reg;
    double best = std::numeric_limits<double>::infinity();
    for (auto o : outer) {
      const double d = (mesh.vertices_m[o] - x).squaredNorm();
      if (d < best) best = d, organ.wall_partner[v] = static_cast<std::int32_t>(o);
    }
  }
  for (auto o : outer) {
    // Outer vertices take the region of the nearest cavity vertex's band.
    const double f = (mesh.vertices_m[o].z() - z0) / std::max(span, 1e-12);
    organ.region[o] = f < 0.45 ? Region::cervical_canal : (f < 0.55 ? Region::isthmus : Region::fundus);
    if (f >= 0.55 && f <= 0.88) {
      const Vec3& x = mesh.vertices_m[o];
      organ.region[o] = wall_region(x.x() - centroid.x(), x.y() - centroid.y(), half_width, half_depth);
    }
  }
  // The wall and the free depth, measured (a file has no parameters): medians, so a few vertices
  // near the os or a horn do not decide them.
  std::vector<double> walls, depths;
  for (std::size_t v = 0; v < nv; ++v) {
    if (!organ.cavity[v] || organ.wall_partner[v] < 0) continue;
    walls.push_back((mesh.vertices_m[v] - mesh.vertices_m[static_cast<std::size_t>(organ.wall_partner[v])]).norm());
    if (organ.region[v] == Region::cervical_canal || normals[v].squaredNorm() == 0) continue;
    const Vec3 n = normals[v].normalized();
    if (const auto hit = query.ray(mesh.vertices_m[v] + eps * n, n, 0.0, std::numeric_limits<double>::infinity()))
      depths.push_back(hit->t);
  }
  const auto median = [](std::vector<double>& x, double fallback) {
    if (x.empty()) return fallback;
    std::nth_element(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(x.size() / 2), x.end());
    return x[x.size() / 2];
  };
  organ.wall_thickness_m = median(walls, OrganParams{}.wall_thickness_m);
  organ.free_depth_m = median(depths, OrganParams{}.ap_depth_m);
  organ.axis = Vec3::UnitZ();
  double six_volume = 0.0;
  for (const Triangle& tri : mesh.triangles)
    if (organ.cavity[tri[0]] && organ.cavity[tri[1]] && organ.cavity[tri[2]])
      six_volume += mesh.vertices_m[tri[0]].dot(mesh.vertices_m[tri[1]].cross(mesh.vertices_m[tri[2]]));
  organ.cavity_volume_m3 = std::abs(six_volume) / 6.0;  // approximate: the os opening is not closed exactly
  organ.mesh = std::move(mesh);
  return organ;
}

Status check_organ_size(const TriangleMesh& mesh, const std::string& name) {
  Eigen::AlignedBox3d box;
  for (const auto& v : mesh.vertices_m) box.extend(v);
  const double across_mm = box.diagonal().norm() * 1e3;
  if (across_mm >= kOrganAcrossMinMm && across_mm <= kOrganAcrossMaxMm) return Status::ok();
  std::ostringstream what;
  what.precision(4);
  what << name << ": the organ is " << across_mm << " mm across";
  const auto fits = [](double mm) { return mm >= kOrganAcrossMinMm && mm <= kOrganAcrossMaxMm; };
  if (fits(across_mm * 1000))
    what << ", 1000x too small for a uterus: is the file in metres?";
  else if (fits(across_mm * 10))
    what << ", 10x too small for a uterus: is the file in centimetres?";
  else if (fits(across_mm / 1000))
    what << ", 1000x too large for a uterus: is the file in micrometres?";
  what << " (allowed: a mesh in millimetres, " << kOrganAcrossMinMm << " to " << kOrganAcrossMaxMm
       << " mm across its bounding box)";
  return fail(what.str());
}

Expected<Organ> load_organ(const std::filesystem::path& path) {
  auto mesh = read_mesh(path);
  if (!mesh) return mesh.error();
  const std::string name = "'" + path.string() + "'";
  if (auto size = check_organ_size(*mesh, name); !size) return size.error();
  return organ_from_mesh(std::move(*mesh), name);
}

}  // namespace hysim::pathology
