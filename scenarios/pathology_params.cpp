#include "scenarios/pathology_params.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace hysim::scenarios {

namespace {
std::string mm(double v) {
  std::ostringstream out;
  out << v << " mm";
  return out.str();
}
std::string below(double v) { return "below " + mm(v); }
}  // namespace

std::optional<Inconsistency> check_consistency(const PathologyParameters& p) {
  const bool stalked = (p.type == PathologyType::polyp && p.base == PolypBase::pedunculated) ||
                       (p.type == PathologyType::myoma && p.figo == 0);
  if (p.type == PathologyType::polyp) {
    const double narrow = std::min(p.width1_mm, p.width2_mm);
    if (stalked && p.stalk_width_mm >= narrow)
      return Inconsistency{"stalk_width_mm",
                           "stalk " + mm(p.stalk_width_mm) + " is not narrower than the polyp body " + mm(narrow),
                           below(narrow)};
    if (stalked && p.stalk_length_mm >= p.length_mm)
      return Inconsistency{"stalk_length_mm",
                           "stalk " + mm(p.stalk_length_mm) + " is not shorter than the polyp " + mm(p.length_mm),
                           below(p.length_mm)};
  } else {
    if (p.figo == 0 && p.intramural_fraction != 0.0)
      return Inconsistency{"intramural_fraction", "a FIGO 0 myoma lies entirely in the cavity", "0 for FIGO 0"};
    if (p.figo == 1 && !(p.intramural_fraction < kFigo2MinFraction))
      return Inconsistency{"intramural_fraction", "FIGO 1 is less than 50 % intramural", "0 to below 0.5 for FIGO 1"};
    if (p.figo == 2 &&
        !(p.intramural_fraction >= kFigo2MinFraction && kIntramuralFraction.contains(p.intramural_fraction)))
      return Inconsistency{"intramural_fraction", "FIGO 2 is at least 50 % intramural", "0.5 to below 0.95 for FIGO 2"};
    if (stalked && p.stalk_width_mm >= p.diameter_mm)
      return Inconsistency{"stalk_width_mm",
                           "stalk " + mm(p.stalk_width_mm) + " is not narrower than the myoma " + mm(p.diameter_mm),
                           below(p.diameter_mm)};
    if (stalked && p.stalk_length_mm > p.diameter_mm)
      return Inconsistency{
          "stalk_length_mm",
          "stalk " + mm(p.stalk_length_mm) + " is longer than the myoma's diameter " + mm(p.diameter_mm),
          "up to " + mm(p.diameter_mm)};
  }
  return std::nullopt;
}

double base_diameter_mm(const PathologyParameters& p) {
  if (p.type == PathologyType::polyp)
    return p.base == PolypBase::pedunculated ? p.stalk_width_mm : std::max(p.width1_mm, p.width2_mm);
  if (p.figo == 0) return p.stalk_width_mm;
  // Chord of a sphere cut at depth f*D below its top: 2 sqrt(h (D - h)) with h = (1 - f) D.
  const double f = p.intramural_fraction;
  return 2.0 * p.diameter_mm * std::sqrt(std::max(0.0, f * (1.0 - f)));
}

double protrusion_mm(const PathologyParameters& p) {
  if (p.type == PathologyType::polyp) return p.length_mm;
  return (1.0 - p.intramural_fraction) * p.diameter_mm + (p.figo == 0 ? p.stalk_length_mm : 0.0);
}

std::string_view to_string(PathologyType type) { return type == PathologyType::myoma ? "myoma" : "polyp"; }
std::string_view to_string(PolypBase base) { return base == PolypBase::sessile ? "sessile" : "pedunculated"; }

}  // namespace hysim::scenarios
