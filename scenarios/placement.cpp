#include "scenarios/placement.hpp"

#include <numbers>

namespace hysim::scenarios {

namespace {
double get(const OrganValues& organ, std::string_view name) {
  const auto it = organ.find(name);
  return it == organ.end() ? 0.0 : it->second;
}
}  // namespace

double region_extent_mm(std::string_view region, const OrganValues& organ) {
  const double length = get(organ, "cavity_length");
  const double width = get(organ, "fundal_width");
  const double depth = get(organ, "ap_depth");
  const double canal = get(organ, "cervical_canal_length");
  const double canal_diameter = get(organ, "cervical_canal_diameter");
  // Fundus spans the fundal width; a cornu is a funnel whose opening spans the AP depth; the
  // walls run the cavity length; the isthmus is a ring between cavity and canal.
  if (region == "fundus") return width;
  if (region == "left-cornu" || region == "right-cornu") return depth;
  if (region == "anterior" || region == "posterior" || region == "left-wall" || region == "right-wall") return length;
  if (region == "isthmus") return std::numbers::pi * 0.5 * (depth + canal_diameter);
  if (region == "cervical-canal") return canal;
  return 0.0;
}

double region_weight(PathologyType type, std::string_view region) {
  struct Weight {
    std::string_view region;
    double polyp, myoma;
  };
  static constexpr Weight kWeights[] = {
      {"fundus", 30, 20},   {"left-cornu", 15, 5}, {"right-cornu", 15, 5},
      {"anterior", 10, 25}, {"posterior", 10, 25}, {"left-wall", 6, 8},
      {"right-wall", 6, 8}, {"isthmus", 6, 4},     {"cervical-canal", 2, 0},
  };
  for (const auto& w : kWeights)
    if (w.region == region) return type == PathologyType::polyp ? w.polyp : w.myoma;
  return 0.0;
}

}  // namespace hysim::scenarios
