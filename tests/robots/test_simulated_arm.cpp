#include <vistask/robots/arms/simulated_arm.hpp>

#include <memory>
#include <random>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <visp3/core/vpPoseVector.h>

#include <vistask/core/error.hpp>
#include <vistask/robots/arms/arm_models.hpp>

#include "kinematics_check.hpp"

using namespace vistask::robots;
using ::testing::HasSubstr;
using vistask::robots::testing::max_abs_diff;
using vistask::robots::testing::random_q;

namespace {

std::shared_ptr<const ArmKinematics> wam() {
  return std::make_shared<const DhKinematics>(barrett_wam());
}

SimulatedArm velocity_arm(std::shared_ptr<const ArmKinematics> kin, double dt = 0.04) {
  SimulatedArm arm(std::move(kin), vpHomogeneousMatrix(), dt);
  arm.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
  return arm;
}

}  // namespace

TEST(SimulatedArm, StartsAtZeroOrMidRange) {
  SimulatedArm wam_arm(wam());
  EXPECT_EQ(wam_arm.q().size(), 7u);
  for (unsigned i = 0; i < 7; ++i) EXPECT_DOUBLE_EQ(wam_arm.q()[i], 0.0);
  // Jaco joints 2 and 3 do not include 0: they start mid-range (pi).
  SimulatedArm jaco(std::make_shared<const DhKinematics>(kinova_jaco()));
  EXPECT_NEAR(jaco.q()[1], M_PI, 1e-12);
  EXPECT_NEAR(jaco.q()[2], M_PI, 1e-12);
}

TEST(SimulatedArm, IntegratesJointVelocityOverTheSamplingTime) {
  SimulatedArm arm = velocity_arm(wam(), 0.01);
  const vpColVector q0 = arm.q();
  vpColVector qdot(7);
  for (unsigned i = 0; i < 7; ++i) qdot[i] = 0.1 * (static_cast<double>(i) - 3.0);
  arm.setVelocity(vpRobot::JOINT_STATE, qdot);
  for (unsigned i = 0; i < 7; ++i) EXPECT_DOUBLE_EQ(arm.q()[i], q0[i] + qdot[i] * 0.01);
  EXPECT_FALSE(arm.velocity_saturated());
  EXPECT_FALSE(arm.joint_limit_reached());
  vpColVector d;
  arm.getDisplacement(vpRobot::JOINT_STATE, d);
  EXPECT_LT(max_abs_diff(d, qdot * 0.01), 1e-15);
}

TEST(SimulatedArm, IgnoresVelocityOutsideVelocityControl) {
  SimulatedArm arm(wam());
  const vpColVector q0 = arm.q();
  arm.setVelocity(vpRobot::JOINT_STATE, vpColVector(7, 0.5));
  EXPECT_LT(max_abs_diff(arm.q(), q0), 1e-15);
}

TEST(SimulatedArm, SaturationScalesTheWholeVectorKeepingItsDirection) {
  auto kin = wam();
  SimulatedArm arm = velocity_arm(kin);
  vpColVector cmd(7);
  for (unsigned i = 0; i < 7; ++i) cmd[i] = (i % 2 ? -1.0 : 1.0) * (1.0 + i);  // up to 7 rad/s
  arm.setVelocity(vpRobot::JOINT_STATE, cmd);
  EXPECT_TRUE(arm.velocity_saturated());
  const vpColVector applied = arm.qdot(), vmax = kin->qdot_max();
  double worst = 0;
  for (unsigned i = 0; i < 7; ++i) {
    EXPECT_LE(std::abs(applied[i]), vmax[i] * (1 + 1e-12));
    worst = std::max(worst, std::abs(applied[i]) / vmax[i]);
  }
  EXPECT_NEAR(worst, 1.0, 1e-12);  // scaled exactly onto the limit
  const double s = applied[0] / cmd[0];
  EXPECT_GT(s, 0.0);
  EXPECT_LT(max_abs_diff(applied, cmd * s), 1e-12);  // parallel to the command
}

