// The organ parameters and surface regions a case file may name, with their clinical ranges: the
// scenarios-side view of the uterus model's table (pathology/uterus.hpp), which owns the ranges.
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "base/expected.hpp"
#include "pathology/uterus.hpp"

namespace hysim::scenarios {

//! One anatomical parameter of the uterus model.
struct OrganParameterInfo {
  std::string_view name;     //!< e.g. "cavity_length"; the case key is name + "_" + unit
  double min = 0.0;          //!< smallest clinical value [unit]
  double max = 0.0;          //!< largest clinical value [unit]
  double default_value = 0;  //!< typical value [unit]
  std::string_view unit;     //!< "mm" or "deg"
  std::string_view source;   //!< where the range comes from
};

//! Every organ parameter, in the uterus model's order.
std::span<const OrganParameterInfo> organ_parameters();

//! The parameter whose name is `name`, if any.
std::optional<OrganParameterInfo> find_organ_parameter(std::string_view name);

//! The uterus model's parameters from values by table name in table units (mm, deg), checked by
//! the model's own validate (ranges and consistency).
Expected<pathology::OrganParams> to_organ_params(const std::map<std::string, double, std::less<>>& values);

//! The named surface regions of the cavity (fundus, left-cornu, ..., cervical-canal).
std::span<const std::string_view> region_names();

}  // namespace hysim::scenarios
