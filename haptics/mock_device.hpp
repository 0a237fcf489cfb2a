// The mock backend: a device whose state a test sets directly, with fault injection (disconnect,
// reconnect, malformed reports, stalled input, NaN), recording every force it receives.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include "haptics/polled_device.hpp"
#include "haptics/profile.hpp"

namespace hysim::haptics {

//! One force the hardware received (after the safety layer).
struct ReceivedForce {
  double time_s = 0.0;                //!< device I/O time [s]
  std::array<double, 3> force_n{};    //!< [N]
  std::array<double, 3> torque_nm{};  //!< [N·m]
};

//! Shared between the test thread and the device's I/O thread (a mutex here is fine: neither is the
//! haptic loop, which only touches the lock-free slots).
class MockHardware {
 public:
  explicit MockHardware(bool actuated = true) : actuated_(actuated) {}
  //! The pose/buttons the device reports next (a new sample each time it is set).
  void set_sample(const DeviceSample& sample);
  //! Unplug: the next poll reports a disconnect, opens fail until reconnect(); the open handle still
  //! records writes until the device closes it.
  void disconnect();
  void reconnect();
  //! Input stops arriving (the device stays open) / resumes.
  void stall(bool stalled);
  //! Queues a raw report for the profile decoder (malformed ones are rejected and counted).
  void push_report(std::vector<std::uint8_t> report);
  //! Queues one sample with NaN in the position.
  void inject_nan();

  std::vector<ReceivedForce> forces() const;
  //! Writes attempted while unplugged or closed: must stay 0.
  std::uint64_t writes_while_closed() const;
  bool is_open() const;
  int opens() const;

 private:
  friend class MockDriver;
  mutable std::mutex mutex_;
  bool actuated_;
  bool plugged_ = true;
  bool open_ = false;
  bool stalled_ = false;
  bool pending_disconnect_ = false;
  bool has_new_sample_ = false;
  int opens_ = 0;
  DeviceSample sample_;
  std::vector<std::vector<std::uint8_t>> reports_;
  std::vector<ReceivedForce> forces_;
  std::uint64_t writes_while_closed_ = 0;
};

//! Driver over MockHardware; decodes pushed reports with the profile if one is given.
class MockDriver final : public Driver {
 public:
  MockDriver(std::shared_ptr<MockHardware> hw, const Profile* profile = nullptr)
      : hw_(std::move(hw)), profile_(profile) {}
  bool open(double now_s) override;
  PollStatus poll(DeviceSample& sample, double now_s, int timeout_ms) override;
  bool actuated() const override { return hw_->actuated_; }
  bool write_force(const SafeOutput& output, double now_s) override;
  void close() override;

 private:
  std::shared_ptr<MockHardware> hw_;
  const Profile* profile_;
};

//! A PolledDevice over a MockHardware (the spec's max force drives the safety clamp).
std::unique_ptr<PolledDevice> make_mock_device(std::shared_ptr<MockHardware> hw, const DeviceSpec& spec,
                                               const PolledDeviceConfig& config, const Profile* profile = nullptr);

}  // namespace hysim::haptics
