// The scripted device: plays a timestamped input file (poses, buttons, faults) as a device would,
// and records every force it receives. Format: docs/haptics.md "Scripted device".
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "base/expected.hpp"
#include "haptics/mock_device.hpp"
#include "haptics/polled_device.hpp"

namespace hysim::haptics {

enum class ScriptEventKind : std::uint8_t { pose, disconnect, reconnect, malformed, stall, nan };

struct ScriptEvent {
  double t_s = 0.0;  //!< time since the device was first opened [s]
  ScriptEventKind kind = ScriptEventKind::pose;
  std::array<double, 3> position_m{};                  //!< [m] (file: mm)
  std::array<double, 4> orientation_wxyz{1, 0, 0, 0};  //!< normalised on load
  std::uint32_t buttons = 0;
  double gripper = 0.0;     //!< [0, 1]
  double duration_s = 0.0;  //!< stall length [s]
  int line = 0;             //!< source line, for messages
};

struct DeviceScript {
  std::string source;
  std::vector<ScriptEvent> events;  //!< in time order
};

//! The script, or one error "file:line: message (allowed ...)" (bad_input).
Expected<DeviceScript> parse_device_script(const std::string& text, const std::string& source_name);
//! Largest device script read [bytes] (about a day of 1 kHz poses is far less than this).
inline constexpr std::size_t kMaxScriptBytes = 64u << 20;
Expected<DeviceScript> load_device_script(const std::string& path);

//! What the scripted hardware received; shared with the test (any thread).
class ScriptRecorder {
 public:
  void record(const ReceivedForce& f);
  std::vector<ReceivedForce> forces() const;
  void set_finished();
  bool finished() const;

 private:
  mutable std::mutex mutex_;
  std::vector<ReceivedForce> forces_;
  bool finished_ = false;
};

class ScriptedDriver final : public Driver {
 public:
  ScriptedDriver(DeviceScript script, std::shared_ptr<ScriptRecorder> recorder, bool actuated);
  bool open(double now_s) override;
  PollStatus poll(DeviceSample& sample, double now_s, int timeout_ms) override;
  bool actuated() const override { return actuated_; }
  bool write_force(const SafeOutput& output, double now_s) override;
  void close() override { open_ = false; }

 private:
  double script_time(double now_s) const { return started_ ? now_s - t0_ : 0.0; }
  DeviceScript script_;
  std::shared_ptr<ScriptRecorder> recorder_;
  bool actuated_;
  std::size_t next_ = 0;
  bool started_ = false, open_ = false, plugged_ = true;
  double t0_ = 0.0, stall_until_ = 0.0;
};

//! A PolledDevice playing a script; spec limits drive the safety clamp.
std::unique_ptr<PolledDevice> make_scripted_device(DeviceScript script, std::shared_ptr<ScriptRecorder> recorder,
                                                   const DeviceSpec& spec, const PolledDeviceConfig& config);

}  // namespace hysim::haptics
