// A fully specified pathology as a session uses it (in the physician's terms, millimetres), its
// consistency rules, and the size of its base on the cavity wall (for placement).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "pathology/designer.hpp"

namespace hysim::scenarios {

enum class PathologyType { myoma, polyp };
enum class PolypBase { sessile, pedunculated };

//! One concrete pathology: every field set, every value inside its range.
struct PathologyParameters {
  PathologyType type = PathologyType::polyp;
  std::string region;  //!< surface region of the origin point, e.g. "fundus"
  // Myoma
  double diameter_mm = 0.0;          //!< sphere diameter [mm]
  int figo = 1;                      //!< FIGO submucosal type 0, 1 or 2
  double intramural_fraction = 0.0;  //!< fraction of the diameter below the wall, [0, 0.95)
  // Polyp
  double length_mm = 0.0;  //!< along the axis [mm]
  double width1_mm = 0.0;  //!< cross-section width [mm]
  double width2_mm = 0.0;  //!< second width of an elliptical cross-section [mm]
  PolypBase base = PolypBase::sessile;
  bool split_tip = false;  //!< the paper's "tip seems to split"
  // Peduncle (pedunculated polyp, FIGO 0 myoma); zero otherwise
  double stalk_width_mm = 0.0;   //!< [mm]
  double stalk_length_mm = 0.0;  //!< [mm]
  std::uint64_t shape_seed = 0;  //!< seed of the designer's perturbation (drawn from the session seed)
  //! The perturbation's octaves (amplitude relative to the local radius, filter length relative to
  //! the grid); nullopt: the type's default (pathology::default_octaves), empty: undistorted.
  std::optional<std::vector<pathology::PerturbationOctave>> octaves;
};

//! Depth of the tip's cleft relative to the length when split_tip is set (the designer allows
//! [0, 0.3]; hysim's choice, the middle of that range).
inline constexpr double kSplitTipDepth = 0.15;

//! The designer's parameters (SI, metres) for this pathology; defaults (octaves, resolution)
//! still to be filled by pathology::with_defaults.
pathology::PathologyParams to_designer(const PathologyParameters& p);

//! A parameter's limits: lo <= v <= hi, or lo <= v < hi when hi_open.
struct Limit {
  double lo = 0.0;
  double hi = 0.0;
  bool hi_open = false;
  bool contains(double v) const { return v >= lo && (hi_open ? v < hi : v <= hi); }
};

// Ranges of the pathology designer in mm; polyp widths from the seed paper section 2.2.
inline constexpr Limit kMyomaDiameterMm{2.0, 100.0};
inline constexpr Limit kPolypLengthMm{1.0, 60.0};
inline constexpr Limit kPolypWidthMm{1.0, 40.0};
inline constexpr Limit kStalkWidthMm{0.5, 40.0};
inline constexpr Limit kStalkLengthMm{0.5, 60.0};
inline constexpr Limit kIntramuralFraction{0.0, 0.95, true};
//! FIGO 1 is < 50 % intramural, FIGO 2 >= 50 % (Lasmar et al. 2011 classification).
inline constexpr double kFigo2MinFraction = 0.5;

//! Which rule a parameter set breaks: the case key to blame, what is wrong, what is allowed.
struct Inconsistency {
  std::string key;
  std::string message;
  std::string allowed;
};

//! Checks the pathology: the fraction must match the FIGO type (the classification, checked here),
//! then everything the designer checks (pathology::validate: ranges, stalk narrower than the
//! body, ...), its flag names translated to case keys; returns the first rule broken, or nothing.
std::optional<Inconsistency> check_consistency(const PathologyParameters& p);

//! Diameter of the pathology's footprint on the wall [mm]: the stalk of a pedunculated one, the
//! widest cross-section of a sessile polyp, the chord at the wall of a FIGO 1/2 myoma sphere.
double base_diameter_mm(const PathologyParameters& p);

//! Largest extent of the pathology into the cavity [mm] (polyp length; myoma part above the wall
//! plus the stalk).
double protrusion_mm(const PathologyParameters& p);

std::string_view to_string(PathologyType type);
std::string_view to_string(PolypBase base);

}  // namespace hysim::scenarios
