// The dynamic arms (robots/dynamics): the same kinematics as robots/arms, the equation of
// motion against independent computations (the potential energy from the DH frames, one
// integration step), gravity compensation, torque limits, joint limits, and bad input.
#include <vistask/robots/dynamics/arm_dynamics_model.hpp>
#include <vistask/robots/dynamics/dynamic_arm.hpp>
#include <vistask/robots/dynamics/dynamic_joint_drive.hpp>
#include <vistask/robots/dynamics/joint_control.hpp>

#include <cstring>
#include <random>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../support/error_of.hpp"

#include <vistask/core/error.hpp>
#include <vistask/robots/arms/arm_models.hpp>
#include <vistask/robots/arms/simulated_arm.hpp>

#include "kinematics_check.hpp"

using namespace vistask::robots;
using ::testing::HasSubstr;
using vistask::robots::testing::max_abs_diff;
using vistask::robots::testing::random_q;

namespace {

using vistask::test::error_of;

struct Case {
  const char* name;
  ArmDynamicsModel (*model)();
  std::shared_ptr<const ArmKinematics> (*reference)();
};

std::shared_ptr<const ArmKinematics> wam_reference() {
  return std::make_shared<const DhKinematics>(barrett_wam());
}
std::shared_ptr<const ArmKinematics> jaco_reference() {
  return std::make_shared<const DhKinematics>(kinova_jaco());
}

const Case kCases[] = {{"barrett_wam", barrett_wam_dynamics, wam_reference},
                       {"kinova_jaco", kinova_jaco_dynamics, jaco_reference},
                       {"viper850", viper850_dynamics, viper850}};

// Potential energy of the links in gravity g, from the DH frames of the kinematic model:
// V = -sum m_i g . p_i(q), p_i the centre of mass of link i in f.
double potential_energy(const ArmDynamicsModel& m, const vpColVector& q,
                        const vpTranslationVector& g) {
  vpHomogeneousMatrix fMi = m.kinematics.fM0();
  double V = 0.0;
  for (unsigned i = 0; i < m.kinematics.dof(); ++i) {
    fMi = fMi * m.kinematics.link_transform(i, q[i]);
    const vpTranslationVector p = fMi * m.links[i].com;
    V -= m.links[i].mass * (g[0] * p[0] + g[1] * p[1] + g[2] * p[2]);
  }
  return V;
}

}  // namespace

TEST(DynamicArm, ForwardKinematicsAndJacobianAgreeWithTheKinematicModelsTo1e9) {
  for (const Case& c : kCases) {
    DynamicArm arm(c.model());
    const auto reference = c.reference();
    ASSERT_EQ(arm.dof(), reference->dof()) << c.name;
    std::mt19937 rng(7);
    for (int trial = 0; trial < 50; ++trial) {
      const vpColVector q = random_q(*reference, rng);
      arm.set_state(q);
      EXPECT_LT(max_abs_diff(arm.fMe(), reference->fMe(q)), 1e-9) << c.name << " trial " << trial;
      EXPECT_LT(max_abs_diff(arm.fJe(), reference->fJe(q)), 1e-9) << c.name << " trial " << trial;
    }
    // Same limits as the kinematic model.
    EXPECT_LT(max_abs_diff(arm.model().kinematics.q_min(), reference->q_min()), 1e-12) << c.name;
    EXPECT_LT(max_abs_diff(arm.model().kinematics.q_max(), reference->q_max()), 1e-12) << c.name;
  }
}

TEST(DynamicArm, GravityTorqueIsTheGradientOfThePotentialEnergyOfTheDhFrames) {
  for (const Case& c : kCases) {
    DynamicArm arm(c.model());
    const ArmDynamicsModel& m = arm.model();
    std::mt19937 rng(11);
    for (int trial = 0; trial < 10; ++trial) {
      const vpColVector q = random_q(m.kinematics, rng, 1e-2);
      arm.set_state(q);
      const vpColVector g = arm.gravity_torque();
      const double h = 1e-6;
      for (unsigned j = 0; j < arm.dof(); ++j) {
        vpColVector qp = q, qm = q;
        qp[j] += h;
        qm[j] -= h;
        const double dV = (potential_energy(m, qp, arm.params().gravity_f) -
                           potential_energy(m, qm, arm.params().gravity_f)) /
                          (2 * h);
        // DART's g(q) is the torque gravity exerts, tau_g = -dV/dq; holding needs +dV/dq.
        EXPECT_NEAR(g[j], dV, 1e-6 * (1.0 + std::abs(dV))) << c.name << " joint " << j + 1;
      }
    }
  }
}

