// The transport seam of the libusb backend: the few USB operations a non-HID device protocol needs,
// so the protocol (e.g. the Falcon's) is tested against recorded packet exchanges without hardware.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

struct libusb_context;
struct libusb_device_handle;

namespace hysim::haptics {

//! Negative results are errors; kUsbNoDevice means the device is gone.
inline constexpr int kUsbNoDevice = -4;  // LIBUSB_ERROR_NO_DEVICE
inline constexpr int kUsbTimeout = -7;   // LIBUSB_ERROR_TIMEOUT

class UsbTransport {
 public:
  virtual ~UsbTransport() = default;
  //! Vendor control request without data (host to device); 0 or a negative error.
  virtual int control_out(std::uint8_t request_type, std::uint8_t request, std::uint16_t value,
                          std::uint16_t index) = 0;
  //! Bulk OUT; bytes written or a negative error.
  virtual int bulk_write(std::uint8_t endpoint, std::span<const std::uint8_t> data, int timeout_ms) = 0;
  //! Bulk IN; bytes read (0 on timeout) or a negative error.
  virtual int bulk_read(std::uint8_t endpoint, std::span<std::uint8_t> data, int timeout_ms) = 0;
  //! False once the device is known to be gone (error or hotplug "left" event).
  virtual bool connected() const = 0;
};

//! A supported USB device found on the bus.
struct UsbEntry {
  std::string path;  //!< "usb:BUS:ADDRESS"
  std::uint16_t vendor_id = 0, product_id = 0;
};

//! USB devices with vendor/product ID (empty if libusb cannot initialise).
std::vector<UsbEntry> enumerate_usb(std::uint16_t vendor_id, std::uint16_t product_id);

//! libusb-1.0 transport: bulk reads as asynchronous transfers with a timeout (cancelled on expiry),
//! hotplug "left" callbacks where the platform has them, interface 0 claimed while open.
class LibusbTransport final : public UsbTransport {
 public:
  //! Opens path ("usb:BUS:ADDRESS"); check is_open() / error().
  LibusbTransport(const std::string& path, std::uint16_t vendor_id, std::uint16_t product_id);
  ~LibusbTransport() override;
  LibusbTransport(const LibusbTransport&) = delete;
  LibusbTransport& operator=(const LibusbTransport&) = delete;

  bool is_open() const { return handle_ != nullptr; }
  const std::string& error() const { return error_; }
  int control_out(std::uint8_t request_type, std::uint8_t request, std::uint16_t value, std::uint16_t index) override;
  int bulk_write(std::uint8_t endpoint, std::span<const std::uint8_t> data, int timeout_ms) override;
  int bulk_read(std::uint8_t endpoint, std::span<std::uint8_t> data, int timeout_ms) override;
  bool connected() const override { return handle_ && !gone_.load(std::memory_order_acquire); }

  void mark_gone() { gone_.store(true, std::memory_order_release); }

 private:
  libusb_context* context_ = nullptr;
  libusb_device_handle* handle_ = nullptr;
  int hotplug_handle_ = 0;
  bool hotplug_ = false;
  std::atomic<bool> gone_{false};
  std::string error_;
};

}  // namespace hysim::haptics