TEST(SimulatedArm, NeverLeavesJointLimitsAndReportsThem) {
  auto kin = wam();
  SimulatedArm arm = velocity_arm(kin, 0.1);
  vpColVector cmd(7, 100.0);
  cmd[1] = -100.0;
  bool reported = false;
  const vpColVector lo = kin->q_min(), hi = kin->q_max();
  for (int k = 0; k < 200; ++k) {
    arm.setVelocity(vpRobot::JOINT_STATE, cmd);
    reported = reported || arm.joint_limit_reached();
    for (unsigned i = 0; i < 7; ++i) {
      ASSERT_GE(arm.q()[i], lo[i]);
      ASSERT_LE(arm.q()[i], hi[i]);
    }
  }
  EXPECT_TRUE(reported);
  EXPECT_TRUE(arm.joint_limit_reached());  // still pushing against the limit
  EXPECT_DOUBLE_EQ(arm.q()[1], lo[1]);
  EXPECT_DOUBLE_EQ(arm.q()[0], hi[0]);
}

TEST(SimulatedArm, IsDeterministic) {
  SimulatedArm a = velocity_arm(wam()), b = velocity_arm(wam());
  std::mt19937 rng(9);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int k = 0; k < 100; ++k) {
    vpColVector cmd(7);
    for (unsigned i = 0; i < 7; ++i) cmd[i] = n(rng);
    a.setVelocity(vpRobot::JOINT_STATE, cmd);
    b.setVelocity(vpRobot::JOINT_STATE, cmd);
  }
  for (unsigned i = 0; i < 7; ++i) EXPECT_EQ(a.q()[i], b.q()[i]);
}

TEST(SimulatedArm, PositionsInJointsAndReferenceFrame) {
  auto kin = wam();
  const vpHomogeneousMatrix wMf(0.5, -0.2, 0.1, 0, 0, 0.7);
  SimulatedArm arm(kin, wMf);
  std::mt19937 rng(4);
  const vpColVector q = random_q(*kin, rng);
  arm.setPosition(vpRobot::JOINT_STATE, q);
  vpColVector got;
  arm.getPosition(vpRobot::JOINT_STATE, got);
  EXPECT_LT(max_abs_diff(got, q), 1e-15);
  arm.getPosition(vpRobot::REFERENCE_FRAME, got);
  EXPECT_LT(max_abs_diff(got, vpPoseVector(kin->fMe(q))), 1e-12);
  EXPECT_LT(max_abs_diff(arm.wMe(), wMf * kin->fMe(q)), 1e-12);
}

TEST(SimulatedArm, SetPositionOutsideLimitsNamesTheJoint) {
  SimulatedArm arm(wam());
  vpColVector q(7, 0.0);
  q[3] = 3.5;  // joint 3 (0-based) upper limit is 3.1
  try {
    arm.setPosition(vpRobot::JOINT_STATE, q);
    FAIL() << "no throw";
  } catch (const vistask::Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("joint 3"));
  }
  EXPECT_THROW(arm.setPosition(vpRobot::JOINT_STATE, vpColVector(6, 0.0)), vistask::Error);
}

TEST(SimulatedArm, UnsupportedFramesAreNamed) {
  SimulatedArm arm = velocity_arm(wam());
  try {
    arm.setVelocity(vpRobot::MIXT_FRAME, vpColVector(6, 0.0));
    FAIL() << "no throw";
  } catch (const vistask::Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("MIXT_FRAME"));
  }
  vpColVector v;
  EXPECT_THROW(arm.getPosition(vpRobot::MIXT_FRAME, v), vistask::Error);
}

TEST(SimulatedArm, JacobiansInBaseAndEndEffectorFramesAgree) {
  auto kin = wam();
  SimulatedArm arm(kin);
  std::mt19937 rng(8);
  arm.setPosition(vpRobot::JOINT_STATE, random_q(*kin, rng, 0.3));
  vpMatrix fJe, eJe;
  arm.get_fJe(fJe);
  arm.get_eJe(eJe);
  const vpRotationMatrix fRe = arm.fMe().getRotationMatrix();
  vpMatrix R6(6, 6, 0.0);
  for (unsigned r = 0; r < 3; ++r)
    for (unsigned c = 0; c < 3; ++c) R6[r][c] = R6[r + 3][c + 3] = fRe[r][c];
  EXPECT_LT(max_abs_diff(R6 * eJe, fJe), 1e-12);
}

