#include "scenarios/pathology_params.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace hysim::scenarios {

pathology::PathologyParams to_designer(const PathologyParameters& p) {
  constexpr double kM = 1e-3;  // [m/mm]
  pathology::PathologyParams d;
  d.seed = p.shape_seed;
  d.octaves = p.octaves;
  if (p.type == PathologyType::myoma) {
    d.type = pathology::PathologyType::myoma;
    d.myoma.diameter_m = p.diameter_mm * kM;
    // FIGO 0 by type; FIGO 1/2 through the drawn fraction (figo = -1), not the designer's stand-in.
    d.myoma.figo = p.figo == 0 ? 0 : -1;
    d.myoma.intramural_fraction = p.figo == 0 ? 0.0 : p.intramural_fraction;
    if (p.figo == 0) {
      d.myoma.stalk_width_m = p.stalk_width_mm * kM;
      d.myoma.stalk_length_m = p.stalk_length_mm * kM;
    }
  } else {
    d.type = pathology::PathologyType::polyp;
    d.polyp.length_m = p.length_mm * kM;
    d.polyp.width1_m = p.width1_mm * kM;
    d.polyp.width2_m = p.width2_mm * kM;
    d.polyp.base =
        p.base == PolypBase::pedunculated ? pathology::PolypBase::pedunculated : pathology::PolypBase::sessile;
    d.polyp.split_tip = p.split_tip ? kSplitTipDepth : 0.0;
    if (p.base == PolypBase::pedunculated) {
      d.polyp.stalk_width_m = p.stalk_width_mm * kM;
      d.polyp.stalk_length_m = p.stalk_length_mm * kM;
    }
  }
  return d;
}

namespace {
// The designer names parameters by their `hysim generate` flags; a case file by its keys.
struct FlagKey {
  std::string_view flag, key;
};
constexpr FlagKey kFlagKeys[] = {
    {"--stalk-width-mm", "stalk_width_mm"},
    {"--stalk-length-mm", "stalk_length_mm"},
    {"--intramural-fraction", "intramural_fraction"},
    {"--diameter-mm", "diameter_mm"},
    {"--length-mm", "length_mm"},
    {"--width-mm", "width_mm"},
    {"--split-tip", "split_tip"},
    {"--figo", "figo"},
    {"--base", "base"},
    {"--octaves", "perturbation"},
};

Inconsistency from_designer(std::string message) {
  Inconsistency out;
  std::size_t first = std::string::npos;
  for (const auto& fk : kFlagKeys) {
    for (std::size_t at = message.find(fk.flag); at != std::string::npos; at = message.find(fk.flag, at)) {
      if (at < first || (at == first && out.key.empty())) {
        first = at;
        out.key = std::string(fk.key);
      }
      message.replace(at, fk.flag.size(), fk.key);
      at += fk.key.size();
    }
  }
  // "... is out of range: must be in [a, b] mm (why)": the part after "must be" is what is allowed.
  const auto must = message.find(": must be ");
  if (must != std::string::npos) {
    out.allowed = message.substr(must + 10);
    message = message.substr(0, must);
  }
  out.message = message;
  return out;
}
}  // namespace

std::optional<Inconsistency> check_consistency(const PathologyParameters& p) {
  if (p.type == PathologyType::myoma) {
    if (p.figo == 0 && p.intramural_fraction != 0.0)
      return Inconsistency{"intramural_fraction", "a FIGO 0 myoma lies entirely in the cavity", "0 for FIGO 0"};
    if (p.figo == 1 && !(p.intramural_fraction < kFigo2MinFraction))
      return Inconsistency{"intramural_fraction", "FIGO 1 is less than 50 % intramural", "0 to below 0.5 for FIGO 1"};
    if (p.figo == 2 && !(p.intramural_fraction >= kFigo2MinFraction))
      return Inconsistency{"intramural_fraction", "FIGO 2 is at least 50 % intramural", "0.5 to below 0.95 for FIGO 2"};
  }
  const Status status = pathology::validate(pathology::with_defaults(to_designer(p)));
  if (status) return std::nullopt;
  return from_designer(status.error().message);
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
