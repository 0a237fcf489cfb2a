// Decoding HID reports into samples (and feature reports into a spec), encoding force commands
// into output reports, all driven by a Profile. No allocation: safe on a device I/O thread.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "base/expected.hpp"
#include "haptics/force_safety.hpp"
#include "haptics/profile.hpp"
#include "haptics/sample.hpp"

namespace hysim::haptics {

enum class DecodeError : std::uint8_t { none, empty, unknown_report_id, too_short };

struct DecodeResult {
  DecodeError error = DecodeError::none;
  std::uint8_t report_id = 0;
  std::size_t length = 0;                //!< bytes given
  std::size_t needed = 0;                //!< bytes the layout needs (too_short)
  const ReportLayout* layout = nullptr;  //!< the layout used (none on error)
  bool ok() const { return error == DecodeError::none; }
};

//! Decodes one input report (report ID first when the profile uses IDs) into sample; fields not in
//! this report keep their values. On error the sample is unchanged.
DecodeResult decode_report(const Profile& profile, std::span<const std::uint8_t> report, DeviceSample& sample);

//! A one-line description of a decode error, e.g. "report 1: 5 bytes, layout needs 7".
std::string describe(const DecodeResult& result, const Profile& profile);

//! The raw value of one field (counts, or the bits for a bits field), before scale; report must be long enough.
double raw_value(const Field& field, std::span<const std::uint8_t> report);
//! The SI value of one field (scale, dead zone, units).
double field_value(const Field& field, std::span<const std::uint8_t> report);

//! Encodes force/torque into the profile's output report; returns its length (0: no output report).
std::size_t encode_force(const Profile& profile, const SafeOutput& output, std::span<std::uint8_t> report);

//! Fills spec fields from a feature report; false if the report does not match a feature layout.
bool decode_feature(const Profile& profile, std::span<const std::uint8_t> report, DeviceSpec& spec);

//! Parses "01 64 00", "016400", "01:64:00" or "0x01,0x64" to bytes, or why not (bad_input).
Expected<std::vector<std::uint8_t>> parse_hex(std::string_view text);

}  // namespace hysim::haptics
