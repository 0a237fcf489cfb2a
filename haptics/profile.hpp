// Device profiles as data: a TOML file maps USB VID/PID (+ HID usage) to a report layout, so a new
// HID device is a file, not code. Format: docs/haptics.md "Profiles".
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "base/expected.hpp"
#include "haptics/device_spec.hpp"

namespace hysim::haptics {

//! How a field's bytes are read: integers little/big endian, IEEE float, or a run of bits.
enum class FieldType : std::uint8_t { u8, i8, u16le, i16le, u16be, i16be, u32le, i32le, f32le, bits };

//! Where a decoded value goes (input reports), what is encoded (force output), or which spec field
//! a feature report fills. Values are SI after scale and units.
enum class Target : std::uint8_t {
  none,
  position_x,
  position_y,
  position_z,  // [m]
  orientation_w,
  orientation_x,
  orientation_y,
  orientation_z,  // unit quaternion, normalised per report
  translation_rate_x,
  translation_rate_y,
  translation_rate_z,  // [-1, 1]
  rotation_rate_x,
  rotation_rate_y,
  rotation_rate_z,  // [-1, 1]
  lens_rotation,
  oblique_angle,  // [rad]
  gripper,
  inflow,
  outflow,  // [0, 1]
  buttons,  // bits -> DeviceSample::buttons
  force_x,
  force_y,
  force_z,  // [N] (output)
  torque_x,
  torque_y,
  torque_z,  // [N·m] (output)
  spec_max_force,
  spec_max_torque,
  spec_max_stiffness,
  spec_max_damping,
  spec_device_damping,
  spec_workspace_radius,
  spec_sensed_dof,
  spec_actuated_dof,  // (feature)
};

//! Physical dimension of a unit or target, to reject e.g. a position in degrees.
enum class Dimension : std::uint8_t { none, length, angle, force, torque, stiffness, damping, count };

struct Field {
  std::string name;        //!< for messages and --decode output
  std::size_t offset = 0;  //!< byte offset from the start of the report (the report ID is byte 0)
  FieldType type = FieldType::u8;
  double scale = 1.0;       //!< raw count -> value in `units`
  std::string units = "1";  //!< unit of raw*scale: m mm um rad deg mrad N mN N*m mN*m N/m N*s/m 1
  double to_si = 1.0;       //!< factor from `units` to SI
  double dead_zone = 0.0;   //!< |raw*scale| <= dead_zone reads as 0 (in `units`)
  Target target = Target::none;
  unsigned bit = 0;           //!< bits: first bit within the byte at offset
  unsigned count = 0;         //!< bits: number of bits (= buttons)
  unsigned first_button = 0;  //!< bits: DeviceSample::buttons bit of the first bit
};

//! One report (input, output or feature) and its fields.
struct ReportLayout {
  std::uint8_t report_id = 0;  //!< 0: the device uses no report IDs (byte 0 is data)
  std::size_t size = 0;        //!< report length in bytes, including the ID byte when report_id != 0
  std::vector<Field> fields;
};

//! A fixed report sent when the device is opened (e.g. LED on).
struct FixedReport {
  std::string name;
  std::vector<std::uint8_t> bytes;
};

//! Which physical devices a profile applies to.
struct DeviceMatch {
  std::uint16_t vendor_id = 0;
  std::uint16_t product_id = 0;
  std::uint16_t usage_page = 0;  //!< 0: any
  std::uint16_t usage = 0;       //!< 0: any
  std::string model;             //!< model name for this VID/PID
};

struct Profile {
  std::string name;  //!< file stem, e.g. "spacemouse"
  std::string description;
  std::string source;  //!< file it came from
  DeviceSpec spec;     //!< units on every field; vendor/product filled per match
  std::vector<DeviceMatch> matches;
  std::vector<ReportLayout> inputs;    //!< several layouts may share a report ID (told apart by size)
  std::vector<ReportLayout> outputs;   //!< force output (at most one layout with force targets)
  std::vector<ReportLayout> features;  //!< feature reports filling the spec
  std::vector<FixedReport> on_open;
  double oblique_angle_rad = 0.0;  //!< scope oblique angle when no field reports it [rad]
  double stall_timeout_s = 0.0;    //!< no input for longer = stalled [s]; 0: device reports on change only
};

//! A loaded profile, or a one-line error naming file, line and field (bad_input).
Expected<Profile> parse_profile(std::string_view toml_text, const std::string& source_name);
//! Largest profile file read [bytes]; a larger one (or a pipe that never ends) is refused.
inline constexpr std::size_t kMaxProfileBytes = 1u << 20;
Expected<Profile> load_profile_file(const std::string& path);

//! Every *.toml of a directory; a bad file is reported and skipped, never fatal for the others.
struct ProfileSet {
  std::vector<Profile> profiles;
  std::vector<std::string> errors;
};
ProfileSet load_profile_dir(const std::string& directory);

//! $HYSIM_PROFILE_DIR if set, else the profiles shipped in the source tree (haptics/profiles).
std::string default_profile_dir();

const Profile* find_profile(const ProfileSet& set, std::string_view name);
//! The match of a profile for an enumerated device (usage 0 in the device info means unknown).
const DeviceMatch* find_match(const Profile& profile, std::uint16_t vendor_id, std::uint16_t product_id,
                              std::uint16_t usage_page, std::uint16_t usage);

const char* to_string(Target target);
const char* to_string(FieldType type);
std::size_t field_bytes(const Field& field);

}  // namespace hysim::haptics
