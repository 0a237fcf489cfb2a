#include "scenarios/seed.hpp"

#include <gtest/gtest.h>

namespace hysim::scenarios {
namespace {

TEST(Seed, ParsesDecimalAndHex) {
  EXPECT_EQ(*parse_seed("12345"), 12345u);
  EXPECT_EQ(*parse_seed("0x3039"), 12345u);
  EXPECT_EQ(*parse_seed("18446744073709551615"), 18446744073709551615u);
}

TEST(Seed, RejectsWithAllowedRange) {
  for (const char* bad : {"", "-1", "12a", "18446744073709551616", "0x", " 1", "1.5"}) {
    const auto seed = parse_seed(bad);
    ASSERT_FALSE(seed) << bad;
    EXPECT_NE(seed.error().message.find("allowed: 0 to 18446744073709551615"), std::string::npos);
  }
}

TEST(Seed, DrawnSeedsDiffer) { EXPECT_NE(draw_seed(), draw_seed()); }

}  // namespace
}  // namespace hysim::scenarios
