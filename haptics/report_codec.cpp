#include "haptics/report_codec.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

namespace hysim::haptics {
namespace {

std::uint32_t le(std::span<const std::uint8_t> r, std::size_t at, std::size_t n) {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < n; ++i) v |= static_cast<std::uint32_t>(r[at + i]) << (8 * i);
  return v;
}

std::uint32_t be(std::span<const std::uint8_t> r, std::size_t at, std::size_t n) {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < n; ++i) v = (v << 8) | r[at + i];
  return v;
}

std::size_t layout_bytes(const ReportLayout& layout) {
  std::size_t n = 0;
  for (const Field& f : layout.fields) n = std::max(n, f.offset + field_bytes(f));
  return n;
}

// Picks the layout for a report: an exact size match first, else the longest that fits.
const ReportLayout* choose(const std::vector<ReportLayout>& layouts, std::uint8_t id, std::size_t length,
                           bool& id_known, std::size_t& needed) {
  const ReportLayout* best = nullptr;
  id_known = false;
  needed = 0;
  for (const ReportLayout& l : layouts) {
    if (l.report_id != id) continue;
    id_known = true;
    if (l.size == length) return &l;
    const std::size_t need = layout_bytes(l);
    if (need <= length && (!best || l.size > best->size)) best = &l;
    if (needed == 0 || need < needed) needed = need;
  }
  return best;
}

double clamp(double v, double lo, double hi) { return std::min(hi, std::max(lo, v)); }

}  // namespace

double raw_value(const Field& f, std::span<const std::uint8_t> r) {
  switch (f.type) {
    case FieldType::u8:
      return r[f.offset];
    case FieldType::i8:
      return static_cast<std::int8_t>(r[f.offset]);
    case FieldType::u16le:
      return le(r, f.offset, 2);
    case FieldType::i16le:
      return static_cast<std::int16_t>(le(r, f.offset, 2));
    case FieldType::u16be:
      return be(r, f.offset, 2);
    case FieldType::i16be:
      return static_cast<std::int16_t>(be(r, f.offset, 2));
    case FieldType::u32le:
      return le(r, f.offset, 4);
    case FieldType::i32le:
      return static_cast<std::int32_t>(le(r, f.offset, 4));
    case FieldType::f32le:
      return std::bit_cast<float>(le(r, f.offset, 4));
    case FieldType::bits: {
      std::uint64_t v = 0;
      for (std::size_t i = 0; i < field_bytes(f); ++i) v |= static_cast<std::uint64_t>(r[f.offset + i]) << (8 * i);
      v >>= f.bit;
      const std::uint64_t mask = f.count >= 32 ? 0xffffffffull : ((1ull << f.count) - 1);
      return static_cast<double>(v & mask);
    }
  }
  return 0.0;
}

double field_value(const Field& f, std::span<const std::uint8_t> r) {
  double v = raw_value(f, r) * f.scale;
  if (std::fabs(v) <= f.dead_zone) v = 0.0;  // dead zone in the field's own units
  return v * f.to_si;
}