TEST(DynamicArm, OneStepFollowsTheEquationOfMotion) {
  for (const Case& c : kCases) {
    DynamicsParams params;
    params.time_step = 1e-5;
    DynamicArm arm(c.model(), params);
    const ArmDynamicsModel& m = arm.model();
    std::mt19937 rng(13);
    const vpColVector q = random_q(m.kinematics, rng, 0.2);
    arm.set_state(q);
    const vpMatrix M = arm.mass_matrix();
    EXPECT_LT(max_abs_diff(M, M.t()), 1e-12) << c.name;
    const vpColVector eig = M.eigenValues();
    EXPECT_GT(eig.getMinValue(), 0.0) << c.name;
    vpColVector tau(arm.dof());
    for (unsigned j = 0; j < arm.dof(); ++j) tau[j] = 0.3 * m.tau_max[j] * ((j % 2) ? 1.0 : -1.0);
    ASSERT_EQ(arm.set_torque(tau), TorqueStatus::Applied);
    const vpColVector h = arm.bias_torque();
    // DART integrates the joint damping D implicitly: (M + dt D) qdd = tau - h - D qd, qd = 0.
    vpMatrix Md = M;
    for (unsigned j = 0; j < arm.dof(); ++j) Md[j][j] += params.time_step * m.viscous_friction[j];
    const vpColVector qdd = Md.inverseByLU() * (tau - h);
    arm.step();
    const vpColVector measured = arm.qdot() / params.time_step;  // from rest
    for (unsigned j = 0; j < arm.dof(); ++j)
      EXPECT_NEAR(measured[j], qdd[j], 1e-6 * (1.0 + std::abs(qdd[j])))
          << c.name << " joint " << j + 1;
  }
}

TEST(DynamicArm, GravityCompensationAloneHoldsTheToolWithinAMillimetreFor10s) {
  for (const Case& c : kCases) {
    DynamicArm arm(c.model());
    std::mt19937 rng(17);
    arm.set_state(random_q(arm.model().kinematics, rng, 0.3));
    const vpTranslationVector start = arm.fMe().getTranslationVector();
    const int steps = static_cast<int>(10.0 / arm.params().time_step);
    for (int k = 0; k < steps; ++k) {
      ASSERT_NE(arm.set_torque(arm.gravity_torque()), TorqueStatus::Rejected);
      ASSERT_EQ(arm.step(), StepStatus::Ok) << c.name;
    }
    EXPECT_NEAR(arm.time(), 10.0, 1e-9);
    const double drift = (arm.fMe().getTranslationVector() - start).frobeniusNorm();
    EXPECT_LT(drift, 1e-3) << c.name;
    // Without it the same arm falls by far more.
    arm.set_state(random_q(arm.model().kinematics, rng, 0.3));
    const vpTranslationVector before = arm.fMe().getTranslationVector();
    arm.set_torque(vpColVector(arm.dof(), 0.0));
    for (int k = 0; k < 500; ++k) arm.step();
    EXPECT_GT((arm.fMe().getTranslationVector() - before).frobeniusNorm(), 1e-2) << c.name;
  }
}

TEST(DynamicArm, TorquesAreClippedToTheLimitsAndReported) {
  DynamicArm arm(barrett_wam_dynamics());
  vpColVector tau(7, 0.0);
  tau[1] = 100.0;
  tau[6] = -9.0;  // limits 50 and 5 N m
  EXPECT_EQ(arm.set_torque(tau), TorqueStatus::Saturated);
  EXPECT_THAT(arm.saturated_joints(), ::testing::ElementsAre(1u, 6u));
  const vpColVector applied = arm.applied_torque();
  EXPECT_DOUBLE_EQ(applied[1], 50.0);
  EXPECT_DOUBLE_EQ(applied[6], -5.0);
  EXPECT_EQ(arm.set_torque(vpColVector(7, 1.0)), TorqueStatus::Applied);
  EXPECT_TRUE(arm.saturated_joints().empty());
}

TEST(DynamicArm, ANonFiniteTorqueIsRejectedAndTheArmHolds) {
  DynamicArm arm(barrett_wam_dynamics());
  std::mt19937 rng(19);
  arm.set_state(random_q(arm.model().kinematics, rng, 0.3));
  const vpTranslationVector start = arm.fMe().getTranslationVector();
  vpColVector tau(7, 0.0);
  tau[3] = std::nan("");
  EXPECT_EQ(arm.set_torque(tau), TorqueStatus::Rejected);
  EXPECT_LT(max_abs_diff(arm.applied_torque(), arm.gravity_torque()), 1e-12);
  for (int k = 0; k < 1000; ++k) arm.step();
  EXPECT_LT((arm.fMe().getTranslationVector() - start).frobeniusNorm(), 1e-3);
}

