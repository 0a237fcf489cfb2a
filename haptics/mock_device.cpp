#include "haptics/mock_device.hpp"

#include <chrono>
#include <limits>
#include <thread>

#include "haptics/report_codec.hpp"

namespace hysim::haptics {

void MockHardware::set_sample(const DeviceSample& sample) {
  std::lock_guard lock(mutex_);
  sample_ = sample;
  has_new_sample_ = true;
}

void MockHardware::disconnect() {
  std::lock_guard lock(mutex_);
  plugged_ = false;
  pending_disconnect_ = true;
}

void MockHardware::reconnect() {
  std::lock_guard lock(mutex_);
  plugged_ = true;
}

void MockHardware::stall(bool stalled) {
  std::lock_guard lock(mutex_);
  stalled_ = stalled;
}

void MockHardware::push_report(std::vector<std::uint8_t> report) {
  std::lock_guard lock(mutex_);
  reports_.push_back(std::move(report));
}

void MockHardware::inject_nan() {
  std::lock_guard lock(mutex_);
  sample_.position_m[0] = std::numeric_limits<double>::quiet_NaN();
  has_new_sample_ = true;
}

std::vector<ReceivedForce> MockHardware::forces() const {
  std::lock_guard lock(mutex_);
  return forces_;
}

std::uint64_t MockHardware::writes_while_closed() const {
  std::lock_guard lock(mutex_);
  return writes_while_closed_;
}

bool MockHardware::is_open() const {
  std::lock_guard lock(mutex_);
  return open_;
}

int MockHardware::opens() const {
  std::lock_guard lock(mutex_);
  return opens_;
}

bool MockDriver::open(double) {
  std::lock_guard lock(hw_->mutex_);
  if (!hw_->plugged_) return false;
  hw_->open_ = true;
  hw_->pending_disconnect_ = false;
  hw_->has_new_sample_ = true;  // a freshly opened device reports its state
  ++hw_->opens_;
  return true;
}

PollStatus MockDriver::poll(DeviceSample& sample, double, int timeout_ms) {
  {
    std::lock_guard lock(hw_->mutex_);
    if (hw_->pending_disconnect_ || !hw_->plugged_) {
      hw_->pending_disconnect_ = false;
      return PollStatus::disconnected;
    }
    if (!hw_->stalled_) {
      if (!hw_->reports_.empty()) {
        std::vector<std::uint8_t> report = std::move(hw_->reports_.front());
        hw_->reports_.erase(hw_->reports_.begin());
        if (!profile_) return PollStatus::malformed;
        return decode_report(*profile_, report, sample).ok() ? PollStatus::sample : PollStatus::malformed;
      }
      if (hw_->has_new_sample_) {
        hw_->has_new_sample_ = false;
        const std::uint64_t seq = sample.sequence;
        sample = hw_->sample_;
        sample.sequence = seq;
        return PollStatus::sample;
      }
    }
  }
  // Nothing to report: behave like a read timeout.
  if (timeout_ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(timeout_ms));
  return PollStatus::nothing;
}

bool MockDriver::write_force(const SafeOutput& output, double now_s) {
  std::lock_guard lock(hw_->mutex_);
  if (!hw_->open_) {
    ++hw_->writes_while_closed_;
    return false;
  }
  // An unplugged but still open handle takes the write (as a hidraw fd does until closed), so the
  // zero sent on disconnect is observable.
  hw_->forces_.push_back({now_s, output.force_n, output.torque_nm});
  return true;
}

void MockDriver::close() {
  std::lock_guard lock(hw_->mutex_);
  hw_->open_ = false;
}

std::unique_ptr<PolledDevice> make_mock_device(std::shared_ptr<MockHardware> hw, const DeviceSpec& spec,
                                               const PolledDeviceConfig& config, const Profile* profile) {
  DeviceInfo info;
  info.name = spec.model_name.empty() ? "mock device" : spec.model_name;
  info.backend = "mock";
  info.path = "mock";
  info.profile = profile ? profile->name : "";
  info.spec = spec;
  PolledDeviceConfig c = config;
  c.safety.max_force_n = spec.max_force_n;
  c.safety.max_torque_nm = spec.max_torque_nm;
  return std::make_unique<PolledDevice>(std::move(info), std::make_unique<MockDriver>(std::move(hw), profile), c);
}

}  // namespace hysim::haptics
