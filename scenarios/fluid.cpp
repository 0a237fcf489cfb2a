#include "scenarios/fluid.hpp"

namespace hysim::scenarios {

std::optional<Medium> medium_from_name(std::string_view name) {
  for (std::size_t i = 0; i < kMediumNames.size(); ++i)
    if (kMediumNames[i] == name) return static_cast<Medium>(i);
  return std::nullopt;
}

std::optional<Energy> energy_from_name(std::string_view name) {
  for (std::size_t i = 0; i < kEnergyNames.size(); ++i)
    if (kEnergyNames[i] == name) return static_cast<Energy>(i);
  return std::nullopt;
}

}  // namespace hysim::scenarios
