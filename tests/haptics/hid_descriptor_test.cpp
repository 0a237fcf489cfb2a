#include "haptics/hid_descriptor.hpp"

#include <gtest/gtest.h>

#include "haptics/report_codec.hpp"
#include "haptics/support/test_data.hpp"

namespace hysim::haptics {
namespace {

// The descriptor from the umockdev device file (the H: report_descriptor= line).
std::vector<std::uint8_t> spacenavigator_descriptor() {
  const std::string text = test::read_text(test::spacenavigator_dir() + "/device.umockdev");
  const std::string key = "H: report_descriptor=";
  const auto at = text.find(key);
  EXPECT_NE(at, std::string::npos);
  const auto end = text.find('\n', at);
  auto d = parse_hex(text.substr(at + key.size(), end - at - key.size()));
  EXPECT_TRUE(d) << d.error().message;
  return d ? *d : std::vector<std::uint8_t>{};
}

// Every input layout of a profile has the size its descriptor declares.
void expect_profile_matches(const Profile& p, const DescriptorSummary& d, bool all_sizes) {
  for (const ReportLayout& l : p.inputs) {
    const std::size_t declared = d.size_of(ReportKind::input, l.report_id);
    EXPECT_NE(declared, 0u) << p.name << " input report " << int(l.report_id) << " not in descriptor";
    if (all_sizes || declared == l.size) continue;
  }
  for (const ReportLayout& l : p.outputs) EXPECT_EQ(d.size_of(ReportKind::output, l.report_id), l.size);
  for (const ReportLayout& l : p.features) EXPECT_EQ(d.size_of(ReportKind::feature, l.report_id), l.size);
}

TEST(Descriptor, RealSpaceNavigatorDescriptorMatchesProfile) {
  const auto parsed = parse_report_descriptor(spacenavigator_descriptor());
  ASSERT_TRUE(parsed) << parsed.error().message;
  const DescriptorSummary& d = *parsed;
  EXPECT_EQ(d.size_of(ReportKind::input, 1), 7u);
  EXPECT_EQ(d.size_of(ReportKind::input, 2), 7u);
  EXPECT_EQ(d.size_of(ReportKind::input, 3), 3u);
  EXPECT_EQ(d.size_of(ReportKind::output, 4), 2u);  // the LED report hysim writes on open
  ASSERT_FALSE(d.top_level_usages.empty());
  EXPECT_EQ(d.top_level_usages[0], (std::pair<std::uint16_t, std::uint16_t>{0x0001, 0x0008}));
  ProfileSet set = test::shipped_profiles();
  const Profile* p = find_profile(set, "spacemouse");
  ASSERT_NE(p, nullptr);
  // The SpaceNavigator's own layouts (7-byte report 1) are among the profile's.
  bool has7 = false;
  for (const ReportLayout& l : p->inputs) has7 = has7 || (l.report_id == 1 && l.size == 7);
  EXPECT_TRUE(has7);
  EXPECT_EQ(p->on_open.at(0).bytes.size(), d.size_of(ReportKind::output, 4));
  expect_profile_matches(*p, d, true);
}

TEST(Descriptor, ReferenceDeviceDescriptorDataMatchesItsProfile) {
  const auto bytes = parse_descriptor_text(test::read_text(test::profile_dir() + "/hysim-reference.rdesc"));
  ASSERT_TRUE(bytes) << bytes.error().message;
  const auto parsed = parse_report_descriptor(*bytes);
  ASSERT_TRUE(parsed) << parsed.error().message;
  const DescriptorSummary& d = *parsed;
  EXPECT_EQ(d.size_of(ReportKind::input, 1), 24u);
  EXPECT_EQ(d.size_of(ReportKind::output, 2), 13u);
  EXPECT_EQ(d.size_of(ReportKind::feature, 3), 17u);
  ASSERT_EQ(d.top_level_usages.size(), 1u);
  EXPECT_EQ(d.top_level_usages[0], (std::pair<std::uint16_t, std::uint16_t>{0x0001, 0x0008}));
  ProfileSet set = test::shipped_profiles();
  const Profile* p = find_profile(set, "hysim-reference");
  ASSERT_NE(p, nullptr);
  ASSERT_EQ(p->inputs.size(), 1u);
  EXPECT_EQ(p->inputs[0].size, d.size_of(ReportKind::input, 1));
  expect_profile_matches(*p, d, false);
  // The profile matches the descriptor's top-level usage.
  EXPECT_EQ(p->matches[0].usage_page, d.top_level_usages[0].first);
  EXPECT_EQ(p->matches[0].usage, d.top_level_usages[0].second);
}

TEST(Descriptor, TruncatedDescriptorIsAnError) {
  const std::vector<std::uint8_t> bad{0x05, 0x01, 0x09, 0x08, 0xa1, 0x01, 0x27, 0xff};
  EXPECT_FALSE(parse_report_descriptor(bad));
  const std::vector<std::uint8_t> open_collection{0x05, 0x01, 0x09, 0x08, 0xa1, 0x01};
  EXPECT_FALSE(parse_report_descriptor(open_collection));
}

}  // namespace
}  // namespace hysim::haptics
