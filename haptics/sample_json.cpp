#include "haptics/sample_json.hpp"

#include <numbers>

#include "base/json.hpp"

namespace hysim::haptics {
namespace {

using base::Json;

constexpr int kDigits = 9;  // a device value has fewer significant digits than this

Json number(double value) { return base::rounded_number(value, kDigits); }

template <std::size_t N>
Json array(const std::array<double, N>& v, double scale = 1.0) {
  Json out = Json::array();
  for (const double x : v) out.push_back(number(x * scale));
  return out;
}

void add_state(Json& j, const DeviceSample& s) {
  constexpr double kDeg = 180.0 / std::numbers::pi;
  j["position"] = array(s.position_m, 1e3);
  j["orientation"] = array(s.orientation_wxyz);
  j["buttons"] = s.buttons;
  j["translation_rate"] = array(s.translation_rate);
  j["rotation_rate"] = array(s.rotation_rate);
  j["lens_rotation_deg"] = number(s.lens_rotation_rad * kDeg);
  j["oblique_angle_deg"] = number(s.oblique_angle_rad * kDeg);
  j["gripper"] = number(s.gripper);
  j["inflow"] = number(s.inflow);
  j["outflow"] = number(s.outflow);
}

}  // namespace

std::string sample_json(const std::string& device, double t_ms, const DeviceSample& sample) {
  Json j = {{"device", device}, {"t_ms", number(t_ms)}, {"connected", sample.connected}};
  add_state(j, sample);
  return base::json_text(j);
}

std::string decoded_report_json(const Profile& profile, std::span<const std::uint8_t> report, const DecodeResult& r,
                                const DeviceSample& sample) {
  Json fields = Json::object();
  if (r.layout)
    for (const Field& f : r.layout->fields) fields[f.name] = number(raw_value(f, report));
  Json j = {{"profile", profile.name}, {"report_id", r.report_id}, {"length", report.size()}, {"fields", fields}};
  add_state(j, sample);
  return base::json_text(j);
}

}  // namespace hysim::haptics
