#include "haptics/scripted_device.hpp"

#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <thread>

#include "base/number.hpp"
#include "base/text_file.hpp"

namespace hysim::haptics {
namespace {

// Numbers as everywhere (base/number.hpp): decimal reals; buttons decimal or 0x hex (documented).
bool parse_double(const std::string& s, double& out) {
  const auto r = base::parse_real(s);
  out = r.value;
  return static_cast<bool>(r);
}

bool parse_u32(const std::string& s, std::uint32_t& out) {
  const auto r = base::parse_unsigned(s, 0, 0xffffffffull, base::Hex::allowed);
  out = static_cast<std::uint32_t>(r.value);
  return static_cast<bool>(r);
}

constexpr double kMaxPositionMm = 10000.0;  // 10 m: anything larger is a unit mistake

}  // namespace

Expected<DeviceScript> parse_device_script(const std::string& text, const std::string& source) {
  DeviceScript script;
  script.source = source;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  bool header = false;
  double last_t = -1.0;
  auto error = [&](const std::string& message) { return fail(source + ":" + std::to_string(number) + ": " + message); };
  while (std::getline(in, line)) {
    ++number;
    line = line.substr(0, line.find('#'));
    std::istringstream words(line);
    std::vector<std::string> w;
    for (std::string x; words >> x;) w.push_back(x);
    if (w.empty()) continue;
    if (!header) {
      if (w.size() != 2 || w[0] != "hysim-device-script" || w[1] != "1")
        return error("first line must be 'hysim-device-script 1'");
      header = true;
      continue;
    }
    ScriptEvent e;
    e.line = number;
    double t_ms = 0.0;
    if (!parse_double(w[0], t_ms) || t_ms < 0.0) return error("time '" + w[0] + "': must be a number of ms >= 0");
    if (t_ms < last_t) return error("time " + w[0] + " ms is before the previous event (times must not decrease)");
    last_t = t_ms;
    e.t_s = t_ms * 1e-3;
    if (w.size() < 2) return error("missing event (allowed: pose, disconnect, reconnect, malformed, stall, nan)");
    const std::string& kind = w[1];
    const std::size_t args = w.size() - 2;
    if (kind == "pose") {
      if (args != 8 && args != 9)
        return error("pose takes x_mm y_mm z_mm qw qx qy qz buttons [gripper], got " + std::to_string(args) +
                     " values");
      double v[7];
      for (int i = 0; i < 7; ++i)
        if (!parse_double(w[2 + static_cast<std::size_t>(i)], v[i]))
          return error("pose value '" + w[2 + static_cast<std::size_t>(i)] + "': must be a finite number");
      for (int i = 0; i < 3; ++i)
        if (std::fabs(v[i]) > kMaxPositionMm)
          return error("pose position " + w[2 + static_cast<std::size_t>(i)] + " mm: out of range [-10000, 10000]");
      const double n = std::sqrt(v[3] * v[3] + v[4] * v[4] + v[5] * v[5] + v[6] * v[6]);
      if (!(n > 1e-9)) return error("pose orientation: the quaternion qw qx qy qz must not be zero");
      e.position_m = {v[0] * 1e-3, v[1] * 1e-3, v[2] * 1e-3};
      e.orientation_wxyz = {v[3] / n, v[4] / n, v[5] / n, v[6] / n};
      if (!parse_u32(w[9], e.buttons))
        return error("buttons '" + w[9] + "': allowed 0 to 4294967295 or 0x0 to 0xffffffff (bit mask)");
      if (args == 9 && (!parse_double(w[10], e.gripper) || e.gripper < 0.0 || e.gripper > 1.0))
        return error("gripper '" + w[10] + "': allowed [0, 1]");
      e.kind = ScriptEventKind::pose;
    } else if (kind == "disconnect" || kind == "reconnect" || kind == "malformed" || kind == "nan") {
      if (args != 0) return error(kind + " takes no values");
      e.kind = kind == "disconnect"  ? ScriptEventKind::disconnect
               : kind == "reconnect" ? ScriptEventKind::reconnect
               : kind == "malformed" ? ScriptEventKind::malformed
                                     : ScriptEventKind::nan;
    } else if (kind == "stall") {
      double d = 0.0;
      if (args != 1 || !parse_double(w[2], d) || d <= 0.0 || d > 600000.0)
        return error("stall takes one duration in ms, allowed (0, 600000]");
      e.kind = ScriptEventKind::stall;
      e.duration_s = d * 1e-3;
    } else {
      return error("unknown event '" + kind + "' (allowed: pose, disconnect, reconnect, malformed, stall, nan)");
    }
    script.events.push_back(e);
  }
  if (!header) {
    number = 1;
    return error("empty script: first line must be 'hysim-device-script 1'");
  }
  return script;
}

Expected<DeviceScript> load_device_script(const std::string& path) {
  auto file = base::read_text_file(path, kMaxScriptBytes);
  if (file.problem)
    return fail(path + ": " + *file.problem + " (allowed: a device script file, at most " +
                std::to_string(kMaxScriptBytes) + " bytes)");
  return parse_device_script(file.text, path);
}

void ScriptRecorder::record(const ReceivedForce& f) {
  std::lock_guard lock(mutex_);
  forces_.push_back(f);
}

std::vector<ReceivedForce> ScriptRecorder::forces() const {
  std::lock_guard lock(mutex_);
  return forces_;
}

void ScriptRecorder::set_finished() {
  std::lock_guard lock(mutex_);
  finished_ = true;
}

bool ScriptRecorder::finished() const {
  std::lock_guard lock(mutex_);
  return finished_;
}

ScriptedDriver::ScriptedDriver(DeviceScript script, std::shared_ptr<ScriptRecorder> recorder, bool actuated)
    : script_(std::move(script)), recorder_(std::move(recorder)), actuated_(actuated) {}

bool ScriptedDriver::open(double now_s) {
  if (!started_) {
    started_ = true;
    t0_ = now_s;
  }
  if (!plugged_) {
    // Unplugged until the script's reconnect event is due.
    if (next_ < script_.events.size() && script_.events[next_].kind == ScriptEventKind::reconnect &&
        script_.events[next_].t_s <= script_time(now_s)) {
      ++next_;
      plugged_ = true;
    } else {
      return false;
    }
  }
  open_ = true;
  return true;
}

PollStatus ScriptedDriver::poll(DeviceSample& sample, double now_s, int timeout_ms) {
  const double t = script_time(now_s);
  const bool due = next_ < script_.events.size() && script_.events[next_].t_s <= t && t >= stall_until_;
  if (!due) {
    if (next_ >= script_.events.size() && recorder_) recorder_->set_finished();
    if (timeout_ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(timeout_ms));
    return PollStatus::nothing;
  }
  const ScriptEvent& e = script_.events[next_++];
  switch (e.kind) {
    case ScriptEventKind::pose:
      sample.position_m = e.position_m;
      sample.orientation_wxyz = e.orientation_wxyz;
      sample.buttons = e.buttons;
      sample.gripper = e.gripper;
      return PollStatus::sample;
    case ScriptEventKind::disconnect:
      plugged_ = false;
      return PollStatus::disconnected;
    case ScriptEventKind::reconnect:
      return PollStatus::nothing;  // already connected: nothing happens
    case ScriptEventKind::malformed:
      return PollStatus::malformed;
    case ScriptEventKind::stall:
      stall_until_ = e.t_s + e.duration_s;
      return PollStatus::nothing;
    case ScriptEventKind::nan:
      sample.position_m[0] = std::numeric_limits<double>::quiet_NaN();
      return PollStatus::sample;
  }
  return PollStatus::nothing;
}

bool ScriptedDriver::write_force(const SafeOutput& output, double now_s) {
  if (!open_) return false;
  if (recorder_) recorder_->record({script_time(now_s), output.force_n, output.torque_nm});
  return true;
}

std::unique_ptr<PolledDevice> make_scripted_device(DeviceScript script, std::shared_ptr<ScriptRecorder> recorder,
                                                   const DeviceSpec& spec, const PolledDeviceConfig& config) {
  DeviceInfo info;
  info.name = spec.model_name.empty() ? "scripted device" : spec.model_name;
  info.backend = "scripted";
  info.path = script.source;
  info.spec = spec;
  PolledDeviceConfig c = config;
  c.safety.max_force_n = spec.max_force_n;
  c.safety.max_torque_nm = spec.max_torque_nm;
  const bool actuated = spec.actuated_dof > 0;
  return std::make_unique<PolledDevice>(
      std::move(info), std::make_unique<ScriptedDriver>(std::move(script), std::move(recorder), actuated), c);
}

}  // namespace hysim::haptics
