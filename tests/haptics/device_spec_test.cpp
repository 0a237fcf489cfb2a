#include "haptics/device_spec.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace hysim::haptics {
namespace {

TEST(Passivity, StiffnessLimitIsTwoBOverT) {
  // b = 0.002 N·s/m at 1 kHz allows K < 4 N/m... times 1000: 2*0.002/0.001 = 4 N/m.
  EXPECT_DOUBLE_EQ(passivity_stiffness_limit(0.002, 0.001), 4.0);
  EXPECT_DOUBLE_EQ(passivity_stiffness_limit(1.0, 0.0005), 4000.0);
}

TEST(Passivity, InvalidInputsAllowNoStiffness) {
  EXPECT_EQ(passivity_stiffness_limit(1.0, 0.0), 0.0);
  EXPECT_EQ(passivity_stiffness_limit(-1.0, 0.001), 0.0);
  EXPECT_EQ(passivity_stiffness_limit(std::numeric_limits<double>::quiet_NaN(), 0.001), 0.0);
}

}  // namespace
}  // namespace hysim::haptics
