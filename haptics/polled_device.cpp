#include "haptics/polled_device.hpp"

#include <cmath>
#include <utility>

namespace hysim::haptics {
namespace {

bool sample_finite(const DeviceSample& s) {
  auto ok = [](const auto& a) {
    for (double x : a)
      if (!std::isfinite(x)) return false;
    return true;
  };
  return ok(s.position_m) && ok(s.orientation_wxyz) && ok(s.translation_rate) && ok(s.rotation_rate) &&
         std::isfinite(s.lens_rotation_rad) && std::isfinite(s.gripper) && std::isfinite(s.inflow) &&
         std::isfinite(s.outflow) && std::isfinite(s.oblique_angle_rad);
}

}  // namespace

PolledDevice::PolledDevice(DeviceInfo info, std::unique_ptr<Driver> driver, const PolledDeviceConfig& config)
    : info_(std::move(info)),
      driver_(std::move(driver)),
      config_(config),
      safety_(config.safety),
      epoch_(std::chrono::steady_clock::now()) {}

PolledDevice::~PolledDevice() { stop(); }

DeviceCounters PolledDevice::counters() const noexcept {
  DeviceCounters c;
  c.samples = n_samples_.load(std::memory_order_relaxed);
  c.malformed_reports = n_malformed_.load(std::memory_order_relaxed);
  c.non_finite_samples = n_non_finite_.load(std::memory_order_relaxed);
  c.forces_sent = n_forces_.load(std::memory_order_relaxed);
  c.disconnects = n_disconnects_.load(std::memory_order_relaxed);
  c.reconnects = n_reconnects_.load(std::memory_order_relaxed);
  return c;
}

double PolledDevice::now_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - epoch_).count();
}

bool PolledDevice::start() {
  if (thread_.joinable()) return true;
  stop_.store(false, std::memory_order_release);
  try {
    thread_ = std::thread([this] { run(); });
  } catch (const std::system_error&) {
    return false;
  }
  return true;
}

void PolledDevice::stop() {
  stop_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();  // join before close: the thread owns the handle
  if (open_) {
    // Leave the device with zero force, then close it.
    if (driver_->actuated()) driver_->write_force(SafeOutput{}, now_s());
    driver_->close();
    open_ = false;
    safety_.on_disconnect();
    publish_disconnected();
    state_.store(DeviceState::disconnected, std::memory_order_release);
  }
}

void PolledDevice::run() {
  // A short read timeout keeps the stop flag responsive; a closed device is retried, not spun on.
  while (!stop_.load(std::memory_order_acquire)) {
    const double t = now_s();
    if (!open_ && t < next_open_s_) {
      std::this_thread::sleep_for(std::chrono::milliseconds(config_.poll_timeout_ms > 0 ? config_.poll_timeout_ms : 1));
      continue;
    }
    step(t, config_.poll_timeout_ms);
  }
}

void PolledDevice::publish_disconnected() {
  DeviceSample s = sample_;
  s.connected = false;
  s.sequence = ++sample_.sequence;
  samples_.publish(s);
}

void PolledDevice::lose(double now_s, DeviceState why) {
  if (why == DeviceState::stalled) {
    // Still open but silent: zero the force, keep it open, wait for input to resume.
    safety_.on_disconnect();
    stalled_ = true;
    publish_disconnected();
    state_.store(DeviceState::stalled, std::memory_order_release);
    return;
  }
  // Gone: best-effort zero (the handle may still take it), close, and retry later.
  if (driver_->actuated()) driver_->write_force(SafeOutput{}, now_s);
  driver_->close();
  open_ = false;
  stalled_ = false;
  safety_.on_disconnect();
  n_disconnects_.fetch_add(1, std::memory_order_relaxed);
  next_open_s_ = now_s + config_.reconnect_interval_s;
  publish_disconnected();
  state_.store(DeviceState::disconnected, std::memory_order_release);
}

void PolledDevice::step(double now_s, int timeout_ms) {
  if (!open_) {
    if (now_s < next_open_s_) return;
    if (!driver_->open(now_s)) {
      next_open_s_ = now_s + config_.reconnect_interval_s;  // stays connecting / disconnected
      return;
    }
    open_ = true;
    if (ever_open_) n_reconnects_.fetch_add(1, std::memory_order_relaxed);
    ever_open_ = true;
    stalled_ = false;
    last_report_s_ = now_s;
    safety_.on_connect(now_s);
    state_.store(DeviceState::connected, std::memory_order_release);
  }

  // Input: one report (or none) per iteration.
  DeviceSample candidate = sample_;
  switch (driver_->poll(candidate, now_s, timeout_ms)) {
    case PollStatus::nothing:
      break;
    case PollStatus::malformed:
      n_malformed_.fetch_add(1, std::memory_order_relaxed);
      last_report_s_ = now_s;  // the device is alive, just talking nonsense
      break;
    case PollStatus::disconnected:
      lose(now_s, DeviceState::disconnected);
      return;
    case PollStatus::sample:
      last_report_s_ = now_s;
      if (!sample_finite(candidate)) {
        n_non_finite_.fetch_add(1, std::memory_order_relaxed);  // keep the last good sample
        break;
      }
      if (stalled_) {
        // Input resumed: forces ramp in again from a small command.
        stalled_ = false;
        safety_.on_connect(now_s);
        state_.store(DeviceState::connected, std::memory_order_release);
      }
      candidate.connected = true;
      candidate.time_s = now_s;
      candidate.sequence = sample_.sequence + 1;
      sample_ = candidate;
      samples_.publish(sample_);
      n_samples_.fetch_add(1, std::memory_order_relaxed);
      break;
  }
  if (!stalled_ && config_.stall_timeout_s > 0.0 && now_s - last_report_s_ > config_.stall_timeout_s) {
    lose(now_s, DeviceState::stalled);
  }

  // Output: only to an open device, only through the safety filter.
  if (open_ && driver_->actuated()) {
    // A stalled device's safety is closed: it keeps receiving zeros until input resumes.
    last_output_ = safety_.filter(commands_.read(), now_s);
    if (!driver_->write_force(last_output_, now_s)) {
      lose(now_s, DeviceState::disconnected);
      return;
    }
    n_forces_.fetch_add(1, std::memory_order_relaxed);
  }
}

}  // namespace hysim::haptics
