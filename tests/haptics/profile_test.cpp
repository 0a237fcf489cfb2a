#include "haptics/profile.hpp"

#include <gtest/gtest.h>

#include "haptics/report_codec.hpp"
#include "haptics/support/test_data.hpp"

namespace hysim::haptics {
namespace {

const char* kMinimal = R"(schema = 1
name = "test"
role = "endoscope"
[[match]]
vendor_id = 0x1234
product_id = 0x5678
usage_page = 1
usage = 8
[[input]]
report_id = 1
size = 3
[[input.field]]
name = "lens"
offset = 1
type = "i16le"
scale = 0.1
units = "deg"
dead_zone = 0.5
target = "lens_rotation"
)";

TEST(Profiles, ShippedProfilesLoadWithoutErrors) {
  ProfileSet set = test::shipped_profiles();
  ASSERT_NE(find_profile(set, "spacemouse"), nullptr);
  ASSERT_NE(find_profile(set, "hysim-reference"), nullptr);
  const Profile& sm = *find_profile(set, "spacemouse");
  EXPECT_EQ(sm.spec.role, Role::endoscope);
  EXPECT_EQ(sm.spec.actuated_dof, 0);
  const DeviceMatch* m = find_match(sm, 0x046d, 0xc626, 0x0001, 0x0008);
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->model, "SpaceNavigator");
  // The vendor-defined collections of the same device do not match (filter on usage).
  EXPECT_EQ(find_match(sm, 0x046d, 0xc626, 0xff00, 0x0001), nullptr);
  EXPECT_EQ(find_match(sm, 0x046d, 0x0001, 0x0001, 0x0008), nullptr);
}

TEST(Profiles, FieldUnitsScaleAndDeadZone) {
  const Expected<Profile> r = parse_profile(kMinimal, "test.toml");
  ASSERT_TRUE(r) << r.error().message;
  DeviceSample s;
  // 300 counts * 0.1 = 30 deg
  ASSERT_TRUE(decode_report(*r, std::vector<std::uint8_t>{1, 0x2c, 0x01}, s).ok());
  EXPECT_NEAR(s.lens_rotation_rad, 30.0 * 3.14159265358979323846 / 180.0, 1e-12);
  // 5 counts * 0.1 = 0.5 deg: inside the dead zone
  ASSERT_TRUE(decode_report(*r, std::vector<std::uint8_t>{1, 5, 0}, s).ok());
  EXPECT_EQ(s.lens_rotation_rad, 0.0);
}

struct BadCase {
  const char* from;
  const char* to;
  const char* message;
};

TEST(Profiles, BadProfilesNameFileLineAndAllowedValues) {
  const BadCase cases[] = {
      {"type = \"i16le\"", "type = \"i24\"", "test.toml:15: input (report 1) field 'lens'.type 'i24': allowed u8"},
      {"units = \"deg\"", "units = \"mm\"", "does not fit target 'lens_rotation'"},
      {"offset = 1", "offset = 2", "exceeds report size 3"},
      {"target = \"lens_rotation\"", "target = \"force.x\"", "force targets belong in output reports"},
      {"role = \"endoscope\"", "role = \"pilot\"", "test.toml:3: profile.role 'pilot': allowed endoscope"},
      {"schema = 1", "schema = 2", "out of range [1, 1]"},
      {"vendor_id = 0x1234", "vendor_id = 0x12345", "match.vendor_id = 74565: out of range [0, 65535]"},
      {"scale = 0.1", "scale = 0.0", "scale: must not be 0"},
      {"size = 3", "size = 3\nsize = 4", "test.toml:"},  // TOML syntax error (redefinition)
  };
  for (const BadCase& c : cases) {
    std::string text = kMinimal;
    const auto at = text.find(c.from);
    ASSERT_NE(at, std::string::npos) << c.from;
    text.replace(at, std::string(c.from).size(), c.to);
    const Expected<Profile> r = parse_profile(text, "test.toml");
    ASSERT_FALSE(r) << c.to;
    EXPECT_EQ(r.error().kind, ErrorKind::bad_input);
    EXPECT_NE(r.error().message.find(c.message), std::string::npos) << "got: " << r.error().message;
  }
}

TEST(Profiles, MissingDirectoryIsAnErrorNotACrash) {
  ProfileSet set = load_profile_dir("/nonexistent/hysim/profiles");
  EXPECT_TRUE(set.profiles.empty());
  ASSERT_EQ(set.errors.size(), 1u);
}

}  // namespace
}  // namespace hysim::haptics
