// The device handler: enumerates every backend, matches profiles, opens devices, and hands out a
// safe NullDevice (never a null pointer) when nothing suitable is connected.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "haptics/device.hpp"
#include "haptics/hid_backend.hpp"
#include "haptics/polled_device.hpp"
#include "haptics/profile.hpp"

namespace hysim::haptics {

//! A device found by enumeration, with the profile that matched (nullptr: none).
struct DeviceCandidate {
  std::string backend;  //!< "hidapi" or "libusb"
  std::string path;     //!< hidraw node, or "usb:BUS:ADDRESS"
  std::string name;     //!< model name (profile match) or the product string
  HidEntry hid;         //!< hidapi entry (backend hidapi)
  const Profile* profile = nullptr;
  std::string note;  //!< e.g. why it cannot be opened as is
};

class DeviceHandler {
 public:
  explicit DeviceHandler(ProfileSet profiles);

  //! Every HID device (one candidate per device node: the collection a profile matches, else the
  //! first) and every supported USB device.
  std::vector<DeviceCandidate> enumerate() const;
  //! Opens and starts a candidate; a NullDevice (with the reason) if that fails.
  std::unique_ptr<Device> open(const DeviceCandidate& candidate) const;
  //! The first matched device serving role, or a NullDevice.
  std::unique_ptr<Device> open_role(Role role) const;
  const ProfileSet& profiles() const { return profiles_; }
  //! Firmware file for the Novint Falcon (user-supplied; see docs/haptics.md).
  void set_falcon_firmware(std::string path) { falcon_firmware_ = std::move(path); }

 private:
  ProfileSet profiles_;
  std::string falcon_firmware_;
};

//! Device configuration for a profile: stall timeout and safety limits from the spec.
PolledDeviceConfig config_for(const Profile& profile);

}  // namespace hysim::haptics
