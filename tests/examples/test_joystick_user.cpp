// The simulated joystick user of the display inputs study (examples/common/joystick_user.hpp),
// on the WAM of the display world at its home pose.

#include <cmath>
#include <limits>
#include <memory>

#include <gtest/gtest.h>

#include <visp3/core/vpThetaUVector.h>

#include <vistask/core/error.hpp>
#include <vistask/robots/arms/arm_models.hpp>
#include <vistask/robots/scenes/pointing_scene.hpp>

#include "common/joystick_user.hpp"

namespace vistask::examples {
namespace {

struct Rig {
  robots::PointingScene scene{robots::make_pointing_scene({})};
  robots::SimulatedArm arm{scene.arm, vpHomogeneousMatrix(), 0.04};
  Rig() { arm.setPosition(vpRobot::JOINT_STATE, scene.q_home); }
  vpHomogeneousMatrix wMp() const {
    vpHomogeneousMatrix eMp;
    eMp.insert(scene.grasp_point_e);
    return arm.wMe() * eMp;
  }
};

vpHomogeneousMatrix translated(const vpHomogeneousMatrix& M, const vpTranslationVector& d) {
  vpHomogeneousMatrix out = M;
  out.insert(M.getTranslationVector() + d);
  return out;
}

TEST(JoystickUser, PureTranslationFromRestTakesThreeInputsAndNoSwitch) {
  Rig r;
  const vpHomogeneousMatrix start = r.wMp();
  JoystickUser user(r.arm, r.scene.grasp_point_e);
  const vpHomogeneousMatrix target = translated(start, {0.10, -0.08, 0.06});
  const JoystickRun run = user.drive_to(target);
  ASSERT_TRUE(run.reached) << run.status;
  EXPECT_EQ(run.status, "reached");
  EXPECT_EQ(run.mode_switches, 0u);
  EXPECT_EQ(run.inputs, 3u);
  EXPECT_EQ(user.mode(), JoystickMode::Translation);
  // The arm is there: p within tolerance, the orientation kept.
  vpTranslationVector ep, er;
  pose_error(target, r.wMp(), ep, er);
  EXPECT_LT(ep.frobeniusNorm(), user.stick().params().tolerance_m);
  EXPECT_LT(er.frobeniusNorm(), user.stick().params().tolerance_rad);
  // Robot time: each axis at 0.2 m/s at most, so at least the longest axis's travel / speed
  // and the three axes' travel / speed plus a step each at most.
  EXPECT_GE(run.robot_time_s, (0.10 + 0.08 + 0.06) / 0.20 - 1e-9);
  EXPECT_LE(run.robot_time_s, (0.10 + 0.08 + 0.06) / 0.20 + 3 * 0.04 + 1e-9);
  // The user's time: one reaction per input, no button press.
  EXPECT_NEAR(run.user_time_s, 3 * user.stick().params().reaction_s, 1e-12);
}

TEST(JoystickUser, OneAxisTakesOneInput) {
  Rig r;
  JoystickUser user(r.arm, r.scene.grasp_point_e);
  const JoystickRun run = user.drive_to(translated(r.wMp(), {0.0, 0.0, 0.05}));
  ASSERT_TRUE(run.reached) << run.status;
  EXPECT_EQ(run.inputs, 1u);
  EXPECT_EQ(run.mode_switches, 0u);
}

TEST(JoystickUser, TranslationThenRotationSwitchesOnce) {
  Rig r;
  JoystickUser user(r.arm, r.scene.grasp_point_e);
  // 8 cm along x_w and 30 deg about z_w through p: translation first (the starting mode),
  // then one switch to the wrist, one axis there.
  vpHomogeneousMatrix target = translated(r.wMp(), {0.08, 0.0, 0.0});
  const vpRotationMatrix Rz(vpThetaUVector(0.0, 0.0, 30.0 * M_PI / 180.0));
  target.insert(Rz * target.getRotationMatrix());
  const JoystickRun run = user.drive_to(target);
  ASSERT_TRUE(run.reached) << run.status;
  EXPECT_EQ(run.mode_switches, 1u);
  EXPECT_EQ(user.mode(), JoystickMode::Wrist);
  EXPECT_GE(run.inputs, 2u);
  EXPECT_NEAR(run.user_time_s,
              run.inputs * user.stick().params().reaction_s + user.stick().params().reaction_s +
                  user.stick().params().button_s,
              1e-12);
  // The rotation went about p: the point stayed within tolerance of its target.
  vpTranslationVector ep, er;
  pose_error(target, r.wMp(), ep, er);
  EXPECT_LT(ep.frobeniusNorm(), 0.01);
  EXPECT_LT(er.frobeniusNorm(), 5.0 * M_PI / 180.0);
}

TEST(JoystickUser, FingersAreAModeOfTheirOwn) {
  Rig r;
  JoystickUser user(r.arm, r.scene.grasp_point_e);
  const JoystickRun close = user.finger_action();
  EXPECT_EQ(close.mode_switches, 1u);
  EXPECT_EQ(close.inputs, 1u);
  EXPECT_EQ(user.mode(), JoystickMode::Fingers);
  // Back to translation for the next move: one more switch.
  const JoystickRun move = user.drive_to(translated(r.wMp(), {0.0, 0.05, 0.0}));
  ASSERT_TRUE(move.reached) << move.status;
  EXPECT_EQ(move.mode_switches, 1u);
  EXPECT_EQ(user.total().mode_switches, 2u);
  EXPECT_EQ(user.total().inputs, 2u);
}

TEST(JoystickUser, AlreadyThereTakesNothing) {
  Rig r;
  JoystickUser user(r.arm, r.scene.grasp_point_e);
  const JoystickRun run = user.drive_to(r.wMp());
  EXPECT_TRUE(run.reached);
  EXPECT_EQ(run.inputs, 0u);
  EXPECT_EQ(run.mode_switches, 0u);
  EXPECT_EQ(run.task_time_s(), 0.0);
}

TEST(JoystickArm, NanDeflectionIsRefusedAndTheArmStaysStill) {
  Rig r;
  JoystickArm stick(r.arm, r.scene.grasp_point_e);
  const vpColVector q0 = r.arm.q();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(stick.deflect(0, nan), JoystickStatus::BadInput);
  EXPECT_EQ(stick.deflect(1, std::numeric_limits<double>::infinity()), JoystickStatus::BadInput);
  EXPECT_EQ(stick.deflect(2, 1.5), JoystickStatus::BadInput);
  EXPECT_EQ(stick.deflect(3, 0.5), JoystickStatus::BadInput);  // translation has 3 axes
  for (unsigned i = 0; i < q0.size(); ++i) {
    EXPECT_EQ(r.arm.q()[i], q0[i]) << "joint " << i;
    EXPECT_EQ(r.arm.qdot()[i], 0.0) << "joint " << i;
  }
  // A good deflection after them moves p along x_w at the stated speed.
  const vpTranslationVector p0 = stick.wMp().getTranslationVector();
  EXPECT_EQ(stick.deflect(0, 1.0), JoystickStatus::Moved);
  const vpTranslationVector d = stick.wMp().getTranslationVector() - p0;
  EXPECT_NEAR(d[0], 0.20 * 0.04, 1e-4);
  EXPECT_NEAR(d[1], 0.0, 1e-4);
  EXPECT_NEAR(d[2], 0.0, 1e-4);
}

TEST(JoystickUser, NonFiniteTargetEndsAtOnce) {
  Rig r;
  JoystickUser user(r.arm, r.scene.grasp_point_e);
  vpHomogeneousMatrix target = r.wMp();
  target[0][3] = std::numeric_limits<double>::quiet_NaN();
  const JoystickRun run = user.drive_to(target);
  EXPECT_FALSE(run.reached);
  EXPECT_EQ(run.status, "bad target");
  EXPECT_EQ(run.inputs, 0u);
}

TEST(JoystickUserParams, BadValuesAreNamed) {
  JoystickUserParams p;
  p.linear_speed = std::numeric_limits<double>::quiet_NaN();
  try {
    p.validate();
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("linear_speed"), std::string::npos) << e.what();
  }
  p = {};
  p.reaction_s = -0.1;
  EXPECT_THROW(p.validate(), Error);
  Rig r;
  p = {};
  p.tolerance_m = 0.0;
  try {
    JoystickUser user(r.arm, r.scene.grasp_point_e, p);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("tolerance_m"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vistask::examples
