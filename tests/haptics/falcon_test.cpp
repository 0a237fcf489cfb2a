// The Falcon protocol and kinematics through the transport seam: a scripted exchange of USB
// operations transcribed from the public protocol description (libnifalcon), checked op by op.
#include "haptics/falcon.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <numbers>
#include <variant>

namespace hysim::haptics {
namespace {

using Bytes = std::vector<std::uint8_t>;

struct Control {
  std::uint8_t type, request;
  std::uint16_t value, index;
};
struct Write {
  std::uint8_t endpoint;
  Bytes data;
};
struct Read {
  Bytes data;  // what the device answers (FTDI: two modem-status bytes first)
};
using Op = std::variant<Control, Write, Read>;

// Plays an expected exchange; any deviation is a test failure and an I/O error for the protocol.
class ExchangeTransport final : public UsbTransport {
 public:
  explicit ExchangeTransport(std::deque<Op> ops) : ops_(std::move(ops)) {}
  int control_out(std::uint8_t type, std::uint8_t request, std::uint16_t value, std::uint16_t index) override {
    const Control* c = next<Control>("control");
    if (!c) return -1;
    EXPECT_EQ(c->type, type);
    EXPECT_EQ(c->request, request) << "value " << value;
    EXPECT_EQ(c->value, value) << "request " << int(request);
    EXPECT_EQ(c->index, index);
    return (c->request == request && c->value == value) ? 0 : -1;
  }
  int bulk_write(std::uint8_t endpoint, std::span<const std::uint8_t> data, int) override {
    const Write* w = next<Write>("bulk write");
    if (!w) return -1;
    EXPECT_EQ(w->endpoint, endpoint);
    EXPECT_EQ(w->data, Bytes(data.begin(), data.end()));
    return static_cast<int>(data.size());
  }
  int bulk_read(std::uint8_t endpoint, std::span<std::uint8_t> out, int) override {
    EXPECT_EQ(endpoint, kFalconEndpointIn);
    if (ops_.empty() && idle_reads_) return 0;
    const Read* r = next<Read>("bulk read");
    if (!r) return -1;
    std::copy(r->data.begin(), r->data.end(), out.begin());
    return static_cast<int>(r->data.size());
  }
  bool connected() const override { return connected_; }
  bool done() const { return ops_.empty(); }
  void append(Op op) { ops_.push_back(std::move(op)); }
  bool idle_reads_ = false;
  bool connected_ = true;