TEST(DynamicArm, AJointStoppedAtItsLimitIsReportedByName) {
  DynamicArm arm(barrett_wam_dynamics());
  vpColVector q = 0.5 * (arm.model().kinematics.q_min() + arm.model().kinematics.q_max());
  q[3] = arm.model().kinematics.q_max()[3] - 0.01;  // the elbow, near its upper stop
  arm.set_state(q);
  vpColVector tau = arm.gravity_torque();
  tau[3] += 5.0;  // pushes the elbow into its stop
  StepStatus last = StepStatus::Ok;
  for (int k = 0; k < 500 && last == StepStatus::Ok; ++k) {
    arm.set_torque(arm.gravity_torque() + (tau - arm.gravity_torque()));
    last = arm.step();
  }
  EXPECT_EQ(last, StepStatus::JointLimit);
  EXPECT_EQ(arm.joint_at_limit(), 3);
  for (int k = 0; k < 200; ++k) arm.step();
  EXPECT_LE(arm.q()[3], arm.model().kinematics.q_max()[3] + 1e-3);
}

TEST(DynamicArm, TheSameCallsGiveTheSameTrajectoryBitForBit) {
  auto run = [] {
    DynamicArm arm(kinova_jaco_dynamics());
    std::mt19937 rng(23);
    arm.set_state(random_q(arm.model().kinematics, rng, 0.3));
    for (int k = 0; k < 2000; ++k) {
      vpColVector tau = arm.gravity_torque();
      tau[0] += std::sin(0.01 * k);
      arm.set_torque(tau);
      arm.step();
    }
    return arm.q();
  };
  const vpColVector a = run(), b = run();
  EXPECT_EQ(std::memcmp(a.data, b.data, a.size() * sizeof(double)), 0);
}

TEST(DynamicArm, BadInputThrowsAnErrorNamingIt) {
  DynamicArm arm(barrett_wam_dynamics());
  EXPECT_THAT(error_of([&] { arm.set_torque(vpColVector(6, 0.0)); }),
              HasSubstr("torque has 6 entries for 7 joints"));
  DynamicsParams bad;
  bad.time_step = 0.0;
  EXPECT_THAT(error_of([&] { DynamicArm(barrett_wam_dynamics(), bad); }),
              HasSubstr("time_step must be finite and > 0 (got 0"));
  bad.time_step = -1e-3;
  EXPECT_THAT(error_of([&] { DynamicArm(barrett_wam_dynamics(), bad); }), HasSubstr("time_step"));
  vpColVector q(7, 0.0);
  q[3] = 3.5;
  EXPECT_THAT(error_of([&] { DynamicArm(barrett_wam_dynamics(), {}, q); }),
              HasSubstr("q of joint 4 is 3.5"));
  EXPECT_THAT(error_of([&] { arm.set_state(vpColVector(7, 0.0), vpColVector(7, std::nan(""))); }),
              HasSubstr("qdot of joint 1 is not finite"));

  ArmDynamicsModel m = barrett_wam_dynamics();
  m.links[2].mass = -1.0;
  EXPECT_THAT(error_of([&] { m.validate(); }), HasSubstr("barrett_wam link 3: mass"));
  m = barrett_wam_dynamics();
  m.links[4].inertia[0][0] = -1e-3;
  EXPECT_THAT(error_of([&] { m.validate(); }),
              HasSubstr("link 5: inertia is not positive definite"));
  m = barrett_wam_dynamics();
  m.links[0].inertia = vpMatrix(3, 3, 0.0);
  m.links[0].inertia[0][0] = 1.0;
  m.links[0].inertia[1][1] = 0.1;
  m.links[0].inertia[2][2] = 0.1;
  EXPECT_THAT(error_of([&] { m.validate(); }), HasSubstr("link 1: principal moments"));
  m = barrett_wam_dynamics();
  m.tau_max[5] = 0.0;
  EXPECT_THAT(error_of([&] { m.validate(); }), HasSubstr("joint 6: tau_max"));
  m = barrett_wam_dynamics();
  m.links.pop_back();
  EXPECT_THAT(error_of([&] { m.validate(); }), HasSubstr("links has 6 entries for 7 joints"));
}