DecodeResult decode_report(const Profile& profile, std::span<const std::uint8_t> report, DeviceSample& sample) {
  DecodeResult res;
  res.length = report.size();
  if (report.empty()) {
    res.error = DecodeError::empty;
    return res;
  }
  // Profiles whose reports have IDs read byte 0 as the ID; an ID-less profile has report_id 0.
  const bool uses_ids =
      std::any_of(profile.inputs.begin(), profile.inputs.end(), [](const ReportLayout& l) { return l.report_id != 0; });
  res.report_id = uses_ids ? report[0] : 0;
  bool known = false;
  const ReportLayout* layout = choose(profile.inputs, res.report_id, report.size(), known, res.needed);
  if (!layout) {
    res.error = known ? DecodeError::too_short : DecodeError::unknown_report_id;
    return res;
  }
  res.layout = layout;

  DeviceSample s = sample;
  std::array<double, 4> q = s.orientation_wxyz;
  bool has_orientation = false;
  for (const Field& f : layout->fields) {
    if (f.target == Target::buttons) {
      const auto bits = static_cast<std::uint32_t>(raw_value(f, report));
      const std::uint32_t mask = (f.count >= 32 ? 0xffffffffu : ((1u << f.count) - 1u)) << f.first_button;
      s.buttons = (s.buttons & ~mask) | ((bits << f.first_button) & mask);
      continue;
    }
    const double v = field_value(f, report);
    switch (f.target) {
      case Target::position_x:
        s.position_m[0] = v;
        break;
      case Target::position_y:
        s.position_m[1] = v;
        break;
      case Target::position_z:
        s.position_m[2] = v;
        break;
      case Target::orientation_w:
        q[0] = v;
        has_orientation = true;
        break;
      case Target::orientation_x:
        q[1] = v;
        has_orientation = true;
        break;
      case Target::orientation_y:
        q[2] = v;
        has_orientation = true;
        break;
      case Target::orientation_z:
        q[3] = v;
        has_orientation = true;
        break;
      case Target::translation_rate_x:
        s.translation_rate[0] = clamp(v, -1, 1);
        break;
      case Target::translation_rate_y:
        s.translation_rate[1] = clamp(v, -1, 1);
        break;
      case Target::translation_rate_z:
        s.translation_rate[2] = clamp(v, -1, 1);
        break;
      case Target::rotation_rate_x:
        s.rotation_rate[0] = clamp(v, -1, 1);
        break;
      case Target::rotation_rate_y:
        s.rotation_rate[1] = clamp(v, -1, 1);
        break;
      case Target::rotation_rate_z:
        s.rotation_rate[2] = clamp(v, -1, 1);
        break;
      case Target::lens_rotation:
        s.lens_rotation_rad = v;
        break;
      case Target::oblique_angle:
        s.oblique_angle_rad = v;
        break;
      case Target::gripper:
        s.gripper = clamp(v, 0, 1);
        break;
      case Target::inflow:
        s.inflow = clamp(v, 0, 1);
        break;
      case Target::outflow:
        s.outflow = clamp(v, 0, 1);
        break;
      default:
        break;  // none, and targets that do not belong to inputs (rejected at load)
    }
  }
  if (has_orientation) {
    // Normalise; a zero (or non-finite) quaternion is passed on for the NaN guard to reject.
    const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (n > 0.0 && std::isfinite(n)) {
      for (double& x : q) x /= n;
    } else if (n == 0.0) {
      q = {1.0, 0.0, 0.0, 0.0};
    }
    s.orientation_wxyz = q;
  }
  sample = s;
  return res;
}

std::string describe(const DecodeResult& r, const Profile& profile) {
  switch (r.error) {
    case DecodeError::none:
      return "ok";
    case DecodeError::empty:
      return "empty report";
    case DecodeError::unknown_report_id: {
      std::string ids;
      for (const ReportLayout& l : profile.inputs) {
        const std::string id = std::to_string(l.report_id);
        if (ids.find(id) == std::string::npos) ids += (ids.empty() ? "" : ", ") + id;
      }
      return "report ID " + std::to_string(r.report_id) + " is not an input report of profile '" + profile.name +
             "' (allowed: " + ids + ")";
    }
    case DecodeError::too_short:
      return "report " + std::to_string(r.report_id) + " has " + std::to_string(r.length) + " bytes, profile '" +
             profile.name + "' needs at least " + std::to_string(r.needed);
  }
  return "unknown error";
}

