// Profile designs. Myomas are exact circles (rational quadratic arcs): a sphere of the requested
// diameter, cut by Σ at the intramural depth and joined to the wall by a small concave fillet, or
// sitting on a straight peduncle (FIGO 0). Polyps are clamped cubic B-splines with empirically chosen
// control points (a teardrop: broad or stalked base, widest at about 60 % of the length, rounded tip).
#include "pathology/profile.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hysim::pathology {

namespace {

constexpr double kPi = std::numbers::pi;

// A chain of rational quadratic Bézier pieces (each a circular arc or a line), G1 at the joints,
// merged into one NURBS with double interior knots spaced by arc length.
class ConicChain {
 public:
  explicit ConicChain(Vec2 start) {
    points_.push_back(start);
    weights_.push_back(1.0);
  }

  // Circular arc around `center` from the current point to angle `to` [rad] (sweeping from the current
  // point's angle, signed sweep `sweep`), split into pieces of at most 90 degrees.
  void arc(const Vec2& center, double radius, double from, double sweep) {
    const int pieces = std::max(1, static_cast<int>(std::ceil(std::abs(sweep) / (kPi / 2) - 1e-12)));
    const double step = sweep / pieces;
    for (int k = 0; k < pieces; ++k) {
      const double a0 = from + step * k;
      const double a1 = a0 + step;
      const double half = 0.5 * step;
      const double mid = a0 + half;
      const Vec2 middle = center + radius / std::cos(half) * Vec2(std::cos(mid), std::sin(mid));
      const Vec2 end = center + radius * Vec2(std::cos(a1), std::sin(a1));
      add_piece(middle, std::cos(half), end, radius * std::abs(step));
    }
  }

  void line(const Vec2& end) {
    const Vec2 start = points_.back();
    add_piece(0.5 * (start + end), 1.0, end, (end - start).norm());
  }

  std::size_t piece_count() const { return lengths_.size(); }

  // Parameter values where each piece starts, after normalisation.
  Expected<NurbsCurve> build(std::vector<double>* piece_starts) const {
    double total = 0.0;
    for (double length : lengths_) total += length;
    std::vector<double> knots = {0.0, 0.0, 0.0};
    double s = 0.0;
    if (piece_starts) piece_starts->clear();
    for (std::size_t k = 0; k < lengths_.size(); ++k) {
      if (piece_starts) piece_starts->push_back(s / total);
      s += lengths_[k];
      const double u = k + 1 == lengths_.size() ? 1.0 : s / total;
      knots.push_back(u);
      knots.push_back(u);
    }
    knots.push_back(1.0);  // clamped end: 3 ones (one already there)
    return NurbsCurve::create(2, points_, weights_, knots);
  }

 private:
  void add_piece(const Vec2& middle, double weight, const Vec2& end, double length) {
    points_.push_back(middle);
    weights_.push_back(weight);
    points_.push_back(end);
    weights_.push_back(1.0);
    lengths_.push_back(length);
  }

