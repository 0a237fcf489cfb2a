// The Novint Falcon over libusb: FTDI setup and firmware load (user-supplied file), the 16-byte
// command/status packets, encoder -> position and force -> motor command through the delta
// kinematics. Protocol as publicly documented by libnifalcon; see docs/haptics.md "Novint Falcon".
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "haptics/falcon_kinematics.hpp"
#include "haptics/polled_device.hpp"
#include "haptics/usb_transport.hpp"

namespace hysim::haptics {

inline constexpr std::uint16_t kFalconVendorId = 0x0403;   // FTDI
inline constexpr std::uint16_t kFalconProductId = 0xcb48;  // Novint Falcon
inline constexpr std::uint8_t kFalconEndpointOut = 0x02;
inline constexpr std::uint8_t kFalconEndpointIn = 0x81;
inline constexpr std::size_t kFalconPacketBytes = 16;

struct FalconEntry {
  std::string path;  //!< "usb:BUS:ADDRESS"
};
std::vector<FalconEntry> enumerate_falcons();

//! One command to the firmware: motor efforts (signed 16 bit), LEDs and homing request.
struct FalconCommand {
  std::array<std::int16_t, 3> motor{};
  std::uint8_t leds = 0;  //!< bit 1 red, 2 green, 3 blue
  bool homing = false;
};

//! One status from the firmware: encoder counts, homing flags per arm, grip buttons.
struct FalconStatus {
  std::array<std::int16_t, 3> encoder{};
  std::uint8_t homed = 0;    //!< 3 bits, one per arm
  std::uint8_t buttons = 0;  //!< 4 bits (four-button grip)
};

//! '<', 12 nibble bytes (motor efforts, low nibble first), info byte, 0x41, '>'; every payload
//! byte carries +0x41 so it stays printable.
std::array<std::uint8_t, kFalconPacketBytes> encode_falcon_command(const FalconCommand& command);

//! Reassembles status packets from a byte stream (FTDI reads split and merge them arbitrarily);
//! counts the malformed frames it drops.
class FalconStatusParser {
 public:
  //! Feeds bytes (without the FTDI's two modem-status bytes); true if at least one packet completed.
  bool feed(std::span<const std::uint8_t> bytes);
  const FalconStatus& latest() const { return latest_; }
  std::uint64_t malformed() const { return malformed_; }
  std::uint64_t packets() const { return packets_; }

 private:
  std::array<std::uint8_t, kFalconPacketBytes> frame_{};
  std::size_t fill_ = 0;
  FalconStatus latest_;
  std::uint64_t malformed_ = 0, packets_ = 0;
};

//! FTDI setup + firmware upload (every chunk is echoed back and compared) + normal mode.
//! Returns "" on success, else what failed.
std::string falcon_load_firmware(UsbTransport& usb, std::span<const std::uint8_t> firmware);
//! FTDI settings for normal operation (latency 1 ms, fast baud rate, purged buffers).
std::string falcon_normal_mode(UsbTransport& usb);

//! Encoder counts -> motor angle [rad] (quadrature wheel with 320 slots on a 14.25 mm shaft
//! driving a 110 mm capstan arc, zero at about 35 degrees).
double falcon_encoder_to_angle(std::int16_t encoder);

struct FalconConfig {
  DeltaGeometry geometry;
  double torque_per_count_nm = 2.0e-5;      //!< motor torque per firmware effort count [N·m] (unverified)
  std::int16_t max_effort = 4096;           //!< effort saturation [counts] (unverified)
  Vec3 workspace_centre_m{0.0, 0.0, 0.11};  //!< delta-frame point reported as the origin [m]
};

//! Falcon device driver over any transport (LibusbTransport, or a recorded exchange in tests).
class FalconDriver final : public Driver {
 public:
  using TransportFactory = std::unique_ptr<UsbTransport> (*)(const std::string& path);
  FalconDriver(std::string path, std::vector<std::uint8_t> firmware, FalconConfig config,
               std::unique_ptr<UsbTransport> (*make_transport)(const std::string&));
  bool open(double now_s) override;
  PollStatus poll(DeviceSample& sample, double now_s, int timeout_ms) override;
  bool actuated() const override { return true; }
  bool write_force(const SafeOutput& output, double now_s) override;
  void close() override;
  const std::string& last_error() const { return error_; }
  //! Motor efforts for a force at the current pose (the pure part of write_force, for tests).
  FalconCommand command_for(const Vec3& force_n) const;

 private:
  std::string path_;
  std::vector<std::uint8_t> firmware_;
  FalconConfig config_;
  std::unique_ptr<UsbTransport> (*make_transport_)(const std::string&);
  std::unique_ptr<UsbTransport> usb_;
  FalconStatusParser parser_;
  Vec3 theta_{};
  bool have_pose_ = false;
  std::string error_;
};

//! The real thing: LibusbTransport on path, firmware read from firmware_path.
std::unique_ptr<UsbTransport> make_libusb_falcon_transport(const std::string& path);
std::unique_ptr<PolledDevice> make_falcon_device(const std::string& path, const std::string& firmware_path);

}  // namespace hysim::haptics
