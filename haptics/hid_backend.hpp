// The hidapi (hidraw) backend: enumeration filtered by usage page/usage, and a Driver per device.
// hidapi is not thread-safe: each device is used by its own I/O thread only, and the calls that
// touch hidapi's global state (init, enumerate, open) are serialised by one process-wide mutex.
#pragma once

#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "haptics/hid_descriptor.hpp"
#include "haptics/polled_device.hpp"
#include "haptics/profile.hpp"

struct hid_device_;

namespace hysim::haptics {

//! One hidapi enumeration entry (one per top-level collection of a device).
struct HidEntry {
  std::string path;  //!< e.g. /dev/hidraw0
  std::uint16_t vendor_id = 0, product_id = 0, usage_page = 0, usage = 0;
  int interface_number = -1;
  std::string manufacturer, product, serial;
};

//! All HID devices hidapi sees (empty if hidapi cannot initialise).
std::vector<HidEntry> enumerate_hid();

//! Serialises hidapi's global-state calls across device threads.
std::mutex& hidapi_global_mutex();

class HidDriver final : public Driver {
 public:
  //! entry: the device as enumerated; profile must outlive the driver.
  HidDriver(HidEntry entry, const Profile& profile);
  ~HidDriver() override;
  bool open(double now_s) override;
  PollStatus poll(DeviceSample& sample, double now_s, int timeout_ms) override;
  bool actuated() const override { return !profile_.outputs.empty(); }
  bool write_force(const SafeOutput& output, double now_s) override;
  void close() override;

  //! The spec read from the device's feature report at open (profile spec if it has none).
  const DeviceSpec& device_spec() const { return spec_; }
  //! Why the last open failed ("" if it did not).
  const std::string& last_error() const { return error_; }

 private:
  bool node_present() const;
  HidEntry entry_;
  const Profile& profile_;
  DeviceSpec spec_;
  hid_device_* handle_ = nullptr;
  std::optional<DescriptorSummary> descriptor_;  // report sizes from sysfs (empty: unknown)
  double next_liveness_s_ = 0.0;
  std::string error_;
};

}  // namespace hysim::haptics