TEST(ArmDynamicsModel, UniformCylinderHasTheTextbookMoments) {
  const LinkInertia l =
      uniform_cylinder(2.0, 0.05, vpTranslationVector(0, 0, 0), vpTranslationVector(0, 0.4, 0));
  EXPECT_NEAR(l.com[1], 0.2, 1e-15);
  EXPECT_NEAR(l.inertia[1][1], 0.5 * 2.0 * 0.05 * 0.05, 1e-15);                     // along
  EXPECT_NEAR(l.inertia[0][0], 2.0 * (3 * 0.05 * 0.05 + 0.4 * 0.4) / 12.0, 1e-15);  // across
  EXPECT_NEAR(l.inertia[2][2], l.inertia[0][0], 1e-15);
  EXPECT_NEAR(l.inertia[0][1], 0.0, 1e-15);
  const LinkInertia s =
      uniform_cylinder(1.0, 0.1, vpTranslationVector(0, 0, 0), vpTranslationVector(0, 0, 0.01));
  EXPECT_NEAR(s.inertia[2][2], 0.4 * 0.01, 1e-15);  // a solid sphere
  EXPECT_THAT(error_of([] { uniform_cylinder(0.0, 0.1, {}, {}); }), HasSubstr("mass and radius"));
}

TEST(ArmDynamicsModel, TheModelsStateTheirSourcesAndMasses) {
  EXPECT_NEAR(barrett_wam_dynamics().total_mass(), 19.46, 0.01);  // Barrett's links 1-7
  EXPECT_NEAR(viper850_dynamics().total_mass(), 22.0, 1e-12);
  EXPECT_THAT(barrett_wam_dynamics().source, HasSubstr("Barrett WAM Inertial Specifications"));
  EXPECT_THAT(kinova_jaco_dynamics().source, HasSubstr("j2n6s300"));
}

TEST(ArmDynamicsModel, EveryArmHoldsItselfAgainstGravityAnywhereInItsRange) {
  for (const Case& c : kCases) {
    DynamicArm arm(c.model());
    std::mt19937 rng(29);
    vpColVector worst(arm.dof(), 0.0);
    for (int trial = 0; trial < 2000; ++trial) {
      arm.set_state(random_q(arm.model().kinematics, rng));
      const vpColVector g = arm.gravity_torque();
      for (unsigned j = 0; j < arm.dof(); ++j) worst[j] = std::max(worst[j], std::abs(g[j]));
    }
    for (unsigned j = 0; j < arm.dof(); ++j)
      EXPECT_LT(worst[j], arm.model().tau_max[j]) << c.name << " joint " << j + 1;
  }
}

TEST(JointControl, TheWamsJointPdSettlesOnASetPointWithinATenthOfAMilliradian) {
  DynamicArm arm(barrett_wam_dynamics());
  const JointPdGains gains = barrett_wam_joint_gains();
  std::mt19937 rng(31);
  arm.set_state(random_q(arm.model().kinematics, rng, 0.5));
  const vpColVector q_d = random_q(arm.model().kinematics, rng, 0.5);
  // A move of up to 3.8 rad, saturated for its first 3.5 s: settled within 8 s.
  for (int k = 0; k < 8000; ++k) {
    arm.set_torque(joint_pd(arm, gains, q_d));
    arm.step();
  }
  // The gravity term is exact, so no steady-state error is left.
  EXPECT_LT((arm.q() - q_d).getMaxValue(), 1e-4);
  EXPECT_GT((arm.q() - q_d).getMinValue(), -1e-4);
  EXPECT_LT(arm.qdot().frobeniusNorm(), 1e-2);
}

TEST(JointControl, BadGainsAndSetPointsAreNamed) {
  DynamicArm arm(barrett_wam_dynamics());
  JointPdGains gains = barrett_wam_joint_gains();
  gains.kd[2] = -1.0;
  EXPECT_THAT(error_of([&] { joint_pd(arm, gains, arm.q()); }), HasSubstr("joint 3 has kp 600"));
  gains = barrett_wam_joint_gains();
  vpColVector q_d = arm.q();
  q_d[6] = std::nan("");
  EXPECT_THAT(error_of([&] { joint_pd(arm, gains, q_d); }),
              HasSubstr("set point of joint 7 is not finite"));
  EXPECT_THAT(error_of([&] { joint_pd(arm, gains, vpColVector(3, 0.0)); }), HasSubstr("q_d has 3"));
}

