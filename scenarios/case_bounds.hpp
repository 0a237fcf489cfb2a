// From a [[pathology]] entry's ranges to concrete parameters: the one mapping the resolver draws
// through and the validator checks at the corners, so validated cases always resolve consistently.
#pragma once

#include <array>
#include <vector>

#include "scenarios/case.hpp"

namespace hysim::scenarios {

//! The drawn dimensions of a pathology, in drawing order.
enum PathologyDim : std::size_t {
  kLength,
  kWidth1,
  kWidth2,
  kStalkWidth,
  kStalkLength,
  kDiameter,
  kFraction,
  kDimCount
};

//! Where in its range each dimension lies, 0 (min) .. 1 (max).
using DimPicks = std::array<double, kDimCount>;

// Clinical defaults for what a case leaves out (docs/scenarios.md, seed paper section 2.2).
inline constexpr Range kDefaultPolypLengthMm{5.0, 15.0};     //!< "rarely over 15 mm"
inline constexpr Range kDefaultWidthOfLength{0.4, 0.8};      //!< width / length of an elongated polyp
inline constexpr Range kDefaultLengthOfWidth{1.25, 2.5};     //!< length / widest width, widths given
inline constexpr Range kDefaultWidth2OfWidth1{0.7, 1.0};     //!< ellipticity of the cross-section
inline constexpr Range kDefaultStalkWidthOfBody{0.25, 0.5};  //!< stalk width / narrowest body width
inline constexpr Range kDefaultStalkLengthOfPolyp{0.2, 0.4};
inline constexpr Range kDefaultMyomaDiameterMm{8.0, 25.0};  //!< fits the smallest organ's walls
inline constexpr Range kDefaultStalkLengthOfMyoma{0.1, 0.3};
inline constexpr Range kDefaultFigo1Fraction{0.05, 0.45};
inline constexpr Range kDefaultFigo2Fraction{0.5, 0.85};
//! FIGO 0 : 1 : 2 among hysteroscopic myomectomies (Lasmar et al. 2011, 465 myomas).
inline constexpr std::array<double, 3> kFigoWeights{86.0, 298.0, 81.0};

//! The parameters for one choice of type, base and FIGO type and one position in every range.
//! The region is left empty (placement decides it).
PathologyParameters materialize(const PathologySpec& spec, PathologyType type, PolypBase base, int figo,
                                const DimPicks& picks);

//! Every corner of the entry's ranges, for every type, base and FIGO type it allows.
std::vector<PathologyParameters> corner_cases(const PathologySpec& spec);

//! The largest base diameter and protrusion [mm] the entry can produce.
struct Bounds {
  double base_mm = 0.0;
  double protrusion_mm = 0.0;
};
Bounds worst_bounds(const PathologySpec& spec);

}  // namespace hysim::scenarios
