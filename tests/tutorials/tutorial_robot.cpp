// The code of docs/tutorial_robot.md: your own robot through ViSP's vpRobot. The servo
// loop needs a vpRobot that takes joint velocities and reads joint positions; stating its
// joint limits through tasks::JointLimitsProvider lets the loop respect them without being
// told. Here the "hardware" is a two-link planar arm integrated in memory, so that the test
// runs anywhere; the comments say where a driver's calls go. The tutorial quotes the parts
// between the "// [name]" markers (tests/tutorials/check_snippets.cmake keeps them equal).
#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpMeterPixelConversion.h>
#include <visp3/core/vpRxyzVector.h>
#include <visp3/core/vpVelocityTwistMatrix.h>
#include <visp3/robot/vpRobot.h>
#include <visp3/robot/vpRobotException.h>

#include <vistask/core/error.hpp>
#include <vistask/tasks/joint_limits.hpp>
#include <vistask/tasks/primitives.hpp>
#include <vistask/vs/servo_loop.hpp>

using namespace vistask;

namespace {

// [robot]
// A two-link planar arm (links l1, l2 [m]) in the plane z_w = 0, joint velocity control.
class MyArm final : public vpRobot, public tasks::JointLimitsProvider {
 public:
  MyArm(double l1, double l2, double dt) : l1_(l1), l2_(l2), dt_(dt) { nDof = 2; }

  // The limits the loop adopts (it refuses to run a joint-velocity robot without any).
  tasks::JointLimits joint_limits() const override {
    tasks::JointLimits lim;
    lim.q_min = lim.q_max = lim.qdot_max = vpColVector(2);
    lim.q_min[0] = -M_PI / 2, lim.q_max[0] = M_PI / 2;
    lim.q_min[1] = 0.1, lim.q_max[1] = 2.8;  // the elbow bends one way
    lim.qdot_max[0] = lim.qdot_max[1] = 1.0;
    return lim;
  }

  void init() override {}

  // The loop calls these two once per step, in JOINT_STATE.
  void getPosition(const vpRobot::vpControlFrameType frame, vpColVector& q) override {
    if (frame != vpRobot::JOINT_STATE)
      throw vpRobotException(vpRobotException::wrongStateError, "MyArm: joint readout only");
    q = q_;  // a driver reads its encoders here
  }
  void setVelocity(const vpRobot::vpControlFrameType frame, const vpColVector& qdot) override {
    if (frame != vpRobot::JOINT_STATE || qdot.size() != 2)
      throw vpRobotException(vpRobotException::wrongStateError, "MyArm: joint velocities only");
    // A driver sends qdot and returns; the simulated arm moves for one step of dt.
    q_ += dt_ * qdot;
  }

  void setPosition(const vpRobot::vpControlFrameType, const vpColVector& q) override { q_ = q; }
  void getDisplacement(const vpRobot::vpControlFrameType, vpColVector& dq) override {
    dq = vpColVector(2, 0.0);
  }
  // The arm's Jacobian, for calibrated laws (uncalibrated servoing does not call it): the
  // twist of the tip in the base frame per joint rate.
  void get_fJe(vpMatrix& J) override {
    J.resize(6, 2);
    const double s1 = std::sin(q_[0]), c1 = std::cos(q_[0]);
    const double s12 = std::sin(q_[0] + q_[1]), c12 = std::cos(q_[0] + q_[1]);
    J[0][0] = -l1_ * s1 - l2_ * s12, J[0][1] = -l2_ * s12;
    J[1][0] = l1_ * c1 + l2_ * c12, J[1][1] = l2_ * c12;
    J[5][0] = J[5][1] = 1.0;
  }
  void get_eJe(vpMatrix& J) override {
    vpMatrix J_f;
    get_fJe(J_f);
    // e is turned by q1 + q2 about z_f: the same twist expressed in e.
    const vpRotationMatrix eRf = vpRotationMatrix(vpRxyzVector(0.0, 0.0, q_[0] + q_[1])).t();
    J = vpVelocityTwistMatrix(vpTranslationVector(), eRf) * J_f;
  }

