// The device interface the session and the 1 kHz loop see, whatever the backend; and the null
// device the handler hands out when nothing is connected (never a null pointer).
#pragma once

#include <cstdint>
#include <string>

#include "haptics/device_spec.hpp"
#include "haptics/sample.hpp"

namespace hysim::haptics {

//! Connection state of a device, as the session shows it.
enum class DeviceState : std::uint8_t {
  absent,        //!< null device: nothing connected
  connecting,    //!< created, not opened yet
  connected,     //!< open and delivering samples
  stalled,       //!< open, but input stopped arriving (forces zeroed)
  disconnected,  //!< lost (forces zeroed); the I/O thread keeps trying to reconnect
};

const char* to_string(DeviceState state);

//! What identifies an opened device (cold data, read by UIs, never by the loop).
struct DeviceInfo {
  std::string name;     //!< model name, e.g. "SpaceNavigator"
  std::string backend;  //!< "hidapi", "libusb", "mock", "scripted", "null"
  std::string path;     //!< backend path (hidraw node, usb bus/address, script file)
  std::string profile;  //!< matched profile name ("" if none)
  DeviceSpec spec;      //!< what it can do, with units
};

//! Event counters (monotonic), for status displays and tests.
struct DeviceCounters {
  std::uint64_t samples = 0;             //!< samples published
  std::uint64_t malformed_reports = 0;   //!< reports rejected by the decoder
  std::uint64_t non_finite_samples = 0;  //!< samples rejected for NaN/Inf
  std::uint64_t forces_sent = 0;         //!< force reports written
  std::uint64_t disconnects = 0;         //!< times the device was lost
  std::uint64_t reconnects = 0;          //!< times it came back
};

//! One device. latest() and command() are the loop side: wait-free, no allocation, no lock.
class Device {
 public:
  virtual ~Device() = default;
  //! Identity and specification.
  virtual const DeviceInfo& info() const = 0;
  //! Current connection state (any thread).
  virtual DeviceState state() const noexcept = 0;
  //! Loop side: the newest sample (connected == false while lost or absent).
  virtual DeviceSample latest() noexcept = 0;
  //! Loop side: the newest force command; the safety layer decides what reaches the hardware.
  virtual void command(const ForceCommand& command) noexcept = 0;
  //! Counters (any thread).
  virtual DeviceCounters counters() const noexcept = 0;
  //! Starts the I/O thread (no-op for devices without one); false if it cannot start.
  virtual bool start() = 0;
  //! Stops and joins the I/O thread; the device is closed afterwards. Idempotent.
  virtual void stop() = 0;
};

//! One line a session shows for a device, e.g. "SpaceNavigator: disconnected - forces off, reconnect it".
std::string status_message(const Device& device);

//! The device handed out when nothing is connected: always absent, ignores commands.
class NullDevice final : public Device {
 public:
  explicit NullDevice(std::string reason = "no device connected");
  const DeviceInfo& info() const override { return info_; }
  DeviceState state() const noexcept override { return DeviceState::absent; }
  DeviceSample latest() noexcept override { return {}; }
  void command(const ForceCommand&) noexcept override {}
  DeviceCounters counters() const noexcept override { return {}; }
  bool start() override { return true; }
  void stop() override {}
  const std::string& reason() const { return reason_; }

 private:
  DeviceInfo info_;
  std::string reason_;
};

}  // namespace hysim::haptics
