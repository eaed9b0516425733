// Articulated scene objects of the dynamic world (robots/dynamics): the drawer (prismatic,
// Coulomb + viscous friction, end stop), the jar lid (breakaway torque, loose after its
// thread), the turntable, each against its equation of motion; and a grasp by the gripper's
// fingers, held by its weld while the WAM swings at its velocity limit, released on opening.
#include <vistask/robots/dynamics/dynamic_arm.hpp>
#include <vistask/robots/dynamics/dynamic_joint_drive.hpp>
#include <vistask/robots/dynamics/dynamic_world.hpp>
#include <vistask/robots/dynamics/tool_model.hpp>

#include <cmath>
#include <functional>
#include <memory>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../support/error_of.hpp"

#include "gripper_rig.hpp"

#include <vistask/core/error.hpp>
#include <vistask/robots/arms/arm_models.hpp>
#include <vistask/robots/arms/simulated_arm.hpp>

using namespace vistask;
using namespace vistask::robots;
using ::testing::HasSubstr;

namespace {

using vistask::test::error_of;

using robots::test::run;

}  // namespace

TEST(Drawer, HoldsBelowItsCoulombFrictionAndFollowsItsEquationOfMotionAbove) {
  DynamicWorld world;
  DrawerParams p;  // 1.5 kg, 3 N, 5 N s/m, 0.25 m
  world.add_drawer("drawer", p);
  // 2.5 N pulls less than the 3 N that starts it.
  run(world, 0.5, [&] { world.apply_wrench("drawer", {2.5, 0, 0}, {0, 0, 0}); });
  EXPECT_LT(std::abs(world.joint_position("drawer")), 1e-6);
  // 4 N: m v' = F - F_c - b v from rest, v(t) = (F - F_c) / b (1 - exp(-b t / m)).
  run(world, 0.5, [&] { world.apply_wrench("drawer", {4.0, 0, 0}, {0, 0, 0}); });
  const double v = (4.0 - p.coulomb) / p.viscous * (1.0 - std::exp(-p.viscous * 0.5 / p.mass));
  std::printf("drawer after 0.5 s at 4 N: %.4f m/s (model %.4f)\n", world.joint_velocity("drawer"),
              v);
  EXPECT_NEAR(world.joint_velocity("drawer"), v, 0.02 * v);
  // Pulled on, it stops at its end stop.
  run(world, 3.0, [&] { world.apply_wrench("drawer", {4.0, 0, 0}, {0, 0, 0}); });
  EXPECT_NEAR(world.joint_position("drawer"), p.travel, 1e-3);
  EXPECT_LT(std::abs(world.joint_velocity("drawer")), 1e-3);
  // The drawer's body moved along x_d with the joint.
  EXPECT_NEAR(world.object_pose("drawer")[0][3], p.travel, 1e-3);
}

TEST(JarLid, TurnsOnlyPastItsBreakawayTorqueAndComesLooseAfterItsThread) {
  DynamicWorld world;
  JarLidParams p;  // 1.2 N m, loose after 3 pi
  world.add_jar_lid("lid", p);
  run(world, 1.0, [&] { world.apply_wrench("lid", {0, 0, 0}, {0, 0, 0.9 * p.breakaway_torque}); });
  EXPECT_LT(std::abs(world.joint_position("lid")), 1e-6);
  EXPECT_FALSE(world.loose("lid"));
  run(world, 0.2, [&] { world.apply_wrench("lid", {0, 0, 0}, {0, 0, 1.5 * p.breakaway_torque}); });
  const double turned = world.joint_position("lid");
  EXPECT_GT(turned, 0.1);
  std::printf("lid: still at 0.9 x the breakaway torque, %.2f rad in 0.2 s at 1.5 x\n", turned);
  while (!world.loose("lid") && world.time() < 20.0)
    run(world, 0.01, [&] {
      world.apply_wrench("lid", {0, 0, 0}, {0, 0, 1.5 * p.breakaway_torque});
    });
  EXPECT_TRUE(world.loose("lid"));
  EXPECT_GE(world.joint_position("lid"), p.loose_angle);
  // Loose, its friction is gone: left alone it spins down by the thread's viscous
  // friction only, omega(t) = omega_0 exp(-b t / I), I the box's moment about z.
  const double w0 = world.joint_velocity("lid");
  run(world, 0.1, [] {});
  const double I = p.mass * (p.size[0] * p.size[0] + p.size[1] * p.size[1]) / 12.0;
  const double expected = w0 * std::exp(-p.viscous * 0.1 / I);
  EXPECT_NEAR(world.joint_velocity("lid"), expected, 0.02 * w0);
}

TEST(Turntable, SpinsUpToItsViscousSteadyState) {
  DynamicWorld world;
  TurntableParams p;  // 0.02 N m, 0.05 N m s/rad
  world.add_turntable("table", p);
  run(world, 3.0, [&] { world.apply_wrench("table", {0, 0, 0}, {0, 0, 0.2}); });
  // Steady state: tau = tau_c + b omega.
  const double omega = (0.2 - p.coulomb) / p.viscous;
  EXPECT_NEAR(world.joint_velocity("table"), omega, 0.01 * omega);
}

