// Where pathologies may go: the extent of each cavity region and the clinical weights used when a
// case leaves the location to the seed. The placement rule (docs/scenarios.md): bases placed in
// one region lie side by side along the region's extent, so their diameters must sum to at most
// that extent.
#pragma once

#include <map>
#include <string>
#include <string_view>

#include "scenarios/pathology_params.hpp"

namespace hysim::scenarios {

//! Organ parameter values by name (cavity_length, ...), in the table's units (mm, deg).
using OrganValues = std::map<std::string, double, std::less<>>;

//! Length [mm] of a region along which bases can be laid side by side, from the organ's size.
double region_extent_mm(std::string_view region, const OrganValues& organ);

//! Relative frequency of a region as the origin of a pathology of this type (hysim's weights
//! from "mostly fundal, usually cornual" for polyps; myomas on the body walls), >= 0.
double region_weight(PathologyType type, std::string_view region);

}  // namespace hysim::scenarios
