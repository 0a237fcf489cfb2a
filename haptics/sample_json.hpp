// JSON text for samples and decoded reports (`hysim devices --monitor --json`, `--decode`), with
// user-boundary units: positions in mm, angles in degrees; numbers to 9 significant digits.
#pragma once

#include <span>
#include <string>

#include "haptics/profile.hpp"
#include "haptics/report_codec.hpp"
#include "haptics/sample.hpp"

namespace hysim::haptics {

//! {"device":..., "t_ms":..., "connected":..., "position":[x,y,z] (mm), "orientation":[w,x,y,z],
//!  "buttons":mask, ...rates, lens/oblique (deg), gripper, inflow, outflow}
std::string sample_json(const std::string& device, double t_ms, const DeviceSample& sample);

//! {"profile":..., "report_id":..., "length":..., "fields":{name: raw, ...}, "state":{...sample...}}
std::string decoded_report_json(const Profile& profile, std::span<const std::uint8_t> report,
                                const DecodeResult& result, const DeviceSample& sample);

}  // namespace hysim::haptics
