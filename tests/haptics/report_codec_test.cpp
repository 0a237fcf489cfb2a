#include "haptics/report_codec.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "haptics/support/test_data.hpp"

namespace hysim::haptics {
namespace {

constexpr double kRate = 1.0 / 350.0;  // SpaceMouse: counts -> [-1, 1]

class SpaceMouseReports : public ::testing::Test {
 protected:
  void SetUp() override {
    set_ = test::shipped_profiles();
    profile_ = find_profile(set_, "spacemouse");
    ASSERT_NE(profile_, nullptr);
    reads_ = test::umockdev_script_reads(test::spacenavigator_dir() + "/read.script");
    ASSERT_EQ(reads_.size(), 9u);  // three rounds of reports 1, 2, 3
  }
  ProfileSet set_;
  const Profile* profile_ = nullptr;
  std::vector<std::vector<std::uint8_t>> reads_;
};

TEST_F(SpaceMouseReports, RealTranslationReport) {
  // Captured from a real SpaceNavigator: translation (100, -50, 350) counts.
  DeviceSample s;
  const DecodeResult r = decode_report(*profile_, reads_[0], s);
  ASSERT_TRUE(r.ok()) << describe(r, *profile_);
  EXPECT_EQ(r.report_id, 1);
  EXPECT_NEAR(s.translation_rate[0], 100 * kRate, 1e-12);
  EXPECT_NEAR(s.translation_rate[1], -50 * kRate, 1e-12);
  EXPECT_NEAR(s.translation_rate[2], 1.0, 1e-12);
  EXPECT_EQ(s.rotation_rate, (std::array<double, 3>{0, 0, 0}));
  EXPECT_EQ(raw_value(r.layout->fields[1], reads_[0]), -50.0);
}

TEST_F(SpaceMouseReports, RealRotationReport) {
  // rotation (-30, 0, 7) counts; 7 counts = 0.02 is above the 0.01 dead zone.
  DeviceSample s;
  ASSERT_TRUE(decode_report(*profile_, reads_[1], s).ok());
  EXPECT_NEAR(s.rotation_rate[0], -30 * kRate, 1e-12);
  EXPECT_EQ(s.rotation_rate[1], 0.0);
  EXPECT_NEAR(s.rotation_rate[2], 7 * kRate, 1e-12);
}

TEST_F(SpaceMouseReports, RealButtonReportAndStateAccumulates) {
  DeviceSample s;
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(decode_report(*profile_, reads_[static_cast<std::size_t>(i)], s).ok());
  EXPECT_EQ(s.buttons, 1u);  // button 1 down = bit 0
  EXPECT_NEAR(s.translation_rate[2], 1.0, 1e-12);
  EXPECT_NEAR(s.rotation_rate[0], -30 * kRate, 1e-12);
  const std::vector<std::uint8_t> released{0x03, 0x00, 0x00};
  ASSERT_TRUE(decode_report(*profile_, released, s).ok());
  EXPECT_EQ(s.buttons, 0u);
}

TEST_F(SpaceMouseReports, SixAxisReportOneOfNewerModels) {
  // 13-byte report 1: tx ty tz rx ry rz = (-350, 20, 0, 1, -2, 350), chosen by length.
  const std::vector<std::uint8_t> r{0x01, 0xa2, 0xfe, 0x14, 0x00, 0x00, 0x00, 0x01, 0x00, 0xfe, 0xff, 0x5e, 0x01};
  DeviceSample s;
  ASSERT_TRUE(decode_report(*profile_, r, s).ok());
  EXPECT_NEAR(s.translation_rate[0], -1.0, 1e-12);
  EXPECT_NEAR(s.translation_rate[1], 20 * kRate, 1e-12);
  EXPECT_EQ(s.rotation_rate[0], 0.0);  // 1 count: inside the dead zone
  EXPECT_EQ(s.rotation_rate[1], 0.0);  // -2 counts: inside the dead zone
  EXPECT_NEAR(s.rotation_rate[2], 1.0, 1e-12);
}

TEST_F(SpaceMouseReports, RatesClampToUnitRange) {
  const std::vector<std::uint8_t> r{0x01, 0xff, 0x7f, 0x00, 0x80, 0x00, 0x00};  // 32767, -32768, 0
  DeviceSample s;
  ASSERT_TRUE(decode_report(*profile_, r, s).ok());
  EXPECT_EQ(s.translation_rate[0], 1.0);
  EXPECT_EQ(s.translation_rate[1], -1.0);
}

TEST_F(SpaceMouseReports, MalformedReportsAreRejectedAndLeaveTheSample) {
  DeviceSample s;
  s.translation_rate = {0.5, 0.5, 0.5};
  const DeviceSample before = s;
  const std::vector<std::uint8_t> truncated{0x01, 0x64, 0x00, 0xce};
  DecodeResult r = decode_report(*profile_, truncated, s);
  EXPECT_EQ(r.error, DecodeError::too_short);
  EXPECT_EQ(r.needed, 7u);
  EXPECT_NE(describe(r, *profile_).find("needs at least 7"), std::string::npos);
  r = decode_report(*profile_, std::vector<std::uint8_t>{0x07, 0x00}, s);
  EXPECT_EQ(r.error, DecodeError::unknown_report_id);
  r = decode_report(*profile_, std::vector<std::uint8_t>{}, s);
  EXPECT_EQ(r.error, DecodeError::empty);
  EXPECT_EQ(s.translation_rate, before.translation_rate);
}

TEST(ReferenceDevice, InputReportDecodesToSI) {
  ProfileSet set = test::shipped_profiles();
  const Profile* p = find_profile(set, "hysim-reference");
  ASSERT_NE(p, nullptr);
  // x = 12345 um, y = -2000 um, z = 80000 um; q = (0.5, 0.5, 0.5, 0.5) in Q14 (8192); gripper 32768/65535; buttons
  // 0x81.
  const std::vector<std::uint8_t> r{0x01, 0x39, 0x30, 0x00, 0x00, 0x30, 0xf8, 0xff, 0xff, 0x80, 0x38, 0x01,
                                    0x00, 0x00, 0x20, 0x00, 0x20, 0x00, 0x20, 0x00, 0x20, 0x00, 0x80, 0x81};
  DeviceSample s;
  ASSERT_TRUE(decode_report(*p, r, s).ok());
  EXPECT_NEAR(s.position_m[0], 0.012345, 1e-12);
  EXPECT_NEAR(s.position_m[1], -0.002, 1e-12);
  EXPECT_NEAR(s.position_m[2], 0.08, 1e-12);
  for (double q : s.orientation_wxyz) EXPECT_NEAR(q, 0.5, 1e-12);
  EXPECT_NEAR(s.gripper, 32768.0 / 65535.0, 1e-9);
  EXPECT_EQ(s.buttons, 0x81u);
}

TEST(ReferenceDevice, UnnormalisedQuaternionIsNormalised) {
  ProfileSet set = test::shipped_profiles();
  const Profile* p = find_profile(set, "hysim-reference");
  ASSERT_NE(p, nullptr);
  std::vector<std::uint8_t> r(24, 0);
  r[0] = 0x01;
  r[13] = 0x00, r[14] = 0x30;  // qw = 12288
  r[15] = 0x00, r[16] = 0x40;  // qx = 16384
  DeviceSample s;
  ASSERT_TRUE(decode_report(*p, r, s).ok());
  EXPECT_NEAR(s.orientation_wxyz[0], 0.6, 1e-12);
  EXPECT_NEAR(s.orientation_wxyz[1], 0.8, 1e-12);
}

TEST(ReferenceDevice, ForceEncodesInMilliNewtonLittleEndianAndSaturates) {
  ProfileSet set = test::shipped_profiles();
  const Profile* p = find_profile(set, "hysim-reference");
  ASSERT_NE(p, nullptr);
  SafeOutput out;
  out.force_n = {1.5, -0.25, 100.0};  // 100 N saturates at 32767 mN rather than wrapping
  std::array<std::uint8_t, 64> buf{};
  ASSERT_EQ(encode_force(*p, out, buf), 13u);
  EXPECT_EQ(buf[0], 0x02);
  EXPECT_EQ(buf[1] | (buf[2] << 8), 1500);
  EXPECT_EQ(static_cast<std::int16_t>(buf[3] | (buf[4] << 8)), -250);
  EXPECT_EQ(buf[5] | (buf[6] << 8), 32767);
  out.force_n = {std::numeric_limits<double>::quiet_NaN(), 0, 0};
  ASSERT_EQ(encode_force(*p, out, buf), 13u);
  EXPECT_EQ(buf[1] | (buf[2] << 8), 0);
}

TEST(ReferenceDevice, FeatureReportFillsSpec) {
  ProfileSet set = test::shipped_profiles();
  const Profile* p = find_profile(set, "hysim-reference");
  ASSERT_NE(p, nullptr);
  // max force 2500 mN, torque 0, stiffness 1500 N/m, damping 400 mN*s/m, radius 60000 um, 6 / 3 DOF, v1.
  const std::vector<std::uint8_t> f{0x03, 0xc4, 0x09, 0x00, 0x00, 0xdc, 0x05, 0x90, 0x01,
                                    0x60, 0xea, 0x00, 0x00, 0x06, 0x03, 0x01, 0x00};
  DeviceSpec spec;
  ASSERT_TRUE(decode_feature(*p, f, spec));
  EXPECT_NEAR(spec.max_force_n, 2.5, 1e-12);
  EXPECT_NEAR(spec.max_stiffness_n_per_m, 1500, 1e-9);
  EXPECT_NEAR(spec.device_damping_n_s_per_m, 0.4, 1e-12);
  EXPECT_NEAR(spec.workspace_radius_m, 0.06, 1e-12);
  EXPECT_EQ(spec.sensed_dof, 6);
  EXPECT_EQ(spec.actuated_dof, 3);
}

TEST(Hex, AcceptsCommonSpellingsAndRejectsGarbage) {
  const auto spaced = parse_hex("01 64 00");
  ASSERT_TRUE(spaced) << spaced.error().message;
  EXPECT_EQ(*spaced, (std::vector<std::uint8_t>{1, 0x64, 0}));
  const auto prefixed_hex = parse_hex("0x01,0xFF");
  ASSERT_TRUE(prefixed_hex) << prefixed_hex.error().message;
  EXPECT_EQ(*prefixed_hex, (std::vector<std::uint8_t>{1, 0xff}));
  const auto colons = parse_hex("01:ce:ff");
  ASSERT_TRUE(colons) << colons.error().message;
  EXPECT_EQ(*colons, (std::vector<std::uint8_t>{1, 0xce, 0xff}));

  const auto odd = parse_hex("016");
  ASSERT_FALSE(odd);
  EXPECT_EQ(odd.error().kind, ErrorKind::bad_input);
  EXPECT_EQ(odd.error().message, "odd number of hex digits (3): each byte is two digits");
  const auto garbage = parse_hex("zz");
  ASSERT_FALSE(garbage);
  EXPECT_EQ(garbage.error().kind, ErrorKind::bad_input);
  EXPECT_EQ(garbage.error().message,
            "invalid character 'z' at position 0 (allowed: hex digits, optional spaces, ':' ',' '-' separators and 0x "
            "prefixes)");
  const auto empty = parse_hex("");
  ASSERT_FALSE(empty);
  EXPECT_EQ(empty.error().kind, ErrorKind::bad_input);
  EXPECT_EQ(empty.error().message, "no bytes given");
}

}  // namespace
}  // namespace hysim::haptics
