// The compliant pull of thesis §5.2.2.4 on the dynamic WAM: the gripper grasps the
// drawer's handle (the grasp weld), and the servo loop in its admittance mode pulls with a
// set force along the drawer's axis while a Cartesian term keeps the gripper pointing down.
// The drawer slides at the speed its friction leaves, the wrist sensor reads that friction,
// and the pull ends against the end stop.

#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>

#include <gtest/gtest.h>

#include <vistask/robots/arms/arm_models.hpp>
#include <vistask/robots/arms/dh_kinematics.hpp>
#include <vistask/robots/arms/simulated_arm.hpp>
#include <vistask/robots/dynamics/arm_models.hpp>
#include <vistask/robots/dynamics/dynamic_joint_drive.hpp>
#include <vistask/robots/dynamics/tool_model.hpp>
#include <vistask/tasks/cartesian.hpp>
#include <vistask/vs/servo_loop.hpp>

using namespace vistask;

namespace {

// The WAM with the two-finger gripper pointing down behind its joint-velocity drive, and a
// drawer whose handle lies between the open fingers. The fingers close along x_e; the
// drawer opens along x_e's horizontal direction, towards the robot's base, so the fingers
// pinch the handle bar front and back.
struct DrawerRig {
  std::shared_ptr<robots::DynamicJointDrive> drive =
      std::make_shared<robots::DynamicJointDrive>(robots::barrett_wam_dynamics());
  robots::SimulatedArm robot{std::make_shared<const robots::DhKinematics>(robots::barrett_wam()),
                             vpHomogeneousMatrix(), 0.04};
  robots::DynamicWorld world = drive->arm().world();
  robots::DynamicArm& arm = drive->arm();
  robots::DrawerParams drawer;

  DrawerRig() {
    arm.attach_tool(robots::two_finger_gripper());
    robot.set_joint_drive(drive);
    vpColVector q0(7, 0.0);
    q0[1] = 0.5, q0[3] = 1.8, q0[5] = 0.8;
    robot.setPosition(vpRobot::JOINT_STATE, q0);
    robot.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
    // The commanded frame is the tool point, between the fingers.
    robot.set_eMc(arm.tool().eMt);

    const vpHomogeneousMatrix fMt = arm.fMt();
    const vpTranslationVector t = fMt.getTranslationVector();
    vpColVector x(3);
    for (unsigned i = 0; i < 2; ++i) x[i] = fMt[i][0];
    x.normalize();
    // Towards the base.
    if (x[0] * t[0] + x[1] * t[1] > 0.0) x = -x;
    // The handle stands 6 cm off the drawer's face, clear of the palm's 6.5 cm half-length.
    drawer.handle_gap = 0.06;
    const double to_handle = 0.5 * drawer.size[0] + drawer.handle_gap + 0.5 * drawer.handle_size[0];
    vpRotationMatrix fRd;
    const vpColVector z{0.0, 0.0, 1.0};
    const vpColVector y = vpColVector::crossProd(z, x);
    for (unsigned i = 0; i < 3; ++i) fRd[i][0] = x[i], fRd[i][1] = y[i], fRd[i][2] = z[i];
    const vpTranslationVector centre(t[0] - to_handle * x[0], t[1] - to_handle * x[1], t[2]);
    drawer.fMd = vpHomogeneousMatrix(centre, fRd);
    world.add_drawer("drawer", drawer);
  }

  // Servo periods of 40 ms at rest.
  void hold(double seconds) {
    for (int k = 0; k < static_cast<int>(std::lround(seconds / 0.04)); ++k)
      robot.setVelocity(vpRobot::JOINT_STATE, vpColVector(7, 0.0));
  }

  // The drawer's axis in the tool frame c.
  vpColVector axis_c() const {
    const vpRotationMatrix cRf = arm.fMt().getRotationMatrix().inverse();
    const vpRotationMatrix fRd = drawer.fMd.getRotationMatrix();
    const vpTranslationVector a = cRf * vpTranslationVector(fRd[0][0], fRd[1][0], fRd[2][0]);
    return vpColVector{a[0], a[1], a[2]};
  }
};

}  // namespace