  // The tip in the world frame.
  vpTranslationVector tip_w() const {
    return {l1_ * std::cos(q_[0]) + l2_ * std::cos(q_[0] + q_[1]),
            l1_ * std::sin(q_[0]) + l2_ * std::sin(q_[0] + q_[1]), 0.0};
  }

 private:
  double l1_, l2_, dt_;
  vpColVector q_{2, 0.0};
};
// [robot]

}  // namespace

// [servo]
// A camera 1 m above the arm's plane, looking down; the tip's pixel goes to a target pixel.
// Nothing is calibrated: the loop explores one joint at a time, then updates its Jacobian
// estimate by Broyden's rule.
TEST(TutorialRobot, YourOwnArmThroughVpRobot) {
  const double dt = 0.04;
  MyArm arm(0.4, 0.3, dt);
  vpColVector q0(2);
  q0[0] = 0.2, q0[1] = 1.2;
  arm.setPosition(vpRobot::JOINT_STATE, q0);

  const vpCameraParameters cam(600.0, 600.0, 320.0, 240.0);
  const vpHomogeneousMatrix wMc(0.4, 0.2, 1.0, M_PI, 0.0, 0.0);  // z_c points down
  auto pixel_of = [&](const vpTranslationVector& p_w) {
    const vpTranslationVector p_c = wMc.inverse() * p_w;
    vpImagePoint ip;
    vpMeterPixelConversion::convertPoint(cam, p_c[0] / p_c[2], p_c[1] / p_c[2], ip);
    return ip;
  };
  const vpTranslationVector goal_w(0.3, 0.45, 0.0);

  auto observe = [&](tasks::Views& views) {
    views = tasks::Views(1);
    views[0].set("tip", pixel_of(arm.tip_w()));  // a tracker's output on a real camera
    return true;
  };
  const tasks::Task task = tasks::point_to_target("tip", tasks::Target::fixed(pixel_of(goal_w)));

  vs::ServoParams params;  // joint limits come from MyArm::joint_limits()
  params.dt = dt;
  params.law.lambda = 1.0;  // q_dot = -lambda J^+ e [1/s]
  vs::ServoLoop loop(arm, observe, params);
  const vs::StageResult r = loop.run({"reach", task, /*tolerance_px=*/0.2, 500});
  std::printf("%s after %zu iterations, rms(e) = %.3f px, tip %.2f mm from the goal\n",
              vs::to_string(r.status).c_str(), r.iterations, r.rms_px,
              1e3 * (arm.tip_w() - goal_w).frobeniusNorm());
  // [servo]
  ASSERT_EQ(r.status, vs::ServoStatus::Converged) << r.reason;
  // rms 0.2 px over the two rows is at most 0.28 px, 0.47 mm at 1 m with a 600 px focal
  // length.
  EXPECT_LT((arm.tip_w() - goal_w).frobeniusNorm(), 0.5e-3);
  vpColVector q;
  arm.getPosition(vpRobot::JOINT_STATE, q);
  EXPECT_GT(q[1], 0.1);
  EXPECT_LT(q[1], 2.8);
}

// Without limits from the robot or the parameters, the loop refuses a joint-velocity robot,
// and says how to fix it.
TEST(TutorialRobot, ARobotWithoutLimitsIsRefused) {
  class NoLimits final : public vpRobot {
   public:
    NoLimits() { nDof = 2; }
    void init() override {}
    void getPosition(const vpRobot::vpControlFrameType, vpColVector& q) override {
      q = vpColVector(2, 0.0);
    }
    void setVelocity(const vpRobot::vpControlFrameType, const vpColVector&) override {}
    void setPosition(const vpRobot::vpControlFrameType, const vpColVector&) override {}
    void getDisplacement(const vpRobot::vpControlFrameType, vpColVector& dq) override {
      dq = vpColVector(2, 0.0);
    }
    void get_fJe(vpMatrix& J) override { J.resize(6, 2); }
    void get_eJe(vpMatrix& J) override { J.resize(6, 2); }
  } robot;
  vs::ServoParams params;
  params.dt = 0.04;
  try {
    vs::ServoLoop loop(
        robot, [](tasks::Views&) { return true; }, params);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("JointLimitsProvider"), std::string::npos) << e.what();
  }
}