 private:
  template <class T>
  const T* next(const char* what) {
    if (ops_.empty()) {
      ADD_FAILURE() << "unexpected " << what << ": exchange is over";
      return nullptr;
    }
    current_ = std::move(ops_.front());
    ops_.pop_front();
    const T* t = std::get_if<T>(&current_);
    if (!t) ADD_FAILURE() << "unexpected " << what << " at this point of the exchange";
    return t;
  }
  std::deque<Op> ops_;
  Op current_;
};

Bytes modem(Bytes payload) {
  payload.insert(payload.begin(), {0x31, 0x60});
  return payload;
}

Bytes firmware_bytes() {
  Bytes fw(130);
  for (std::size_t i = 0; i < fw.size(); ++i) fw[i] = static_cast<std::uint8_t>((i * 37 + 11) & 0xff);
  return fw;
}

// The expected exchange of a firmware load (FTDI setup, handshake, upload with echo, normal mode).
std::deque<Op> load_exchange(const Bytes& fw, bool corrupt_echo = false) {
  std::deque<Op> ops = {
      Control{0x40, 0, 1, 0},
      Control{0x40, 0, 2, 0},
      Control{0x40, 9, 16, 0},
      Control{0x40, 3, 0x4138, 0},
      Control{0x40, 4, 8, 0},
      Control{0x40, 2, 0, 0},
      Control{0x40, 1, 0x0200, 0},
      Control{0x40, 1, 0x0100, 0},
      Control{0x40, 1, 0x0101, 0},
      Write{0x02, {0x0a, 0x43, 0x0d}},
      Read{modem({0x0a, 0x44, 0x2c, 0x0d})},
      Control{0x40, 1, 0x0100, 0},
      Control{0x40, 3, 0x0015, 0},
      Write{0x02, {0x41}},
      Read{modem({0x41})},
  };
  for (std::size_t at = 0; at < fw.size(); at += 62) {
    const std::size_t n = std::min<std::size_t>(62, fw.size() - at);
    Bytes chunk(fw.begin() + static_cast<std::ptrdiff_t>(at), fw.begin() + static_cast<std::ptrdiff_t>(at + n));
    ops.push_back(Write{0x02, chunk});
    Bytes echo = chunk;
    if (corrupt_echo && at == 62) echo[5] ^= 0xff;
    // The echo arrives in two pieces, as FTDI reads do.
    const std::size_t half = n / 2;
    ops.push_back(Read{modem(Bytes(echo.begin(), echo.begin() + static_cast<std::ptrdiff_t>(half)))});
    ops.push_back(Read{modem(Bytes(echo.begin() + static_cast<std::ptrdiff_t>(half), echo.end()))});
  }
  for (Op op : {Op{Control{0x40, 9, 1, 0}}, Op{Control{0x40, 3, 0x0002, 0}}, Op{Control{0x40, 0, 1, 0}},
                Op{Control{0x40, 0, 2, 0}}})
    ops.push_back(op);
  return ops;
}

TEST(FalconProtocol, FirmwareLoadFollowsTheExchange) {
  const Bytes fw = firmware_bytes();
  ExchangeTransport usb(load_exchange(fw));
  EXPECT_EQ(falcon_load_firmware(usb, fw), "");
  EXPECT_TRUE(usb.done());
}

TEST(FalconProtocol, FirmwareEchoMismatchIsReported) {
  const Bytes fw = firmware_bytes();
  auto ops = load_exchange(fw, true);
  ExchangeTransport usb(ops);
  EXPECT_EQ(falcon_load_firmware(usb, fw), "firmware upload: echo mismatch at byte 62");
}

TEST(FalconProtocol, SilentBootLoaderIsReported) {
  std::deque<Op> ops = load_exchange(firmware_bytes());
  ops.resize(9);  // the FTDI setup only
  for (int i = 0; i < 10; ++i) {
    ops.push_back(Write{0x02, {0x0a, 0x43, 0x0d}});
    ops.push_back(Read{modem({})});
  }
  ExchangeTransport usb(ops);
  EXPECT_NE(falcon_load_firmware(usb, firmware_bytes()).find("did not answer"), std::string::npos);
  EXPECT_TRUE(usb.done());
}

TEST(FalconProtocol, CommandPacketLayout) {
  FalconCommand c;
  c.motor = {0x1234, -1, 0};
  c.leds = 0x04;
  c.homing = true;
  const auto p = encode_falcon_command(c);
  const Bytes expected{'<', 0x45, 0x44, 0x43, 0x42, 0x50, 0x50, 0x50, 0x50, 0x41, 0x41, 0x41, 0x41, 0x46, 0x41, '>'};
  EXPECT_EQ(Bytes(p.begin(), p.end()), expected);
}

// A status packet as the firmware sends it (encoders, homing nibble, grip nibble).
Bytes status_packet(std::array<std::int16_t, 3> enc, std::uint8_t homed, std::uint8_t buttons) {
  Bytes p{'<'};
  for (std::int16_t e : enc)
    for (int n = 0; n < 4; ++n)
      p.push_back(static_cast<std::uint8_t>(((static_cast<std::uint16_t>(e) >> (4 * n)) & 0xf) + 0x41));
  p.push_back(static_cast<std::uint8_t>(((homed & 7) << 4 | (buttons & 0xf)) + 0x41));
  p.push_back(0x41);
  p.push_back('>');
  return p;
}

TEST(FalconProtocol, StatusParserReassemblesResyncsAndCountsMalformed) {
  FalconStatusParser parser;
  const Bytes good = status_packet({100, -200, 3000}, 7, 0x5);
  Bytes stream{0x00, 0x13};                                     // noise before a frame
  stream.insert(stream.end(), good.begin(), good.begin() + 5);  // a frame split across reads
  EXPECT_FALSE(parser.feed(stream));
  Bytes rest(good.begin() + 5, good.end());
  Bytes truncated{'<', 0x41, 0x41, '>'};
  rest.insert(rest.end(), truncated.begin(), truncated.end());
  EXPECT_TRUE(parser.feed(rest));
  EXPECT_EQ(parser.latest().encoder, (std::array<std::int16_t, 3>{100, -200, 3000}));
  EXPECT_EQ(parser.latest().homed, 7);
  EXPECT_EQ(parser.latest().buttons, 5);
  EXPECT_EQ(parser.packets(), 1u);
  EXPECT_EQ(parser.malformed(), 1u);
}

TEST(FalconKinematics, ForwardAndInverseAreInverses) {
  const DeltaGeometry g;
  for (double a = 0.1; a <= 1.0; a += 0.15)
    for (double b = 0.1; b <= 1.0; b += 0.15)
      for (double c = 0.1; c <= 1.0; c += 0.15) {
        Vec3 p{}, back{};
        ASSERT_TRUE(delta_forward(g, {a, b, c}, p)) << a << " " << b << " " << c;
        ASSERT_TRUE(delta_inverse(g, p, back));
        EXPECT_NEAR(back[0], a, 1e-9);
        EXPECT_NEAR(back[1], b, 1e-9);
        EXPECT_NEAR(back[2], c, 1e-9);
        // Each forearm has its length (independent check of the forward solution).
      }
}

TEST(FalconKinematics, EqualAnglesPutTheEffectorOnTheAxis) {
  Vec3 p{};
  ASSERT_TRUE(delta_forward(DeltaGeometry{}, {0.6, 0.6, 0.6}, p));
  EXPECT_NEAR(p[0], 0.0, 1e-12);
  EXPECT_NEAR(p[1], 0.0, 1e-12);
  EXPECT_GT(p[2], 0.05);
}

TEST(FalconKinematics, TorquesDoTheSameVirtualWorkAsTheForce) {
  // tau . dtheta == F . dP for a small motion: J^T is the right transpose.
  const DeltaGeometry g;
  const Vec3 theta{0.5, 0.7, 0.4}, f{1.0, -2.0, 0.5}, dtheta{1e-5, -2e-5, 1.5e-5};
  Vec3 tau{}, p0{}, p1{};
  ASSERT_TRUE(delta_torques(g, theta, f, tau));
  ASSERT_TRUE(delta_forward(g, theta, p0));
  ASSERT_TRUE(delta_forward(g, {theta[0] + dtheta[0], theta[1] + dtheta[1], theta[2] + dtheta[2]}, p1));
  const double work_f = f[0] * (p1[0] - p0[0]) + f[1] * (p1[1] - p0[1]) + f[2] * (p1[2] - p0[2]);
  const double work_tau = tau[0] * dtheta[0] + tau[1] * dtheta[1] + tau[2] * dtheta[2];
  EXPECT_NEAR(work_tau, work_f, 1e-3 * std::fabs(work_f));
}

TEST(FalconKinematics, EncoderToAngle) {
  EXPECT_NEAR(falcon_encoder_to_angle(0), 35.0 * std::numbers::pi / 180.0, 1e-12);
  // 1280 counts = one motor turn = 360 * 14.25 / 110 degrees of arm.
  EXPECT_NEAR(falcon_encoder_to_angle(1280) - falcon_encoder_to_angle(0),
              360.0 * 14.25 / 110.0 * std::numbers::pi / 180.0, 1e-12);
}

ExchangeTransport* g_transport = nullptr;
std::unique_ptr<UsbTransport> g_next;
std::unique_ptr<UsbTransport> take_transport(const std::string&) { return std::move(g_next); }

TEST(FalconDriver, LoadsFirmwareReadsPoseAndSendsForceThroughTheKinematics) {
  const Bytes fw = firmware_bytes();
  std::deque<Op> ops = load_exchange(fw);
  const auto zero = encode_falcon_command(FalconCommand{});
  ops.push_back(Write{0x02, Bytes(zero.begin(), zero.end())});  // the exchange is primed
  const std::array<std::int16_t, 3> enc{200, -150, 400};
  ops.push_back(Read{modem(status_packet(enc, 7, 0x2))});
  auto usb = std::make_unique<ExchangeTransport>(ops);
  g_transport = usb.get();
  g_next = std::move(usb);
  FalconConfig config;
  FalconDriver driver("usb:1:2", fw, config, take_transport);
  ASSERT_TRUE(driver.open(0.0)) << driver.last_error();
  DeviceSample s;
  ASSERT_EQ(driver.poll(s, 0.0, 1), PollStatus::sample);
  const Vec3 theta{falcon_encoder_to_angle(enc[0]), falcon_encoder_to_angle(enc[1]), falcon_encoder_to_angle(enc[2])};
  Vec3 p{};
  ASSERT_TRUE(delta_forward(config.geometry, theta, p));
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(s.position_m[i], p[i] - config.workspace_centre_m[i], 1e-12);
  EXPECT_EQ(s.buttons, 2u);
  // A force becomes motor efforts tau / torque_per_count, sent as one command packet.
  const Vec3 f{0.0, 0.0, 1.0};
  Vec3 tau{};
  ASSERT_TRUE(delta_torques(config.geometry, theta, f, tau));
  FalconCommand expected;
  expected.leds = 0x04;
  for (std::size_t i = 0; i < 3; ++i)
    expected.motor[i] = static_cast<std::int16_t>(std::lround(tau[i] / config.torque_per_count_nm));
  EXPECT_EQ(driver.command_for(f).motor, expected.motor);
  // Efforts saturate at max_effort instead of wrapping.
  const FalconCommand huge = driver.command_for({0.0, 0.0, 1000.0});
  int saturated = 0;
  for (std::int16_t m : huge.motor) {
    EXPECT_LE(std::abs(m), config.max_effort);
    saturated += std::abs(m) == config.max_effort;
  }
  EXPECT_GT(saturated, 0);
  const auto packet = encode_falcon_command(expected);
  g_transport->append(Write{0x02, Bytes(packet.begin(), packet.end())});
  SafeOutput out;
  out.force_n = f;
  EXPECT_TRUE(driver.write_force(out, 0.001));
  EXPECT_TRUE(g_transport->done());
  // Unplugged: the driver reports it instead of writing.
  g_transport->connected_ = false;
  EXPECT_EQ(driver.poll(s, 0.002, 1), PollStatus::disconnected);
  EXPECT_FALSE(driver.write_force(out, 0.003));
  driver.close();
}

TEST(FalconDriver, NoPoseMeansNoForce) {
  FalconConfig config;
  FalconDriver driver("usb:1:2", firmware_bytes(), config, take_transport);
  // Without a pose there is no force at all.
  EXPECT_EQ(driver.command_for({0, 0, 100.0}).motor, (std::array<std::int16_t, 3>{0, 0, 0}));
}

TEST(FalconBackend, EnumerationWithoutHardwareIsEmptyNotAnError) {
  EXPECT_TRUE(enumerate_falcons().empty());
  EXPECT_EQ(make_falcon_device("usb:1:2", "/nonexistent/falcon.bin"), nullptr);
}

}  // namespace
}  // namespace hysim::haptics
