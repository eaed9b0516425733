#include <vistask/robots/arms/viper850_kinematics.hpp>

#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <vistask/core/error.hpp>

#include "kinematics_check.hpp"

using namespace vistask::robots;
using vistask::robots::testing::max_abs_diff;
using vistask::robots::testing::numeric_fJe;
using vistask::robots::testing::random_q;

TEST(Viper850Kinematics, ForwardKinematicsIsViSPs) {
  const Viper850Kinematics arm;
  vpViper850 viper;
  std::mt19937 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    const vpColVector q = random_q(arm, rng);
    vpHomogeneousMatrix fMe;
    viper.get_fMe(q, fMe);
    EXPECT_LT(max_abs_diff(arm.fMe(q), fMe), 1e-12);
  }
}

TEST(Viper850Kinematics, JacobianMatchesFiniteDifferences) {
  const Viper850Kinematics arm;
  std::mt19937 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    const vpColVector q = random_q(arm, rng, 0.05);
    EXPECT_LT(max_abs_diff(arm.fJe(q), numeric_fJe(arm, q)), 1e-6) << "trial " << trial;
  }
}

TEST(Viper850Kinematics, LimitsAreTheModels) {
  const Viper850Kinematics arm(1.5);
  const vpViper850 viper;
  EXPECT_EQ(arm.dof(), 6u);
  for (unsigned i = 0; i < 6; ++i) {
    EXPECT_DOUBLE_EQ(arm.q_min()[i], viper.getJointMin()[i]);
    EXPECT_DOUBLE_EQ(arm.q_max()[i], viper.getJointMax()[i]);
    EXPECT_DOUBLE_EQ(arm.qdot_max()[i], 1.5);
  }
}

TEST(Viper850Kinematics, RejectsNonPositiveSpeed) {
  EXPECT_THROW(Viper850Kinematics(0.0), vistask::Error);
}

TEST(Viper850Kinematics, JacobianEqualsViSPsFJe) {
  const Viper850Kinematics arm;
  std::mt19937 rng(6);
  for (int trial = 0; trial < 10; ++trial) {
    const vpColVector q = random_q(arm, rng);
    vpMatrix fJe;
    arm.model().get_fJe(q, fJe);
    EXPECT_LT(max_abs_diff(arm.fJe(q), fJe), 1e-12);
  }
}
