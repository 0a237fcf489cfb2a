#include "haptics/device_handler.hpp"

#include <algorithm>

#include "haptics/falcon.hpp"

namespace hysim::haptics {

DeviceHandler::DeviceHandler(ProfileSet profiles) : profiles_(std::move(profiles)) {}

PolledDeviceConfig config_for(const Profile& profile) {
  PolledDeviceConfig c;
  c.stall_timeout_s = profile.stall_timeout_s;
  c.safety.max_force_n = profile.spec.max_force_n;
  c.safety.max_torque_nm = profile.spec.max_torque_nm;
  return c;
}

std::vector<DeviceCandidate> DeviceHandler::enumerate() const {
  std::vector<DeviceCandidate> out;
  for (const HidEntry& e : enumerate_hid()) {
    const Profile* matched = nullptr;
    const DeviceMatch* match = nullptr;
    for (const Profile& p : profiles_.profiles)
      if ((match = find_match(p, e.vendor_id, e.product_id, e.usage_page, e.usage))) {
        matched = &p;
        break;
      }
    auto same = std::find_if(out.begin(), out.end(), [&](const DeviceCandidate& c) { return c.path == e.path; });
    if (same != out.end()) {
      // Another collection of a listed node: it replaces the listed one only if it matches a profile.
      if (same->profile || !matched) continue;
      out.erase(same);
    }
    DeviceCandidate c;
    c.backend = "hidapi";
    c.path = e.path;
    c.hid = e;
    c.profile = matched;
    c.name = match ? match->model : (e.product.empty() ? "unknown HID device" : e.product);
    out.push_back(std::move(c));
  }
  for (const FalconEntry& f : enumerate_falcons()) {
    DeviceCandidate c;
    c.backend = "libusb";
    c.path = f.path;
    c.name = "Novint Falcon";
    c.profile = nullptr;
    c.note = falcon_firmware_.empty() ? "needs a firmware file (--falcon-firmware FILE)" : "";
    out.push_back(std::move(c));
  }
  return out;
}

std::unique_ptr<Device> DeviceHandler::open(const DeviceCandidate& c) const {
  if (c.backend == "hidapi") {
    if (!c.profile) return std::make_unique<NullDevice>(c.path + ": no profile matches this device");
    DeviceInfo info;
    info.name = c.name;
    info.backend = "hidapi";
    info.path = c.path;
    info.profile = c.profile->name;
    info.spec = c.profile->spec;
    info.spec.vendor_id = c.hid.vendor_id;
    info.spec.product_id = c.hid.product_id;
    info.spec.model_name = c.name;
    auto device =
        std::make_unique<PolledDevice>(info, std::make_unique<HidDriver>(c.hid, *c.profile), config_for(*c.profile));
    if (!device->start()) return std::make_unique<NullDevice>(c.path + ": cannot start the device thread");
    return device;
  }
  if (c.backend == "libusb") {
    if (falcon_firmware_.empty())
      return std::make_unique<NullDevice>(c.path + ": the Novint Falcon needs a firmware file");
    auto device = make_falcon_device(c.path, falcon_firmware_);
    if (!device || !device->start()) return std::make_unique<NullDevice>(c.path + ": cannot start the Falcon");
    return device;
  }
  return std::make_unique<NullDevice>("unknown backend '" + c.backend + "'");
}

std::unique_ptr<Device> DeviceHandler::open_role(Role role) const {
  for (const DeviceCandidate& c : enumerate()) {
    const bool serves = c.profile ? (static_cast<unsigned>(c.profile->spec.role) & static_cast<unsigned>(role)) != 0
                                  : (c.backend == "libusb" && role == Role::instrument);
    if (serves && c.note.empty()) return open(c);
  }
  return std::make_unique<NullDevice>(role == Role::endoscope ? "no endoscope controller connected"
                                                              : "no haptic instrument connected");
}

}  // namespace hysim::haptics
