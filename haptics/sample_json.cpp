#include "haptics/sample_json.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>

namespace hysim::haptics {
namespace {

template <std::size_t N>
std::string array(const std::array<double, N>& v, double scale = 1.0) {
  std::string out = "[";
  for (std::size_t i = 0; i < N; ++i) out += (i ? "," : "") + json_number(v[i] * scale);
  return out + "]";
}

std::string state_members(const DeviceSample& s) {
  constexpr double kDeg = 180.0 / std::numbers::pi;
  return "\"position\":" + array(s.position_m, 1e3) + ",\"orientation\":" + array(s.orientation_wxyz) +
         ",\"buttons\":" + std::to_string(s.buttons) + ",\"translation_rate\":" + array(s.translation_rate) +
         ",\"rotation_rate\":" + array(s.rotation_rate) +
         ",\"lens_rotation_deg\":" + json_number(s.lens_rotation_rad * kDeg) +
         ",\"oblique_angle_deg\":" + json_number(s.oblique_angle_rad * kDeg) +
         ",\"gripper\":" + json_number(s.gripper) + ",\"inflow\":" + json_number(s.inflow) +
         ",\"outflow\":" + json_number(s.outflow);
}

}  // namespace

std::string json_string(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string json_number(double value) {
  if (!std::isfinite(value)) return "null";
  if (value == 0.0) return "0";  // also folds -0
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", value);
  return buf;
}

std::string sample_json(const std::string& device, double t_ms, const DeviceSample& sample) {
  return "{\"device\":" + json_string(device) + ",\"t_ms\":" + json_number(t_ms) +
         ",\"connected\":" + (sample.connected ? "true" : "false") + "," + state_members(sample) + "}";
}

std::string decoded_report_json(const Profile& profile, std::span<const std::uint8_t> report, const DecodeResult& r,
                                const DeviceSample& sample) {
  std::string fields = "{";
  if (r.layout) {
    bool first = true;
    for (const Field& f : r.layout->fields) {
      fields += (first ? "" : ",") + json_string(f.name) + ":" + json_number(raw_value(f, report));
      first = false;
    }
  }
  fields += "}";
  return "{\"profile\":" + json_string(profile.name) + ",\"report_id\":" + std::to_string(r.report_id) +
         ",\"length\":" + std::to_string(report.size()) + ",\"fields\":" + fields + "," + state_members(sample) + "}";
}

}  // namespace hysim::haptics