  std::vector<Vec2> points_;
  std::vector<double> weights_;
  std::vector<double> lengths_;
};

// Sphere of radius R centred at (0, zc) cut by Σ, joined to Σ by a concave fillet of radius rf
// tangent to both: the mucosa folds from the wall onto the myoma without a crease at the socket.
Expected<Profile> sessile_myoma(double radius, double center_z) {
  const double rf = 0.04 * radius;  // small: widens the base by < 4 % of the diameter
  const double rho_c = std::sqrt((radius + rf) * (radius + rf) - (rf - center_z) * (rf - center_z));
  const Vec2 fillet_center(rho_c, rf);
  const Vec2 sphere_center(0.0, center_z);
  const Vec2 u = (sphere_center - fillet_center).normalized();  // fillet centre -> sphere centre
  double fillet_end = std::atan2(u.y(), u.x());                 // in (pi/2, 3pi/2) mod 2pi
  if (fillet_end > -kPi / 2) fillet_end -= 2 * kPi;             // sweep clockwise from -pi/2
  const double sphere_start = std::atan2(-u.y(), -u.x());
  ConicChain chain(Vec2(rho_c, 0.0));
  chain.arc(fillet_center, rf, -kPi / 2, fillet_end + kPi / 2);
  const std::size_t first_sphere_piece = chain.piece_count();
  chain.arc(sphere_center, radius, sphere_start, kPi / 2 - sphere_start);
  std::vector<double> starts;
  auto curve = chain.build(&starts);
  if (!curve) return curve.error();
  Profile profile{*curve};
  profile.height_m = center_z + radius;
  profile.sphere_radius_m = radius;
  profile.sphere_center_z_m = center_z;
  profile.sphere_start_t = starts.at(first_sphere_piece);
  // Widest: the equator if the sphere part reaches it, else its lowest point; the fillet narrows
  // from the socket inwards, so the socket competes too.
  const double sphere_widest = sphere_start <= 0.0 ? radius : radius * std::cos(sphere_start);
  profile.max_rho_m = std::max(rho_c, sphere_widest);
  return profile;
}

// FIGO 0: sphere of radius R whose bottom is `stalk_length` above Σ, on a straight peduncle of
// radius a, joined by a concave fillet (radius <= a, shrunk until the straight part is >= 30 % of the
// stalk length).
Expected<Profile> pedunculated_myoma(double radius, double stalk_radius, double stalk_length) {
  const double center_z = stalk_length + radius;
  double rf = std::min(stalk_radius, 0.25 * radius);
  double line_top = 0.0;
  for (int k = 0; k < 60; ++k, rf *= 0.5) {
    line_top = center_z - std::sqrt((radius + rf) * (radius + rf) - (stalk_radius + rf) * (stalk_radius + rf));
    if (line_top >= 0.3 * stalk_length) break;
  }
  const Vec2 fillet_center(stalk_radius + rf, line_top);
  const Vec2 sphere_center(0.0, center_z);
  const Vec2 u = (sphere_center - fillet_center).normalized();
  const double fillet_end = std::atan2(u.y(), u.x());  // in (pi/2, pi)
  const double sphere_start = std::atan2(-u.y(), -u.x());
  ConicChain chain(Vec2(stalk_radius, 0.0));
  chain.line(Vec2(stalk_radius, line_top));
  chain.arc(fillet_center, rf, kPi, fillet_end - kPi);
  const std::size_t first_sphere_piece = chain.piece_count();
  chain.arc(sphere_center, radius, sphere_start, kPi / 2 - sphere_start);
  std::vector<double> starts;
  auto curve = chain.build(&starts);
  if (!curve) return curve.error();
  Profile profile{*curve};
  profile.height_m = center_z + radius;
  profile.sphere_radius_m = radius;
  profile.sphere_center_z_m = center_z;
  profile.sphere_start_t = starts.at(first_sphere_piece);
  profile.stalk_end_t = starts.at(1);
  profile.stalk_rho_m = stalk_radius;
  profile.max_rho_m = radius;  // the sphere starts below its equator (sphere_start < 0)
  return profile;
}

// Polyp: clamped cubic B-spline in units of (half width, length). Three consecutive control points at
// rho = 1 make the widest ring exactly the requested width (convex hull property); control z values
// rise monotonically so the profile never folds; the last two share z = 1 so the tip is smooth.
Expected<Profile> polyp(const PolypParams& p) {
  const double half_w1 = 0.5 * p.width1_m;
  const double length = p.length_m;
  std::vector<Vec2> unit;
  double stalk_rho = 0.0;
  double stalk_end_t = 0.0;
  if (p.base == PolypBase::sessile) {
    unit = {{0.75, 0.0}, {0.80, 0.12}, {1.0, 0.30}, {1.0, 0.50}, {1.0, 0.70}, {0.60, 1.0}, {0.0, 1.0}};
  } else {
    // Stalk: four control points on rho = stalk, so the first span is exactly the straight stalk.
    const double s = *p.stalk_width_m / std::max(p.width1_m, p.width2_m);
    const double k = *p.stalk_length_m / length;
    const double h = 1.0 - k;
    unit = {
        {s, 0.0},    {s, 0.45 * k}, {s, 0.9 * k}, {s, k}, {1.0, k + 0.25 * h}, {1.0, k + 0.45 * h}, {1.0, k + 0.65 * h},
        {0.60, 1.0}, {0.0, 1.0}};
    stalk_rho = s * half_w1;
    stalk_end_t = 1.0 / 6.0;  // first interior knot of 9 control points, degree 3
  }
  std::vector<Vec2> points;
  for (const Vec2& q : unit) points.emplace_back(q.x() * half_w1, q.y() * length);
  auto curve = NurbsCurve::clamped_uniform(3, std::move(points));
  if (!curve) return curve.error();
  Profile profile{*curve};
  profile.aspect_y = p.width2_m / p.width1_m;
  profile.height_m = length;
  profile.stalk_end_t = stalk_end_t;
  profile.stalk_rho_m = stalk_rho;
  profile.max_rho_m = half_w1;  // three control points at rho = 1, all others inside
  return profile;
}

}  // namespace

Expected<Profile> design_profile(const PathologyParams& params) {
  Expected<Profile> profile = fail("unknown pathology type");
  if (params.type == PathologyType::myoma) {
    const MyomaParams& m = params.myoma;
    const double radius = 0.5 * m.diameter_m;
    if (m.figo == 0) {
      profile = pedunculated_myoma(radius, 0.5 * *m.stalk_width_m, *m.stalk_length_m);
    } else {
      profile = sessile_myoma(radius, radius * (1.0 - 2.0 * m.intramural_fraction));
    }
  } else {
    profile = polyp(params.polyp);
  }
  return profile;
}

}  // namespace hysim::pathology