std::size_t encode_force(const Profile& profile, const SafeOutput& out, std::span<std::uint8_t> report) {
  if (profile.outputs.empty()) return 0;
  const ReportLayout& l = profile.outputs.front();
  if (report.size() < l.size) return 0;
  std::fill(report.begin(), report.begin() + static_cast<std::ptrdiff_t>(l.size), std::uint8_t{0});
  if (l.report_id != 0) report[0] = l.report_id;
  for (const Field& f : l.fields) {
    double si = 0.0;
    switch (f.target) {
      case Target::force_x:
        si = out.force_n[0];
        break;
      case Target::force_y:
        si = out.force_n[1];
        break;
      case Target::force_z:
        si = out.force_n[2];
        break;
      case Target::torque_x:
        si = out.torque_nm[0];
        break;
      case Target::torque_y:
        si = out.torque_nm[1];
        break;
      case Target::torque_z:
        si = out.torque_nm[2];
        break;
      default:
        break;
    }
    // SI -> field units -> counts, rounded and saturated to the field's type (never wraps).
    const double counts = std::isfinite(si) ? std::round(si / f.to_si / f.scale) : 0.0;
    auto put = [&](double lo, double hi, std::size_t n, bool big_endian) {
      const auto v = static_cast<std::int64_t>(clamp(counts, lo, hi));
      const auto u = static_cast<std::uint32_t>(v);
      for (std::size_t i = 0; i < n; ++i)
        report[f.offset + (big_endian ? n - 1 - i : i)] = static_cast<std::uint8_t>(u >> (8 * i));
    };
    switch (f.type) {
      case FieldType::u8:
        put(0, 255, 1, false);
        break;
      case FieldType::i8:
        put(-128, 127, 1, false);
        break;
      case FieldType::u16le:
        put(0, 65535, 2, false);
        break;
      case FieldType::i16le:
        put(-32768, 32767, 2, false);
        break;
      case FieldType::u16be:
        put(0, 65535, 2, true);
        break;
      case FieldType::i16be:
        put(-32768, 32767, 2, true);
        break;
      case FieldType::u32le:
        put(0, 4294967295.0, 4, false);
        break;
      case FieldType::i32le:
        put(-2147483648.0, 2147483647.0, 4, false);
        break;
      case FieldType::f32le: {
        const auto u =
            std::bit_cast<std::uint32_t>(static_cast<float>(std::isfinite(si) ? si / f.to_si / f.scale : 0.0));
        for (std::size_t i = 0; i < 4; ++i) report[f.offset + i] = static_cast<std::uint8_t>(u >> (8 * i));
        break;
      }
      case FieldType::bits:
        break;
    }
  }
  return l.size;
}

bool decode_feature(const Profile& profile, std::span<const std::uint8_t> report, DeviceSpec& spec) {
  if (report.empty()) return false;
  bool known = false;
  std::size_t needed = 0;
  const ReportLayout* l = choose(profile.features, report[0], report.size(), known, needed);
  if (!l) return false;
  DeviceSpec s = spec;
  for (const Field& f : l->fields) {
    const double v = field_value(f, report);
    if (!std::isfinite(v) || v < 0.0) return false;
    switch (f.target) {
      case Target::spec_max_force:
        s.max_force_n = v;
        break;
      case Target::spec_max_torque:
        s.max_torque_nm = v;
        break;
      case Target::spec_max_stiffness:
        s.max_stiffness_n_per_m = v;
        break;
      case Target::spec_max_damping:
        s.max_damping_n_s_per_m = v;
        break;
      case Target::spec_device_damping:
        s.device_damping_n_s_per_m = v;
        break;
      case Target::spec_workspace_radius:
        s.workspace_radius_m = v;
        break;
      case Target::spec_sensed_dof:
        s.sensed_dof = static_cast<int>(v);
        break;
      case Target::spec_actuated_dof:
        s.actuated_dof = static_cast<int>(v);
        break;
      default:
        break;
    }
  }
  spec = s;
  return true;
}

Expected<std::vector<std::uint8_t>> parse_hex(std::string_view text) {
  std::string digits;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == ' ' || c == ':' || c == ',' || c == '-' || c == '\t') continue;
    if (c == '0' && i + 1 < text.size() && (text[i + 1] == 'x' || text[i + 1] == 'X')) {
      ++i;
      continue;
    }
    if (!std::isxdigit(static_cast<unsigned char>(c)))
      return fail("invalid character '" + std::string(1, c) + "' at position " + std::to_string(i) +
                  " (allowed: hex digits, optional spaces, ':' ',' '-' separators and 0x prefixes)");
    digits += c;
  }
  if (digits.empty()) return fail("no bytes given");
  if (digits.size() % 2 != 0)
    return fail("odd number of hex digits (" + std::to_string(digits.size()) + "): each byte is two digits");
  std::vector<std::uint8_t> bytes;
  bytes.reserve(digits.size() / 2);
  for (std::size_t i = 0; i < digits.size(); i += 2)
    bytes.push_back(static_cast<std::uint8_t>(std::stoul(digits.substr(i, 2), nullptr, 16)));
  return bytes;
}

}  // namespace hysim::haptics
