#include "physics/model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace hysim::physics {
namespace {

ModelBuilder two_nodes() {
  ModelBuilder b;
  b.add_node({0, 0, 0}, 0.001, Material::polyp);
  b.add_node({0.002, 0, 0}, 0.002, Material::polyp);
  return b;
}

TEST(ModelBuilder, BuildsStructureOfArrays) {
  auto b = two_nodes();
  b.fix_node(0);
  b.add_spring({.a = 0,
                .b = 1,
                .rest_length_m = 0.002,
                .stiffness_n_per_m = 50.0,
                .damping_n_s_per_m = 0.01,
                .kind = SpringKind::surface,
                .material = Material::polyp});
  const auto model = b.build();
  ASSERT_TRUE(model) << model.error().message;
  EXPECT_EQ(model->node_count(), 2u);
  EXPECT_EQ(model->spring_count(), 1u);
  EXPECT_EQ(model->inv_mass_per_kg[0], 0.0);
  EXPECT_DOUBLE_EQ(model->inv_mass_per_kg[1], 500.0);
  EXPECT_DOUBLE_EQ(model->rest_position(1).x(), 0.002);
  EXPECT_EQ(model->count_springs(SpringKind::surface), 1u);
  EXPECT_EQ(model->count_springs(SpringKind::fusion), 0u);
}

TEST(ModelBuilder, RejectsBadSprings) {
  struct Case {
    SpringSpec spec;
    const char* fragment;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Case cases[] = {
      {{.a = 0, .b = 5, .rest_length_m = 0, .stiffness_n_per_m = 1}, "out of range"},
      {{.a = 1, .b = 1, .rest_length_m = 0, .stiffness_n_per_m = 1}, "itself"},
      {{.a = 0, .b = 1, .rest_length_m = -1, .stiffness_n_per_m = 1}, "rest length"},
      {{.a = 0, .b = 1, .rest_length_m = 0, .stiffness_n_per_m = 0}, "stiffness"},
      {{.a = 0, .b = 1, .rest_length_m = 0, .stiffness_n_per_m = nan}, "stiffness"},
      {{.a = 0, .b = 1, .rest_length_m = 0, .stiffness_n_per_m = 1, .damping_n_s_per_m = -1}, "damping"},
  };
  for (const auto& c : cases) {
    auto b = two_nodes();
    b.add_spring(c.spec);
    const auto model = b.build();
    ASSERT_FALSE(model);
    EXPECT_NE(model.error().message.find(c.fragment), std::string::npos) << model.error().message;
    EXPECT_NE(model.error().message.find("spring 0"), std::string::npos) << model.error().message;
  }
}

TEST(ModelBuilder, RejectsBadNodes) {
  ModelBuilder b;
  b.add_node({0, 0, 0}, 0.0, Material::myoma);
  EXPECT_FALSE(b.build());
  ModelBuilder c;
  c.add_node({std::nan(""), 0, 0}, 1.0, Material::myoma);
  const auto model = c.build();
  ASSERT_FALSE(model);
  EXPECT_NE(model.error().message.find("node 0"), std::string::npos);
}

TEST(ModelBuilder, RejectsBadSleepOptions) {
  const auto build = [](double speed, double wake) {
    ModelBuilder b;
    b.add_node({0, 0, 0}, 1.0, Material::myoma);
    SolverOptions o;
    o.sleep_speed_m_s = speed;
    o.wake_pressure_pa = wake;
    return b.build(o);
  };
  EXPECT_TRUE(build(0.0, 1.0));
  EXPECT_TRUE(build(1e-4, 0.5));
  const auto slow = build(-1e-4, 1.0);
  ASSERT_FALSE(slow);
  EXPECT_NE(slow.error().message.find("sleep_speed_m_s"), std::string::npos) << slow.error().message;
  const auto wake = build(1e-4, 0.0);
  ASSERT_FALSE(wake);
  EXPECT_NE(wake.error().message.find("wake_pressure_pa"), std::string::npos) << wake.error().message;
  EXPECT_FALSE(build(std::nan(""), 1.0));
}

TEST(Expected, CarriesValueOrError) {
  Expected<int> good = 3;
  Expected<int> bad = fail("x: out of range");
  EXPECT_TRUE(good);
  EXPECT_EQ(*good, 3);
  EXPECT_FALSE(bad);
  EXPECT_EQ(bad.error().message, "x: out of range");
  Status ok;
  Status err = fail("nope");
  EXPECT_TRUE(ok);
  EXPECT_FALSE(err);
}

}  // namespace
}  // namespace hysim::physics
