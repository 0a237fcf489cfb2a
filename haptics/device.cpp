#include "haptics/device.hpp"

#include <utility>

namespace hysim::haptics {

const char* to_string(DeviceState state) {
  switch (state) {
    case DeviceState::absent:
      return "absent";
    case DeviceState::connecting:
      return "connecting";
    case DeviceState::connected:
      return "connected";
    case DeviceState::stalled:
      return "stalled";
    case DeviceState::disconnected:
      return "disconnected";
  }
  return "unknown";
}

std::string status_message(const Device& device) {
  const std::string& name = device.info().name;
  switch (device.state()) {
    case DeviceState::absent:
      return name + ": no device connected (see `hysim devices`)";
    case DeviceState::connecting:
      return name + ": connecting";
    case DeviceState::connected:
      return name + ": connected";
    case DeviceState::stalled:
      return name + ": input stalled - forces off, session paused";
    case DeviceState::disconnected:
      return name + ": disconnected - forces off, session paused; reconnect it";
  }
  return name + ": unknown state";
}

NullDevice::NullDevice(std::string reason) : reason_(std::move(reason)) {
  info_.name = "null device";
  info_.backend = "null";
}

}  // namespace hysim::haptics
