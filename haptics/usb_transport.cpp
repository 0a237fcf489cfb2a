#include "haptics/usb_transport.hpp"

#include <libusb.h>

#include <cstdio>
#include <vector>

namespace hysim::haptics {
namespace {

bool parse_path(const std::string& path, int& bus, int& address) {
  return std::sscanf(path.c_str(), "usb:%d:%d", &bus, &address) == 2;
}

int LIBUSB_CALL on_hotplug(libusb_context*, libusb_device*, libusb_hotplug_event event, void* user) {
  if (event == LIBUSB_HOTPLUG_EVENT_DEVICE_LEFT) static_cast<LibusbTransport*>(user)->mark_gone();
  return 0;  // stay registered
}

struct ReadState {
  bool done = false;
  int status = 0;
  int length = 0;
};

void LIBUSB_CALL on_read(libusb_transfer* t) {
  auto* s = static_cast<ReadState*>(t->user_data);
  s->status = t->status;
  s->length = t->actual_length;
  s->done = true;
}

}  // namespace

std::vector<UsbEntry> enumerate_usb(std::uint16_t vendor_id, std::uint16_t product_id) {
  std::vector<UsbEntry> out;
  libusb_context* ctx = nullptr;
  if (libusb_init(&ctx) != 0) return out;
  libusb_device** list = nullptr;
  const ssize_t n = libusb_get_device_list(ctx, &list);
  for (ssize_t i = 0; i < n; ++i) {
    libusb_device_descriptor d{};
    if (libusb_get_device_descriptor(list[i], &d) != 0) continue;
    if (d.idVendor != vendor_id || d.idProduct != product_id) continue;
    UsbEntry e;
    e.path = "usb:" + std::to_string(libusb_get_bus_number(list[i])) + ":" +
             std::to_string(libusb_get_device_address(list[i]));
    e.vendor_id = d.idVendor;
    e.product_id = d.idProduct;
    out.push_back(e);
  }
  if (n >= 0) libusb_free_device_list(list, 1);
  libusb_exit(ctx);
  return out;
}

LibusbTransport::LibusbTransport(const std::string& path, std::uint16_t vendor_id, std::uint16_t product_id) {
  int bus = 0, address = 0;
  if (!parse_path(path, bus, address)) {
    error_ = path + ": not a usb:BUS:ADDRESS path";
    return;
  }
  if (libusb_init(&context_) != 0) {
    error_ = "libusb failed to initialise";
    context_ = nullptr;
    return;
  }
  libusb_device** list = nullptr;
  const ssize_t n = libusb_get_device_list(context_, &list);
  for (ssize_t i = 0; i < n && !handle_; ++i) {
    if (libusb_get_bus_number(list[i]) != bus || libusb_get_device_address(list[i]) != address) continue;
    libusb_device_descriptor d{};
    if (libusb_get_device_descriptor(list[i], &d) != 0 || d.idVendor != vendor_id || d.idProduct != product_id)
      continue;
    if (libusb_open(list[i], &handle_) != 0) {
      handle_ = nullptr;
      error_ = path + ": cannot open (permissions? install haptics/udev/70-hysim.rules)";
    }
  }
  if (n >= 0) libusb_free_device_list(list, 1);
  if (!handle_) {
    if (error_.empty()) error_ = path + ": device not present";
    return;
  }
  libusb_set_auto_detach_kernel_driver(handle_, 1);  // ftdi_sio may have bound the FTDI chip
  if (libusb_claim_interface(handle_, 0) != 0) {
    error_ = path + ": cannot claim interface 0 (in use by another program?)";
    libusb_close(handle_);
    handle_ = nullptr;
    return;
  }
  if (libusb_has_capability(LIBUSB_CAP_HAS_HOTPLUG)) {
    hotplug_ = libusb_hotplug_register_callback(context_, LIBUSB_HOTPLUG_EVENT_DEVICE_LEFT, LIBUSB_HOTPLUG_NO_FLAGS,
                                                vendor_id, product_id, LIBUSB_HOTPLUG_MATCH_ANY, on_hotplug, this,
                                                &hotplug_handle_) == LIBUSB_SUCCESS;
  }
}

LibusbTransport::~LibusbTransport() {
  if (hotplug_) libusb_hotplug_deregister_callback(context_, hotplug_handle_);
  if (handle_) {
    libusb_release_interface(handle_, 0);
    libusb_close(handle_);
  }
  if (context_) libusb_exit(context_);
}

int LibusbTransport::control_out(std::uint8_t request_type, std::uint8_t request, std::uint16_t value,
                                 std::uint16_t index) {
  if (!handle_) return kUsbNoDevice;
  const int r = libusb_control_transfer(handle_, request_type, request, value, index, nullptr, 0, 1000);
  if (r == LIBUSB_ERROR_NO_DEVICE) mark_gone();
  return r < 0 ? r : 0;
}

int LibusbTransport::bulk_write(std::uint8_t endpoint, std::span<const std::uint8_t> data, int timeout_ms) {
  if (!handle_) return kUsbNoDevice;
  int written = 0;
  std::vector<std::uint8_t> copy(data.begin(), data.end());  // libusb takes a non-const buffer
  const int r = libusb_bulk_transfer(handle_, endpoint, copy.data(), static_cast<int>(copy.size()), &written,
                                     static_cast<unsigned>(timeout_ms));
  if (r == LIBUSB_ERROR_NO_DEVICE) mark_gone();
  if (r != 0 && r != LIBUSB_ERROR_TIMEOUT) return r;
  return written;
}

int LibusbTransport::bulk_read(std::uint8_t endpoint, std::span<std::uint8_t> data, int timeout_ms) {
  if (!handle_) return kUsbNoDevice;
  // Asynchronous transfer, completed or cancelled within timeout_ms, so the I/O thread never hangs.
  libusb_transfer* t = libusb_alloc_transfer(0);
  if (!t) return LIBUSB_ERROR_NO_MEM;
  ReadState state;
  libusb_fill_bulk_transfer(t, handle_, endpoint, data.data(), static_cast<int>(data.size()), on_read, &state,
                            static_cast<unsigned>(timeout_ms));
  int r = libusb_submit_transfer(t);
  if (r != 0) {
    libusb_free_transfer(t);
    if (r == LIBUSB_ERROR_NO_DEVICE) mark_gone();
    return r;
  }
  int completed = 0;
  timeval tv{0, 1000L * (timeout_ms > 0 ? timeout_ms : 1)};
  libusb_handle_events_timeout_completed(context_, &tv, &completed);
  if (!state.done) {
    libusb_cancel_transfer(t);
    while (!state.done) libusb_handle_events_completed(context_, nullptr);
  }
  libusb_free_transfer(t);
  switch (state.status) {
    case LIBUSB_TRANSFER_COMPLETED:
      return state.length;
    case LIBUSB_TRANSFER_TIMED_OUT:
    case LIBUSB_TRANSFER_CANCELLED:
      return 0;
    case LIBUSB_TRANSFER_NO_DEVICE:
      mark_gone();
      return kUsbNoDevice;
    default:
      return LIBUSB_ERROR_IO;
  }
}

}  // namespace hysim::haptics
