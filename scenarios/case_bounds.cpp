#include "scenarios/case_bounds.hpp"

#include <algorithm>

namespace hysim::scenarios {

namespace {
double at(const Range& r, double t) { return r.min + t * (r.max - r.min); }
}  // namespace

PathologyParameters materialize(const PathologySpec& spec, PathologyType type, PolypBase base, int figo,
                                const DimPicks& picks) {
  PathologyParameters p;
  p.type = type;
  p.octaves = spec.perturbation;
  if (type == PathologyType::polyp) {
    p.base = base;
    if (spec.length_mm || !spec.width1_mm) {
      p.length_mm = at(spec.length_mm.value_or(kDefaultPolypLengthMm), picks[kLength]);
      p.width1_mm = spec.width1_mm ? at(*spec.width1_mm, picks[kWidth1])
                                   : p.length_mm * at(kDefaultWidthOfLength, picks[kWidth1]);
      if (spec.width2_mm)
        p.width2_mm = at(*spec.width2_mm, picks[kWidth2]);
      else if (spec.width1_mm)
        p.width2_mm = p.width1_mm;  // width_mm: a round cross-section
      else
        p.width2_mm = p.width1_mm * at(kDefaultWidth2OfWidth1, picks[kWidth2]);
    } else {
      // Widths given, length not: an elongated polyp, longer than it is wide.
      p.width1_mm = at(*spec.width1_mm, picks[kWidth1]);
      p.width2_mm = spec.width2_mm ? at(*spec.width2_mm, picks[kWidth2]) : p.width1_mm;
      p.length_mm =
          std::min(kPolypLengthMm.hi, std::max(p.width1_mm, p.width2_mm) * at(kDefaultLengthOfWidth, picks[kLength]));
    }
    p.width1_mm = std::clamp(p.width1_mm, kPolypWidthMm.lo, kPolypWidthMm.hi);
    p.width2_mm = std::clamp(p.width2_mm, kPolypWidthMm.lo, kPolypWidthMm.hi);
    p.split_tip = spec.split_tip == SplitTip::yes;
    if (base == PolypBase::pedunculated) {
      const double narrow = std::min(p.width1_mm, p.width2_mm);
      p.stalk_width_mm = spec.stalk_width_mm ? at(*spec.stalk_width_mm, picks[kStalkWidth])
                                             : narrow * at(kDefaultStalkWidthOfBody, picks[kStalkWidth]);
      p.stalk_length_mm = spec.stalk_length_mm ? at(*spec.stalk_length_mm, picks[kStalkLength])
                                               : p.length_mm * at(kDefaultStalkLengthOfPolyp, picks[kStalkLength]);
    }
    return p;
  }
  p.diameter_mm = at(spec.diameter_mm.value_or(kDefaultMyomaDiameterMm), picks[kDiameter]);
  if (spec.intramural_fraction) {
    p.intramural_fraction = at(*spec.intramural_fraction, picks[kFraction]);
    p.figo = p.intramural_fraction < kFigo2MinFraction ? 1 : 2;
  } else {
    p.figo = figo;
    p.intramural_fraction = figo == 0   ? 0.0
                            : figo == 1 ? at(kDefaultFigo1Fraction, picks[kFraction])
                                        : at(kDefaultFigo2Fraction, picks[kFraction]);
  }
  if (p.figo == 0) {
    p.stalk_width_mm = spec.stalk_width_mm ? at(*spec.stalk_width_mm, picks[kStalkWidth])
                                           : p.diameter_mm * at(kDefaultStalkWidthOfBody, picks[kStalkWidth]);
    p.stalk_length_mm = spec.stalk_length_mm ? at(*spec.stalk_length_mm, picks[kStalkLength])
                                             : p.diameter_mm * at(kDefaultStalkLengthOfMyoma, picks[kStalkLength]);
  }
  return p;
}

std::vector<PathologyParameters> corner_cases(const PathologySpec& spec) {
  std::vector<PathologyParameters> out;
  std::vector<PathologyType> types;
  if (!spec.type || *spec.type == PathologyType::polyp) types.push_back(PathologyType::polyp);
  if (!spec.type || *spec.type == PathologyType::myoma) types.push_back(PathologyType::myoma);
  for (const auto type : types) {
    std::vector<PolypBase> bases{PolypBase::sessile};
    std::vector<int> figos{1};
    if (type == PathologyType::polyp) {
      if (!spec.base)
        bases.push_back(PolypBase::pedunculated);
      else
        bases = {*spec.base};
    } else {
      figos.clear();
      for (int t = 0; t < 3; ++t)
        if (spec.figo_mask & (1u << t)) figos.push_back(t);
    }
    for (const auto base : bases)
      for (const int figo : figos)
        for (unsigned corner = 0; corner < (1u << kDimCount); ++corner) {
          DimPicks picks{};
          for (std::size_t d = 0; d < kDimCount; ++d) picks[d] = (corner >> d) & 1u ? 1.0 : 0.0;
          out.push_back(materialize(spec, type, base, figo, picks));
        }
  }
  return out;
}

Bounds worst_bounds(const PathologySpec& spec) {
  Bounds b;
  for (const auto& p : corner_cases(spec)) {
    b.base_mm = std::max(b.base_mm, base_diameter_mm(p));
    b.protrusion_mm = std::max(b.protrusion_mm, protrusion_mm(p));
  }
  // A FIGO 1/2 chord is widest at a fraction of 0.5, which may lie inside a range, not at a corner.
  if (spec.type != PathologyType::polyp && (spec.figo_mask & 0b110)) {
    const Range f = spec.intramural_fraction.value_or(Range{kDefaultFigo1Fraction.min, kDefaultFigo2Fraction.max});
    if (f.min <= 0.5 && f.max >= 0.5)
      b.base_mm = std::max(b.base_mm, spec.diameter_mm.value_or(kDefaultMyomaDiameterMm).max);
  }
  return b;
}

}  // namespace hysim::scenarios
