#include "scenarios/organ_limits.hpp"

#include <array>

namespace hysim::scenarios {

namespace {
// Ranges from ../shared/clinical-facts.md (the uterus section); the cavity is distended.
constexpr std::array<OrganParameterInfo, 8> kOrgan{{
    {"cavity_length", 30.0, 55.0, 40.0, "mm",
     "body length of a 70-80 mm uterus less a ~30 mm cervix, distended (clinical-facts.md)"},
    {"fundal_width", 20.0, 45.0, 30.0, "mm", "cavity width at the fundus, mean 27-32 mm (Obstet Gynecol 2010;116:305)"},
    {"cornual_depth", 3.0, 15.0, 8.0, "mm", "cornual recess towards the tubal ostium (intercornual 31-61 mm)"},
    {"ap_depth", 8.0, 25.0, 15.0, "mm", "antero-posterior cavity depth at distension (Bajka et al. 2009)"},
    {"cervical_canal_length", 20.0, 40.0, 30.0, "mm", "cervix about 30 mm long (clinical-facts.md)"},
    {"cervical_canal_diameter", 3.0, 10.0, 6.0, "mm", "distended endocervical canal"},
    {"wall_thickness", 6.0, 20.0, 12.0, "mm", "fundal wall 11-14 mm mean, range 6-20 mm (clinical-facts.md)"},
    {"version_angle", -60.0, 60.0, 20.0, "deg", "positive anteverted (about 80 %), negative retroverted"},
}};

constexpr std::array<std::string_view, 9> kRegions{"fundus",     "left-cornu", "right-cornu",
                                                   "anterior",   "posterior",  "left-wall",
                                                   "right-wall", "isthmus",    "cervical-canal"};
}  // namespace

std::span<const OrganParameterInfo> organ_parameters() { return kOrgan; }

std::optional<OrganParameterInfo> find_organ_parameter(std::string_view name) {
  for (const auto& p : kOrgan)
    if (p.name == name) return p;
  return std::nullopt;
}

std::span<const std::string_view> region_names() { return kRegions; }

}  // namespace hysim::scenarios
