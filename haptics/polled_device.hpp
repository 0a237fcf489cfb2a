// A device driven by its own I/O thread: it polls a backend driver with a short timeout, publishes
// samples to a lock-free slot, and writes the safety-filtered newest force command back.
#pragma once

#include <atomic>
#include <chrono>
#include <memory>
#include <thread>

#include "haptics/device.hpp"
#include "haptics/force_safety.hpp"
#include "haptics/latest_slot.hpp"

namespace hysim::haptics {

//! What one poll of a driver produced.
enum class PollStatus : std::uint8_t {
  nothing,       //!< no new report within the timeout
  sample,        //!< the sample was updated from a report
  malformed,     //!< a report arrived but could not be decoded (sample unchanged)
  disconnected,  //!< the device is gone
};

//! A backend's view of one device; all calls come from that device's I/O thread only.
class Driver {
 public:
  virtual ~Driver() = default;
  //! Opens (or re-opens) the hardware; true when open.
  virtual bool open(double now_s) = 0;
  //! Waits at most timeout_ms [ms] for one report and decodes it into sample.
  virtual PollStatus poll(DeviceSample& sample, double now_s, int timeout_ms) = 0;
  //! Whether the device takes force output at all.
  virtual bool actuated() const = 0;
  //! Writes one force/torque; false means the device is gone. Only called while open.
  virtual bool write_force(const SafeOutput& output, double now_s) = 0;
  //! Closes the hardware (idempotent).
  virtual void close() = 0;
};

struct PolledDeviceConfig {
  int poll_timeout_ms = 1;             //!< read timeout per iteration [ms] (keeps the stop flag responsive)
  double reconnect_interval_s = 0.25;  //!< between attempts to re-open a lost device [s]
  double stall_timeout_s = 0.0;        //!< no report for longer = stalled [s]; 0: device reports on change only
  SafetyConfig safety;                 //!< force rules
};

//! Device over a Driver. Use start()/stop() for the real thread, or step() from a test (not both).
class PolledDevice : public Device {
 public:
  PolledDevice(DeviceInfo info, std::unique_ptr<Driver> driver, const PolledDeviceConfig& config);
  ~PolledDevice() override;
  PolledDevice(const PolledDevice&) = delete;
  PolledDevice& operator=(const PolledDevice&) = delete;

  const DeviceInfo& info() const override { return info_; }
  DeviceState state() const noexcept override { return state_.load(std::memory_order_acquire); }
  DeviceSample latest() noexcept override { return samples_.read(); }
  void command(const ForceCommand& command) noexcept override { commands_.publish(command); }
  DeviceCounters counters() const noexcept override;
  bool start() override;
  void stop() override;

  //! One I/O iteration at time now_s [s] (what the thread does in a loop); for deterministic tests.
  void step(double now_s, int timeout_ms = 0);
  //! Safety state of the last output (I/O thread / step caller only).
  SafetyState last_safety_state() const { return last_output_.state; }

 protected:
  Driver& driver() { return *driver_; }

 private:
  void run();
  void lose(double now_s, DeviceState why);
  void publish_disconnected();
  double now_s() const;

  DeviceInfo info_;
  std::unique_ptr<Driver> driver_;
  PolledDeviceConfig config_;
  ForceSafety safety_;
  LatestSlot<DeviceSample> samples_;
  LatestSlot<ForceCommand> commands_;
  std::atomic<DeviceState> state_{DeviceState::connecting};
  std::atomic<bool> stop_{false};
  std::thread thread_;
  std::chrono::steady_clock::time_point epoch_;

  // I/O-thread state.
  bool open_ = false;
  bool ever_open_ = false;
  bool stalled_ = false;
  double next_open_s_ = 0.0;
  double last_report_s_ = 0.0;
  DeviceSample sample_;
  SafeOutput last_output_;

  // Counters written by the I/O thread, read by anyone.
  std::atomic<std::uint64_t> n_samples_{0}, n_malformed_{0}, n_non_finite_{0}, n_forces_{0}, n_disconnects_{0},
      n_reconnects_{0};
};

}  // namespace hysim::haptics
