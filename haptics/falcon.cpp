#include "haptics/falcon.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <numbers>

namespace hysim::haptics {
namespace {

// FTDI vendor requests (host to device, vendor, device).
constexpr std::uint8_t kFtdiOut = 0x40;
constexpr std::uint8_t kReset = 0, kModemCtrl = 1, kFlowCtrl = 2, kBaudRate = 3, kData = 4, kLatency = 9;
constexpr std::uint16_t kPurgeRx = 1, kPurgeTx = 2;
constexpr std::uint16_t kDtrLow = 0x0100, kDtrHigh = 0x0101, kRtsLow = 0x0200;
constexpr std::uint16_t kBaud9600 = 0x4138, kBaud140000 = 0x0015, kBaudNormal = 0x0002;
constexpr std::uint16_t kData8N1 = 8;
constexpr std::size_t kFirmwareChunk = 62;  // 64-byte packets minus the FTDI's 2 status bytes
constexpr std::size_t kModemBytes = 2;      // every FTDI bulk IN starts with two modem-status bytes

std::string control(UsbTransport& usb, std::uint8_t request, std::uint16_t value, const char* what) {
  return usb.control_out(kFtdiOut, request, value, 0) == 0 ? "" : std::string("FTDI ") + what + " failed";
}

// Reads until n payload bytes (after modem bytes) arrived or the device stops answering.
int read_payload(UsbTransport& usb, std::uint8_t* out, std::size_t n, int attempts) {
  std::size_t got = 0;
  std::array<std::uint8_t, 64> buf{};
  for (int a = 0; a < attempts && got < n; ++a) {
    const int r = usb.bulk_read(kFalconEndpointIn, buf, 100);
    if (r < 0) return r;
    if (static_cast<std::size_t>(r) <= kModemBytes) continue;
    const std::size_t payload = std::min(n - got, static_cast<std::size_t>(r) - kModemBytes);
    std::copy_n(buf.begin() + kModemBytes, payload, out + got);
    got += payload;
  }
  return static_cast<int>(got);
}

}  // namespace

std::vector<FalconEntry> enumerate_falcons() {
  std::vector<FalconEntry> out;
  for (const UsbEntry& e : enumerate_usb(kFalconVendorId, kFalconProductId)) out.push_back({e.path});
  return out;
}

std::array<std::uint8_t, kFalconPacketBytes> encode_falcon_command(const FalconCommand& c) {
  std::array<std::uint8_t, kFalconPacketBytes> p{};
  p[0] = '<';
  for (std::size_t i = 0; i < 3; ++i) {
    const auto v = static_cast<std::uint16_t>(c.motor[i]);
    for (std::size_t n = 0; n < 4; ++n) p[1 + 4 * i + n] = static_cast<std::uint8_t>(((v >> (4 * n)) & 0xf) + 0x41);
  }
  p[13] = static_cast<std::uint8_t>(((c.leds & 0x0e) | (c.homing ? 0x01 : 0x00)) + 0x41);
  p[14] = 0x41;
  p[15] = '>';
  return p;
}

bool FalconStatusParser::feed(std::span<const std::uint8_t> bytes) {
  bool completed = false;
  for (const std::uint8_t b : bytes) {
    if (fill_ == 0 && b != '<') continue;  // resynchronise on the start marker
    frame_[fill_++] = b;
    if (fill_ < kFalconPacketBytes) {
      if (b == '>' && fill_ > 1) {  // early end marker: a truncated frame
        ++malformed_;
        fill_ = 0;
      }
      continue;
    }
    fill_ = 0;
    if (b != '>') {
      ++malformed_;
      continue;
    }
    FalconStatus s;
    for (std::size_t i = 0; i < 3; ++i) {
      std::uint16_t v = 0;
      for (std::size_t n = 0; n < 4; ++n)
        v = static_cast<std::uint16_t>(v | (((frame_[1 + 4 * i + n] - 0x41) & 0xf) << (4 * n)));
      s.encoder[i] = static_cast<std::int16_t>(v);
    }
    const auto info = static_cast<std::uint8_t>(frame_[13] - 0x41);
    s.homed = static_cast<std::uint8_t>((info >> 4) & 0x7);
    s.buttons = static_cast<std::uint8_t>(info & 0xf);
    latest_ = s;
    ++packets_;
    completed = true;
  }
  return completed;
}

std::string falcon_load_firmware(UsbTransport& usb, std::span<const std::uint8_t> firmware) {
  if (firmware.empty()) return "firmware file is empty";
  // 1. FTDI into the boot loader's settings: 9600 8N1, no flow control, latency 16 ms.
  for (auto [req, value, what] :
       {std::tuple{kReset, kPurgeRx, "purge rx"}, std::tuple{kReset, kPurgeTx, "purge tx"},
        std::tuple{kLatency, std::uint16_t{16}, "latency"}, std::tuple{kBaudRate, kBaud9600, "baud 9600"},
        std::tuple{kData, kData8N1, "8N1"}, std::tuple{kFlowCtrl, std::uint16_t{0}, "flow control"},
        std::tuple{kModemCtrl, kRtsLow, "RTS low"}, std::tuple{kModemCtrl, kDtrLow, "DTR low"},
        std::tuple{kModemCtrl, kDtrHigh, "DTR high"}})
    if (std::string e = control(usb, req, value, what); !e.empty()) return e;
  // 2. Boot loader handshake: send 0a 43 0d, expect 0a 44 2c 0d (some hosts see a leading 00).
  const std::array<std::uint8_t, 3> hello{0x0a, 0x43, 0x0d};
  bool answered = false;
  for (int attempt = 0; attempt < 10 && !answered; ++attempt) {
    if (usb.bulk_write(kFalconEndpointOut, hello, 1000) != 3) return "boot loader handshake: write failed";
    std::array<std::uint8_t, 64> buf{};
    const int r = usb.bulk_read(kFalconEndpointIn, buf, 1000);
    if (r < 0) return "boot loader handshake: read failed";
    const std::uint8_t* p = buf.data() + kModemBytes;
    const std::size_t n = r > 2 ? static_cast<std::size_t>(r) - kModemBytes : 0;
    const std::array<std::uint8_t, 4> expect{0x0a, 0x44, 0x2c, 0x0d};
    if (n >= 4 && std::equal(expect.begin(), expect.end(), p + (n - 4))) answered = true;
  }
  if (!answered) return "boot loader did not answer the handshake (is the Falcon powered?)";
  // 3. DTR low, 140000 baud, 'A' must be echoed.
  if (std::string e = control(usb, kModemCtrl, kDtrLow, "DTR low"); !e.empty()) return e;
  if (std::string e = control(usb, kBaudRate, kBaud140000, "baud 140000"); !e.empty()) return e;
  const std::array<std::uint8_t, 1> a{0x41};
  if (usb.bulk_write(kFalconEndpointOut, a, 1000) != 1) return "boot loader: write 'A' failed";
  std::uint8_t echo = 0;
  if (read_payload(usb, &echo, 1, 10) != 1 || echo != 0x41) return "boot loader: 'A' not echoed";
  // 4. The firmware in 62-byte chunks; every byte is echoed back and compared.
  std::array<std::uint8_t, kFirmwareChunk> back{};
  for (std::size_t at = 0; at < firmware.size(); at += kFirmwareChunk) {
    const std::size_t n = std::min(kFirmwareChunk, firmware.size() - at);
    if (usb.bulk_write(kFalconEndpointOut, firmware.subspan(at, n), 1000) != static_cast<int>(n))
      return "firmware upload: write failed at byte " + std::to_string(at);
    if (read_payload(usb, back.data(), n, 50) != static_cast<int>(n))
      return "firmware upload: no echo at byte " + std::to_string(at);
    if (!std::equal(back.begin(), back.begin() + static_cast<std::ptrdiff_t>(n),
                    firmware.begin() + static_cast<std::ptrdiff_t>(at)))
      return "firmware upload: echo mismatch at byte " + std::to_string(at);
  }
  return falcon_normal_mode(usb);
}

std::string falcon_normal_mode(UsbTransport& usb) {
  for (auto [req, value, what] :
       {std::tuple{kLatency, std::uint16_t{1}, "latency"}, std::tuple{kBaudRate, kBaudNormal, "baud"},
        std::tuple{kReset, kPurgeRx, "purge rx"}, std::tuple{kReset, kPurgeTx, "purge tx"}})
    if (std::string e = control(usb, req, value, what); !e.empty()) return e;
  return "";
}

double falcon_encoder_to_angle(std::int16_t encoder) {
  constexpr double kSlots = 320.0, kShaftMm = 14.25, kArmMm = 110.0, kZeroDeg = 35.0;
  const double motor_turns = static_cast<double>(encoder) / (4.0 * kSlots);  // quadrature: 4 counts per slot
  const double arm_deg = motor_turns * 360.0 * (kShaftMm / kArmMm);
  return (kZeroDeg + arm_deg) * std::numbers::pi / 180.0;
}

FalconDriver::FalconDriver(std::string path, std::vector<std::uint8_t> firmware, FalconConfig config,
                           std::unique_ptr<UsbTransport> (*make_transport)(const std::string&))
    : path_(std::move(path)), firmware_(std::move(firmware)), config_(config), make_transport_(make_transport) {}

bool FalconDriver::open(double) {
  usb_ = make_transport_(path_);
  if (!usb_ || !usb_->connected()) {
    error_ = path_ + ": cannot open the Falcon";
    usb_.reset();
    return false;
  }
  error_ = falcon_load_firmware(*usb_, firmware_);
  if (!error_.empty()) {
    usb_.reset();
    return false;
  }
  parser_ = FalconStatusParser{};
  have_pose_ = false;
  // The firmware answers each command with one status: prime the exchange with a zero command.
  const auto zero = encode_falcon_command(FalconCommand{});
  return usb_->bulk_write(kFalconEndpointOut, zero, 100) == static_cast<int>(zero.size());
}

PollStatus FalconDriver::poll(DeviceSample& sample, double, int timeout_ms) {
  if (!usb_ || !usb_->connected()) return PollStatus::disconnected;
  std::array<std::uint8_t, 64> buf{};
  const int r = usb_->bulk_read(kFalconEndpointIn, buf, timeout_ms > 0 ? timeout_ms : 1);
  if (r < 0) return usb_->connected() ? PollStatus::nothing : PollStatus::disconnected;
  if (static_cast<std::size_t>(r) <= kModemBytes) return PollStatus::nothing;
  const std::uint64_t bad = parser_.malformed();
  if (!parser_.feed(std::span<const std::uint8_t>(buf.data() + kModemBytes, static_cast<std::size_t>(r) - kModemBytes)))
    return parser_.malformed() > bad ? PollStatus::malformed : PollStatus::nothing;
  const FalconStatus& s = parser_.latest();
  Vec3 theta{falcon_encoder_to_angle(s.encoder[0]), falcon_encoder_to_angle(s.encoder[1]),
             falcon_encoder_to_angle(s.encoder[2])};
  Vec3 p{};
  if (!delta_forward(config_.geometry, theta, p)) return PollStatus::malformed;
  theta_ = theta;
  have_pose_ = true;
  // Device frame: origin at the workspace centre, z towards the user (away from the motors).
  for (std::size_t i = 0; i < 3; ++i) sample.position_m[i] = p[i] - config_.workspace_centre_m[i];
  sample.buttons = s.buttons;
  return PollStatus::sample;
}

FalconCommand FalconDriver::command_for(const Vec3& force_n) const {
  FalconCommand c;
  c.leds = 0x04;  // green: running
  Vec3 tau{};
  if (!have_pose_ || !delta_torques(config_.geometry, theta_, force_n, tau)) return c;  // no pose: no force
  for (std::size_t i = 0; i < 3; ++i) {
    const double counts = std::round(tau[i] / config_.torque_per_count_nm);
    const double lim = config_.max_effort;
    c.motor[i] = static_cast<std::int16_t>(std::clamp(std::isfinite(counts) ? counts : 0.0, -lim, lim));
  }
  return c;
}

bool FalconDriver::write_force(const SafeOutput& output, double) {
  if (!usb_ || !usb_->connected()) return false;
  const auto packet = encode_falcon_command(command_for(output.force_n));
  return usb_->bulk_write(kFalconEndpointOut, packet, 100) == static_cast<int>(packet.size());
}

void FalconDriver::close() { usb_.reset(); }

std::unique_ptr<UsbTransport> make_libusb_falcon_transport(const std::string& path) {
  auto t = std::make_unique<LibusbTransport>(path, kFalconVendorId, kFalconProductId);
  if (!t->is_open()) return nullptr;
  return t;
}

std::unique_ptr<PolledDevice> make_falcon_device(const std::string& path, const std::string& firmware_path) {
  std::ifstream in(firmware_path, std::ios::binary);
  if (!in) return nullptr;
  std::vector<std::uint8_t> firmware((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  DeviceInfo info;
  info.name = "Novint Falcon";
  info.backend = "libusb";
  info.path = path;
  info.spec.model_name = "Novint Falcon";
  info.spec.manufacturer = "Novint";
  info.spec.vendor_id = kFalconVendorId;
  info.spec.product_id = kFalconProductId;
  info.spec.role = Role::instrument;
  info.spec.max_force_n = 8.9;          // published maximum (2 lbf)
  info.spec.workspace_radius_m = 0.05;  // 4" x 4" x 4" cube
  info.spec.sensed_dof = 3;
  info.spec.actuated_dof = 3;
  PolledDeviceConfig c;
  c.stall_timeout_s = 0.05;
  c.safety.max_force_n = info.spec.max_force_n;
  return std::make_unique<PolledDevice>(
      info, std::make_unique<FalconDriver>(path, std::move(firmware), FalconConfig{}, make_libusb_falcon_transport), c);
}

}  // namespace hysim::haptics