TEST(DrawerPull, TheAdmittanceOpensTheDrawerToItsEndStopAndTheSensorReadsItsFriction) {
  DrawerRig rig;
  rig.hold(0.2);
  rig.arm.set_gripper_opening(0.0);
  rig.hold(0.4);
  ASSERT_EQ(rig.arm.grasped(), "drawer");
  EXPECT_LT(std::abs(rig.world.joint_position("drawer")), 1e-3);

  // The pull: 20 N along the drawer's axis, applied through the admittance, and the
  // gripper kept at the orientation it grasped with by an exact Cartesian term.
  const double pull = 20.0;
  vs::ServoParams p;
  p.mode = vs::CommandMode::Admittance;
  p.source = vs::JacobianSource::Model;
  p.model.frames = [](const std::string& frame, vpMatrix& J) {
    if (frame != "c") return false;
    J.eye(6);
    return true;
  };
  p.stall_steps = 0;
  // Never run (the model gives the Jacobian), but checked against the arm's twist limit,
  // vpRobot's default 0.2 m/s.
  p.exploration.step = 0.005;
  p.wrench = rig.arm.wrench_sensor(rig.arm.tool().eMt);
  // The grasp blocks every axis but the pull's (x_c, along the drawer's axis), and the end
  // stop blocks that one at last. Against a constraint that stiff the default D = 40 N s/m
  // rings: the loop gain is about K dt / D, K the arm's stiffness through its joint loop
  // (measured: a period-2 oscillation of ±40 N). The pull's axis gets D = 200 N s/m, the
  // blocked ones 2000 N s/m (200 N m s/rad about the axes), each with a mass that keeps the
  // step stable (dt D / M = 0.8).
  for (unsigned i = 0; i < 6; ++i) {
    p.admittance.damping[i] = i == 0 ? 200.0 : i < 3 ? 2000.0 : 200.0;
    p.admittance.mass[i] = p.admittance.damping[i] * p.dt / 0.8;
  }
  const vpHomogeneousMatrix fMt = rig.arm.fMt();
  const vpColVector z_f{fMt[0][2], fMt[1][2], fMt[2][2]};
  auto observe = [&rig](tasks::Views& views) {
    views = tasks::Views();
    views.set_pose("fMc", rig.arm.fMt());
    return true;
  };
  vs::ServoLoop loop(rig.robot, observe, p);
  vs::Stage stage("pull", tasks::axis_alignment("fMc", "c", {0.0, 0.0, 1.0}, z_f), 0.5, 200);
  stage.tolerance_rad = 0.01;
  stage.hold = true;  // the orientation held while the pull goes on
  stage.max_time = 8.0;
  const vpColVector a = rig.axis_c();
  vpColVector w_d(6, 0.0);
  for (unsigned i = 0; i < 3; ++i) w_d[i] = pull * a[i];
  stage.settings.applied_wrench = w_d;
  // The force along the axis that the world holds the tool back with: the friction while
  // the drawer slides, most of the pull once the stop blocks it. What ends the pull, as on
  // a real arm, is the sensor: held back by 80% of the pull.
  const auto held_back = [&rig, a] {
    const vpColVector w = rig.arm.sensor_wrench_e();  // e's axes are t's (eMt translates)
    return -(w[0] * a[0] + w[1] * a[1] + w[2] * a[2]);
  };
  stage.guards.push_back(
      {"blocked", [&](const vs::StepSummary&) { return held_back() > 0.8 * pull; }});

  // The sensor along the axis while the drawer slides, against the model's friction at the
  // drawer's own speed: F_c + b v (the drawer's inertia adds m a, small once steady).
  struct Watch final : vs::Observer {
    DrawerRig* rig{nullptr};
    std::function<double()> held_back;
    double worst_rel{0.0}, mean_read{0.0}, mean_model{0.0};
    int samples{0};
    void on_step(const vs::StepSummary& s) override {
      const double x = rig->world.joint_position("drawer");
      if (s.stage_time < 1.0 || x > 0.8 * rig->drawer.travel) return;
      const double read = held_back();
      const double model =
          rig->drawer.coulomb + rig->drawer.viscous * rig->world.joint_velocity("drawer");
      worst_rel = std::max(worst_rel, std::abs(read - model) / model);
      mean_read += read, mean_model += model, ++samples;
    }
  };
  auto watch = std::make_shared<Watch>();
  watch->rig = &rig;
  watch->held_back = held_back;
  loop.add_observer(watch);

  const vs::StageResult r = loop.run(stage);
  EXPECT_EQ(r.exit, vs::StageExit::Guard) << r.reason;
  EXPECT_EQ(r.exit_name, "blocked");
  EXPECT_EQ(rig.arm.grasped(), "drawer");
  ASSERT_GT(watch->samples, 10);
  watch->mean_read /= watch->samples;
  watch->mean_model /= watch->samples;
  const double opening = rig.world.joint_position("drawer");
  std::printf(
      "drawer pull at %.0f N: open %.4f m of %.3f, sliding: sensor %.3f N against the model's "
      "%.3f N (worst %.1f%% over %d steps); blocked after %.2f s\n",
      pull, opening, rig.drawer.travel, watch->mean_read, watch->mean_model,
      100.0 * watch->worst_rel, watch->samples, p.dt * static_cast<double>(r.iterations));
  EXPECT_NEAR(watch->mean_read, watch->mean_model, 0.1 * watch->mean_model);
  EXPECT_LT(watch->worst_rel, 0.1);
  // At its end stop, and still there while the pull goes on for another second.
  EXPECT_NEAR(opening, rig.drawer.travel, 2e-3);
  stage.guards.clear();
  stage.max_time = 1.0;
  EXPECT_EQ(loop.run(stage).status, vs::ServoStatus::TimeLimit);
  EXPECT_NEAR(rig.world.joint_position("drawer"), rig.drawer.travel, 2e-3);
  EXPECT_LT(std::abs(rig.world.joint_velocity("drawer")), 2e-3);
  std::printf("a second later: open %.4f m at %.4f m/s, held back by %.2f N of the %.0f N pull\n",
              rig.world.joint_position("drawer"), rig.world.joint_velocity("drawer"), held_back(),
              pull);
  EXPECT_GT(held_back(), 0.8 * pull);
  EXPECT_EQ(rig.arm.grasped(), "drawer");
}