TEST(SimulatedArm, CartesianVelocityMapsThroughThePseudoInverse) {
  auto kin = wam();
  SimulatedArm arm = velocity_arm(kin, 0.01);
  std::mt19937 rng(10);
  arm.setPosition(vpRobot::JOINT_STATE, random_q(*kin, rng, 0.5));
  vpColVector v_e(6);
  v_e[0] = 0.02;
  v_e[2] = -0.01;
  v_e[4] = 0.05;
  vpMatrix eJe;
  arm.get_eJe(eJe);
  arm.setVelocity(vpRobot::END_EFFECTOR_FRAME, v_e);
  EXPECT_LT(max_abs_diff(eJe * arm.qdot(), v_e), 1e-9);  // 7 DOF: exact, minimum norm

  vpColVector v_f(6);
  v_f[1] = 0.03;
  v_f[3] = -0.02;
  vpMatrix fJe;
  arm.get_fJe(fJe);
  arm.setVelocity(vpRobot::REFERENCE_FRAME, v_f);
  EXPECT_LT(max_abs_diff(fJe * arm.qdot(), v_f), 1e-9);
}

TEST(SimulatedArm, ACameraFrameTwistMovesTheFrameSetByEMcAtThatTwist) {
  // A tool frame 0.15 m along z_e and turned about x_e: a small step of its twist v_c
  // moves it by exp(v_c dt), to first order, whatever the joints do to get there.
  SimulatedArm arm = velocity_arm(wam(), 0.001);
  arm.setPosition(vpRobot::JOINT_STATE, vpColVector({0.2, 0.6, -0.3, 1.4, 0.2, 0.5, 0.1}));
  const vpHomogeneousMatrix eMc(0.0, 0.02, 0.15, 0.3, 0.0, 0.1);
  arm.set_eMc(eMc);
  EXPECT_EQ(arm.get_eMc(), eMc);
  vpColVector v_c(6);
  v_c[0] = 0.03;
  v_c[1] = -0.01;
  v_c[5] = 0.2;
  const vpHomogeneousMatrix fMc0 = arm.fMe() * eMc;
  arm.setVelocity(vpRobot::CAMERA_FRAME, v_c);
  const vpHomogeneousMatrix c0Mc1 = fMc0.inverse() * arm.fMe() * eMc;
  const vpColVector moved = vpColVector(vpPoseVector(c0Mc1));
  EXPECT_LT(max_abs_diff(moved, v_c * 0.001), 2e-8);  // second order in dt
  vpHomogeneousMatrix bad;
  bad[0][0] = 2.0;
  EXPECT_THROW(arm.set_eMc(bad), vistask::Error);
}

TEST(SimulatedArm, RejectsBadConfiguration) {
  EXPECT_THROW(SimulatedArm(nullptr), vistask::Error);
  EXPECT_THROW(SimulatedArm(wam(), vpHomogeneousMatrix(), 0.0), vistask::Error);
  SimulatedArm arm = velocity_arm(wam());
  EXPECT_THROW(arm.setSamplingTime(-1.0), vistask::Error);
  EXPECT_THROW(arm.setVelocity(vpRobot::JOINT_STATE, vpColVector(6, 0.0)), vistask::Error);
}

TEST(SimulatedArm, Viper850FollowsTheSameContract) {
  SimulatedArm arm = velocity_arm(viper850(), 0.02);
  const vpColVector q0 = arm.q();
  vpColVector qdot(6, 0.1);
  arm.setVelocity(vpRobot::JOINT_STATE, qdot);
  EXPECT_LT(max_abs_diff(arm.q(), q0 + qdot * 0.02), 1e-15);
}

TEST(SimulatedArm, StatesTheModelsJointLimitsToTheServoLoop) {
  for (const auto& model : {wam(), std::shared_ptr<const ArmKinematics>(
                                       std::make_shared<const DhKinematics>(kinova_jaco()))}) {
    SimulatedArm arm(model);
    // Through the interface the servo loop looks for on a vpRobot.
    const vpRobot& robot = arm;
    const auto* provider = dynamic_cast<const vistask::tasks::JointLimitsProvider*>(&robot);
    ASSERT_NE(provider, nullptr);
    const vistask::tasks::JointLimits lim = provider->joint_limits();
    EXPECT_EQ(lim.q_min, model->q_min());
    EXPECT_EQ(lim.q_max, model->q_max());
    EXPECT_EQ(lim.qdot_max, model->qdot_max());
    ASSERT_EQ(lim.q_min.size(), model->dof());
  }
}