TEST(DynamicJointDrive, FollowsAVelocityCommandAndHoldsWhenItStops) {
  for (const Case& c : kCases) {
    DynamicJointDrive drive(c.model());
    const ArmDynamicsModel& m = drive.arm().model();
    const vpColVector q0 = 0.5 * (m.kinematics.q_min() + m.kinematics.q_max());
    drive.reset(q0);
    vpColVector cmd(drive.arm().dof(), 0.0);
    cmd[1] = 0.2;  // the shoulder, the most loaded joint
    JointDriveState s;
    for (int k = 0; k < 25; ++k) s = drive.follow(cmd, 0.04);  // 1 s at 25 Hz
    EXPECT_NEAR(drive.arm().time(), 1.0, 1e-9) << c.name;
    EXPECT_NEAR(s.qdot[1], 0.2, 1e-3) << c.name;
    EXPECT_NEAR(s.q[1] - q0[1], 0.2, 0.05) << c.name;  // a critically damped lag behind 0.2 t
    for (unsigned j = 0; j < drive.arm().dof(); ++j) {
      if (j == 1) continue;
      EXPECT_NEAR(s.q[j], q0[j], 1e-6) << c.name << " joint " << j + 1;
    }
    const double reached = s.q[1];
    for (int k = 0; k < 25; ++k) s = drive.follow(vpColVector(drive.arm().dof(), 0.0), 0.04);
    EXPECT_NEAR(s.qdot[1], 0.0, 1e-6) << c.name;
    EXPECT_NEAR(s.q[1], reached, 0.05) << c.name;
  }
}

TEST(DynamicJointDrive, APeriodOfAThirtiethOfASecondKeepsTheClock) {
  DynamicJointDrive drive(barrett_wam_dynamics());
  for (int k = 0; k < 300; ++k) drive.follow(vpColVector(7, 0.0), 1.0 / 30.0);
  EXPECT_NEAR(drive.arm().time(), 10.0, 0.5e-3);
}

TEST(DynamicJointDrive, BadParametersAreNamed) {
  InnerLoopParams p;
  p.bandwidth_hz = 200.0;
  EXPECT_THAT(error_of([&] { DynamicJointDrive(barrett_wam_dynamics(), p); }),
              HasSubstr("bandwidth_hz must be > 0 and below a tenth"));
  p = InnerLoopParams();
  p.damping_ratio = 0.0;
  EXPECT_THAT(error_of([&] { DynamicJointDrive(barrett_wam_dynamics(), p); }),
              HasSubstr("damping_ratio"));
  p = InnerLoopParams();
  p.max_lead = -1.0;
  EXPECT_THAT(error_of([&] { DynamicJointDrive(barrett_wam_dynamics(), p); }),
              HasSubstr("max_lead"));
  p = InnerLoopParams();
  p.min_stiffness = vpColVector(6, 10.0);
  EXPECT_THAT(error_of([&] { DynamicJointDrive(barrett_wam_dynamics(), p); }),
              HasSubstr("min_stiffness has 6 entries for 7 joints"));
  p.min_stiffness = vpColVector(7, 10.0);
  p.min_stiffness[3] = -1.0;
  EXPECT_THAT(error_of([&] { DynamicJointDrive(barrett_wam_dynamics(), p); }),
              HasSubstr("min_stiffness[3]"));
  DynamicJointDrive drive(barrett_wam_dynamics());
  EXPECT_THAT(error_of([&] { drive.follow(vpColVector(6, 0.0), 0.04); }),
              HasSubstr("the command has 6 entries for 7 joints"));
  EXPECT_THAT(error_of([&] { drive.follow(vpColVector(7, 0.0), 0.0); }),
              HasSubstr("the period must be finite and > 0"));
}

TEST(DynamicJointDrive, ASimulatedArmMovesThroughItsDrive) {
  SimulatedArm arm(std::make_shared<const DhKinematics>(barrett_wam()), vpHomogeneousMatrix(),
                   0.04);
  auto drive = std::make_shared<DynamicJointDrive>(barrett_wam_dynamics());
  arm.set_joint_drive(drive);
  vpColVector q0(7, 0.0);
  q0[1] = 0.5;
  q0[3] = 1.5;
  arm.setPosition(vpRobot::JOINT_STATE, q0);
  EXPECT_LT(max_abs_diff(drive->arm().q(), q0), 1e-12);  // setPosition resets the drive
  arm.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
  vpColVector v(7, 0.0);
  v[0] = 0.3;
  for (int k = 0; k < 10; ++k) arm.setVelocity(vpRobot::JOINT_STATE, v);
  EXPECT_LT(max_abs_diff(arm.q(), drive->arm().q()), 1e-15);
  EXPECT_NEAR(arm.qdot()[0], 0.3, 0.02);  // measured, after 0.4 s
  EXPECT_LT(max_abs_diff(arm.fMe(), drive->arm().fMe()), 1e-9);
}
