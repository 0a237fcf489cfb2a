// The distension medium and the electrosurgical energy of a case, with the published rules that tie
// them together (../shared/clinical-facts.md, "Operative hysteroscopy"): monopolar current needs an
// electrolyte-free medium (glycine 1.5 %, sorbitol 3 %, mannitol 5 %), bipolar current needs
// normal saline, a mechanical (cold) instrument works in either. The fluid-deficit limits follow the
// AAGL 2013 guideline: 1000 mL for the electrolyte-free media, 2500 mL for saline, in a healthy
// woman; the warning level is the guideline's limit for the elderly or with comorbidity (750 and
// 1500 mL). Mannitol 5 % is isotonic but electrolyte-free, so it dilutes sodium like the hypotonic
// media: its limits here are theirs (the cautious reading of the guideline).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace hysim::scenarios {

enum class Medium : std::uint8_t { glycine_1_5, sorbitol_3, mannitol_5, saline };
enum class Energy : std::uint8_t { monopolar, bipolar, cold };

inline constexpr std::array<std::string_view, 4> kMediumNames{"glycine-1.5", "sorbitol-3", "mannitol-5", "saline"};
inline constexpr std::array<std::string_view, 3> kEnergyNames{"monopolar", "bipolar", "cold"};

constexpr std::string_view to_string(Medium m) { return kMediumNames[static_cast<std::size_t>(m)]; }
constexpr std::string_view to_string(Energy e) { return kEnergyNames[static_cast<std::size_t>(e)]; }
std::optional<Medium> medium_from_name(std::string_view name);
std::optional<Energy> energy_from_name(std::string_view name);

constexpr bool electrolyte_free(Medium m) { return m != Medium::saline; }
//! Whether the energy may be used in the medium.
constexpr bool compatible(Medium m, Energy e) {
  return e == Energy::cold || (e == Energy::monopolar) == electrolyte_free(m);
}
//! The medium a case gets when it names none: glycine for monopolar current, else saline.
constexpr Medium default_medium(Energy e) { return e == Energy::monopolar ? Medium::glycine_1_5 : Medium::saline; }
//! The energy a case gets when it names none: monopolar for a resection (the loop electrode of a
//! resectoscope), none (cold) for an inspection.
constexpr Energy default_energy(bool resect) { return resect ? Energy::monopolar : Energy::cold; }
//! The guideline's deficit limits [mL] for a healthy woman (stop) and for the elderly or with
//! comorbidity (the warning level here).
constexpr double guideline_stop_ml(Medium m) { return electrolyte_free(m) ? 1000.0 : 2500.0; }
constexpr double guideline_warning_ml(Medium m) { return electrolyte_free(m) ? 750.0 : 1500.0; }

//! Mean arterial pressure of a healthy adult at rest (120/80 mmHg: 80 + 40 / 3) [mmHg].
inline constexpr double kDefaultMeanArterialPressureMmHg = 93.0;
inline constexpr double kMinMeanArterialPressureMmHg = 50.0;
inline constexpr double kMaxMeanArterialPressureMmHg = 140.0;
//! The least deficit limit a case may set [mL].
inline constexpr double kMinDeficitLimitMl = 100.0;

//! What a case says of its fluid (all filled in, defaults applied).
struct FluidSpec {
  Medium medium = Medium::saline;  //!< the default of a case without current (an inspection)
  double mean_arterial_pressure_mmhg = kDefaultMeanArterialPressureMmHg;
  double warning_ml = guideline_warning_ml(Medium::saline);  //!< deficit at which the HUD warns [mL]
  double stop_ml = guideline_stop_ml(Medium::saline);        //!< deficit at which the procedure stops [mL]
};

}  // namespace hysim::scenarios
