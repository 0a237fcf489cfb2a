#include "scenarios/organ_limits.hpp"

#include <array>
#include <vector>

#include "pathology/uterus.hpp"

namespace hysim::scenarios {

namespace {
// Views of the uterus model's table (pathology/uterus.hpp), the one place the ranges live.
const std::vector<OrganParameterInfo>& table() {
  static const std::vector<OrganParameterInfo> rows = [] {
    std::vector<OrganParameterInfo> out;
    for (const auto& row : pathology::organ_param_table())
      out.push_back({row.name, row.min, row.max, row.default_value, row.unit, row.source});
    return out;
  }();
  return rows;
}

const std::array<std::string_view, pathology::kRegionCount>& regions() {
  static const auto names = [] {
    std::array<std::string_view, pathology::kRegionCount> out{};
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = pathology::to_string(static_cast<pathology::Region>(i));
    return out;
  }();
  return names;
}
}  // namespace

std::span<const OrganParameterInfo> organ_parameters() { return table(); }

std::optional<OrganParameterInfo> find_organ_parameter(std::string_view name) {
  for (const auto& p : table())
    if (p.name == name) return p;
  return std::nullopt;
}

std::span<const std::string_view> region_names() { return regions(); }

Expected<pathology::OrganParams> to_organ_params(const std::map<std::string, double, std::less<>>& values) {
  pathology::OrganParams params;
  for (const auto& [name, value] : values)
    if (auto s = pathology::set_organ_param(params, name, value); !s) return s.error();
  if (auto s = pathology::validate(params); !s) return s.error();
  return params;
}

}  // namespace hysim::scenarios
