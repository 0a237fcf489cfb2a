#include "physics/material.hpp"

#include <gtest/gtest.h>

namespace hysim::physics {
namespace {

TEST(Material, OrderingFollowsTableOne) {
  // Paper Table 1 and clinical facts: polyp softer than endometrium, myoma stiffer than myometrium.
  EXPECT_LT(preset(Material::polyp).youngs_modulus_pa, preset(Material::endometrium).youngs_modulus_pa);
  EXPECT_LT(preset(Material::endometrium).youngs_modulus_pa, preset(Material::myometrium).youngs_modulus_pa);
  EXPECT_LT(preset(Material::myometrium).youngs_modulus_pa, preset(Material::myoma).youngs_modulus_pa);
  const double contrast = preset(Material::myoma).youngs_modulus_pa / preset(Material::myometrium).youngs_modulus_pa;
  EXPECT_GE(contrast, 1.3);  // leiomyoma/myometrium contrast 1.3-2.3 across elastography studies
  EXPECT_LE(contrast, 2.6);
}

TEST(Material, SpringStiffnessIsModulusTimesLength) {
  EXPECT_DOUBLE_EQ(lattice_spring_stiffness(Material::myoma, 0.002), 150.0e3 * 0.002);
}

}  // namespace
}  // namespace hysim::physics
