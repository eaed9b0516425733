#include <vistask/robots/arms/dh_kinematics.hpp>

#include <random>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <visp3/core/vpRxyzVector.h>

#include <vistask/core/error.hpp>

#include "kinematics_check.hpp"

using namespace vistask::robots;
using ::testing::HasSubstr;
using vistask::robots::testing::max_abs_diff;
using vistask::robots::testing::numeric_fJe;
using vistask::robots::testing::random_q;

namespace {

vpHomogeneousMatrix Rz(double t) {
  return vpHomogeneousMatrix(0, 0, 0, 0, 0, t);
}
vpHomogeneousMatrix Rx(double t) {
  return vpHomogeneousMatrix(0, 0, 0, t, 0, 0);
}
vpHomogeneousMatrix Tz(double d) {
  return vpHomogeneousMatrix(0, 0, d, 0, 0, 0);
}
vpHomogeneousMatrix Tx(double a) {
  return vpHomogeneousMatrix(a, 0, 0, 0, 0, 0);
}

// A random chain with non-trivial base and flange transforms.
DhKinematics random_chain(std::mt19937& rng, unsigned n) {
  std::uniform_real_distribution<double> len(-0.5, 0.5), ang(-3.0, 3.0);
  std::vector<DhJoint> joints;
  for (unsigned i = 0; i < n; ++i)
    joints.push_back({len(rng), ang(rng), len(rng), ang(rng), -3.0, 3.0, 1.0});
  const vpHomogeneousMatrix fM0(len(rng), len(rng), len(rng), ang(rng), ang(rng), ang(rng));
  const vpHomogeneousMatrix nMe(len(rng), len(rng), len(rng), ang(rng), ang(rng), ang(rng));
  return DhKinematics("random", joints, fM0, nMe);
}

std::string message_of(const std::vector<DhJoint>& joints) {
  try {
    DhKinematics("arm", joints);
  } catch (const vistask::Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(DhKinematics, LinkTransformIsRzTzTxRx) {
  DhKinematics arm("one", {{0.3, 0.7, -0.2, 0.4, -3, 3, 1}});
  const double q = -1.1;
  const vpHomogeneousMatrix expected = Rz(0.4 + q) * Tz(-0.2) * Tx(0.3) * Rx(0.7);
  EXPECT_LT(max_abs_diff(arm.link_transform(0, q), expected), 1e-12);
}

TEST(DhKinematics, ForwardKinematicsChainsBaseLinksAndFlange) {
  std::mt19937 rng(7);
  const DhKinematics arm = random_chain(rng, 5);
  const vpColVector q = random_q(arm, rng);
  vpHomogeneousMatrix M = arm.fM0();
  for (unsigned i = 0; i < arm.dof(); ++i) M = M * arm.link_transform(i, q[i]);
  EXPECT_LT(max_abs_diff(arm.fMe(q), M * arm.flange_Me()), 1e-12);
}

TEST(DhKinematics, JacobianMatchesFiniteDifferencesOnRandomChains) {
  std::mt19937 rng(42);
  for (int trial = 0; trial < 50; ++trial) {
    const DhKinematics arm = random_chain(rng, 1 + trial % 8);
    const vpColVector q = random_q(arm, rng);
    EXPECT_LT(max_abs_diff(arm.fJe(q), numeric_fJe(arm, q)), 1e-6) << "trial " << trial;
  }
}

TEST(DhKinematics, LimitsComeFromTheJoints) {
  DhKinematics arm("two", {{0, 0, 0, 0, -1, 2, 0.5}, {0, 0, 0, 0, -3, 0.5, 4}});
  EXPECT_EQ(arm.dof(), 2u);
  EXPECT_EQ(arm.name(), "two");
  EXPECT_DOUBLE_EQ(arm.q_min()[1], -3);
  EXPECT_DOUBLE_EQ(arm.q_max()[0], 2);
  EXPECT_DOUBLE_EQ(arm.qdot_max()[1], 4);
}

TEST(DhKinematics, RejectsEmptyChain) {
  EXPECT_THAT(message_of({}), HasSubstr("empty joint chain"));
}

TEST(DhKinematics, RejectsInvertedLimitsNamingTheJoint) {
  std::vector<DhJoint> joints(4);
  joints[2].q_min = 1.0;
  joints[2].q_max = 1.0;
  const std::string msg = message_of(joints);
  EXPECT_THAT(msg, HasSubstr("joint 2"));
  EXPECT_THAT(msg, HasSubstr("q_min"));
}

TEST(DhKinematics, RejectsNonPositiveSpeedLimitNamingTheJoint) {
  std::vector<DhJoint> joints(3);
  joints[1].qdot_max = 0.0;
  const std::string msg = message_of(joints);
  EXPECT_THAT(msg, HasSubstr("joint 1"));
  EXPECT_THAT(msg, HasSubstr("qdot_max"));
}

TEST(DhKinematics, RejectsNonFiniteParameter) {
  std::vector<DhJoint> joints(2);
  joints[1].d = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(message_of(joints), HasSubstr("joint 1"));
}