TEST(SceneObjects, BadParametersAndNamesAreNamed) {
  DynamicWorld world;
  DrawerParams d;
  d.travel = 0;
  EXPECT_THAT(error_of([&] { world.add_drawer("d", d); }), HasSubstr("travel = 0"));
  d = {};
  d.coulomb = -1;
  EXPECT_THAT(error_of([&] { world.add_drawer("d", d); }), HasSubstr("coulomb"));
  JarLidParams l;
  l.size[1] = 0;
  EXPECT_THAT(error_of([&] { world.add_jar_lid("l", l); }), HasSubstr("size"));
  TurntableParams t;
  t.mass = NAN;
  EXPECT_THAT(error_of([&] { world.add_turntable("t", t); }), HasSubstr("mass"));
  world.add_plane("floor", {}, 1, 1);
  EXPECT_THAT(error_of([&] { world.add_drawer("floor", {}); }), HasSubstr("already"));
  EXPECT_THAT(error_of([&] { world.joint_position("nothing"); }), HasSubstr("'nothing'"));
  DynamicArm arm(world, barrett_wam_dynamics());
  EXPECT_THAT(error_of([&] { world.step(); }), HasSubstr("step the arm"));
}

namespace {

// The WAM and its gripper over a table, a 0.3 kg box of 5 x 5 x 6 cm between the open
// fingers (gripper_rig.hpp).
struct GraspRig : robots::test::GripperRig {
  GraspRig() { add_table_and_box(); }
};

}  // namespace

TEST(Grasp, HoldsAThreeHundredGramBoxAtTheVelocityLimitAndReleasesItOnOpening) {
  GraspRig rig;
  EXPECT_NEAR(rig.arm.gripper_opening(), 0.09, 1e-9);
  rig.hold(0.3);  // the box settles on the table
  EXPECT_EQ(rig.arm.grasped(), "");
  rig.arm.set_gripper_opening(0.0);
  rig.hold(0.5);
  const auto [f1, f2] = rig.arm.finger_forces();
  std::printf("grasp: opening %.4f m, finger forces %.2f N and %.2f N, holding '%s'\n",
              rig.arm.gripper_opening(), f1, f2, rig.arm.grasped().c_str());
  ASSERT_EQ(rig.arm.grasped(), "box");
  // Stopped by the box's 5 cm (a little wider: the box turned a little on the table).
  EXPECT_NEAR(rig.arm.gripper_opening(), 0.05, 4e-3);
  EXPECT_GE(std::min(f1, f2), two_finger_gripper().gripper->grip_force);
  // Lift, then swing the first joint at its velocity limit for a second, and back.
  const vpHomogeneousMatrix eMo = rig.arm.fMe().inverse() * rig.world.object_pose("box");
  vpColVector qdot(7, 0.0);
  qdot[1] = -0.3;
  rig.hold(0.5, qdot);
  qdot = 0.0;
  qdot[0] = barrett_wam().qdot_max()[0];
  rig.hold(1.0, qdot);
  qdot[0] = -qdot[0];
  rig.hold(1.0, qdot);
  rig.hold(0.3);
  const vpHomogeneousMatrix drift =
      eMo.inverse() * rig.arm.fMe().inverse() * rig.world.object_pose("box");
  std::printf("after the swing at %.2f rad/s: the box moved %.3f mm in the hand\n",
              barrett_wam().qdot_max()[0], 1e3 * drift.getTranslationVector().frobeniusNorm());
  EXPECT_EQ(rig.arm.grasped(), "box");
  EXPECT_LT(drift.getTranslationVector().frobeniusNorm(), 2e-3);
  // The sensor carries the box's weight (and the fingers'): about 0.3 kg g more than the
  // empty tool's zero, downwards in f.
  const vpRotationMatrix fRe = rig.arm.fMe().getRotationMatrix();
  const vpColVector w = rig.arm.sensor_wrench_e();
  const vpTranslationVector f_f = fRe * vpTranslationVector(w[0], w[1], w[2]);
  std::printf("sensor in f while holding: (%.2f, %.2f, %.2f) N\n", f_f[0], f_f[1], f_f[2]);
  EXPECT_NEAR(f_f[2], -0.3 * 9.81, 0.3);
  // Open: the weld lets go and the box falls out of the hand.
  const double z_held = rig.world.object_pose("box")[2][3];
  rig.arm.set_gripper_opening(0.09);
  EXPECT_EQ(rig.arm.grasped(), "");
  rig.hold(0.5);
  EXPECT_LT(rig.world.object_pose("box")[2][3], z_held - 0.02);
}

TEST(Grasp, BadGripperCommandsAreNamed) {
  DynamicArm arm(barrett_wam_dynamics());
  EXPECT_THAT(error_of([&] { arm.set_gripper_opening(0.01); }), HasSubstr("no gripper"));
  arm.attach_tool(two_finger_gripper());
  EXPECT_THAT(error_of([&] { arm.set_gripper_opening(0.2); }), HasSubstr("outside [0"));
  EXPECT_THAT(error_of([&] { arm.set_gripper_opening(NAN); }), HasSubstr("opening"));
  ToolModel t = two_finger_gripper();
  t.gripper->grip_force = 50;
  EXPECT_THAT(error_of([&] { t.validate(); }), HasSubstr("grip_force"));
  DynamicWorld world;
  world.add_box("box", 0.3, {0.05, 0.05, 0.06}, {});
  EXPECT_THAT(error_of([&] { world.joint_position("box"); }), HasSubstr("free body"));
}
