// The compliant tasks of thesis §5.2.2.4 on the dynamic WAM, as stages of the servo loop's
// admittance mode: the gripper grasps the drawer's handle or the jar's lid (the grasp
// weld), and a hold stage pulls with a set force along the drawer's axis, or turns with a
// set torque about the lid's, while an exact Cartesian term keeps the gripper's axis where
// it grasped. The wrist sensor reads what the object's friction holds back.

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

// The WAM with the two-finger gripper pointing down behind its joint-velocity drive, the
// tool point (between the fingers) the commanded frame c. The fingers close along x_e.
struct GripperRig {
  std::shared_ptr<robots::DynamicJointDrive> drive;
  robots::SimulatedArm robot{std::make_shared<const robots::DhKinematics>(robots::barrett_wam()),
                             vpHomogeneousMatrix(), 0.04};
  robots::DynamicWorld world;
  robots::DynamicArm& arm;

  explicit GripperRig(robots::InnerLoopParams loop = {})
      : drive(std::make_shared<robots::DynamicJointDrive>(robots::barrett_wam_dynamics(), loop)),
        world(drive->arm().world()),
        arm(drive->arm()) {
    arm.attach_tool(robots::two_finger_gripper());
    robot.set_joint_drive(drive);
    vpColVector q0(7, 0.0);
    q0[1] = 0.5, q0[3] = 1.8, q0[5] = 0.8;
    robot.setPosition(vpRobot::JOINT_STATE, q0);
    robot.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
    robot.set_eMc(arm.tool().eMt);
  }

  // Servo periods of 40 ms at rest.
  void hold(double seconds) {
    for (int k = 0; k < static_cast<int>(std::lround(seconds / 0.04)); ++k)
      robot.setVelocity(vpRobot::JOINT_STATE, vpColVector(7, 0.0));
  }

  // Closes the gripper on what lies between the fingers.
  void grasp() {
    hold(0.2);
    arm.set_gripper_opening(0.0);
    hold(0.4);
  }

  // A direction of f in the tool frame c.
  vpColVector in_c(const vpColVector& d_f) const {
    const vpRotationMatrix cRf = arm.fMt().getRotationMatrix().inverse();
    const vpTranslationVector d = cRf * vpTranslationVector(d_f[0], d_f[1], d_f[2]);
    return vpColVector{d[0], d[1], d[2]};
  }

  // The admittance loop: every axis the grasp blocks gets a large damping (2000 N s/m,
  // 200 N m s/rad), the free one (`free_axis`, 0..5) `free_damping`, each with the mass
  // that keeps its step stable (dt D / M = 0.8). Against a constraint as stiff as a grasp
  // the default D = 40 N s/m rings: the loop gain is about K dt / D, K the arm's stiffness
  // through its joint loop (measured on the drawer: a period-2 oscillation of ±40 N).
  vs::ServoParams admittance(unsigned free_axis, double free_damping) const {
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
    p.wrench = arm.wrench_sensor(arm.tool().eMt);
    for (unsigned i = 0; i < 6; ++i) {
      p.admittance.damping[i] = i == free_axis ? free_damping : i < 3 ? 2000.0 : 200.0;
      p.admittance.mass[i] = p.admittance.damping[i] * p.dt / 0.8;
    }
    return p;
  }

  vs::Observe observe() {
    return [this](tasks::Views& views) {
      views = tasks::Views();
      views.set_pose("fMc", arm.fMt());
      return true;
    };
  }

  // A hold stage that keeps the gripper's axis where it is now, applying w_d.
  vs::Stage hold_stage(const std::string& name, const vpColVector& w_d, double seconds) const {
    const vpHomogeneousMatrix fMt = arm.fMt();
    const vpColVector z_f{fMt[0][2], fMt[1][2], fMt[2][2]};
    vs::Stage stage(name, tasks::axis_alignment("fMc", "c", {0.0, 0.0, 1.0}, z_f), 0.5, 1000);
    stage.tolerance_rad = 0.01;
    stage.hold = true;
    stage.max_time = seconds;
    stage.settings.applied_wrench = w_d;
    return stage;
  }
};

// A drawer whose handle lies between the open fingers: it opens along x_e's horizontal
// direction, towards the robot's base, so the fingers pinch the handle bar front and back.
robots::DrawerParams drawer_at_the_fingers(const GripperRig& rig) {
  robots::DrawerParams drawer;
  const vpHomogeneousMatrix fMt = rig.arm.fMt();
  const vpTranslationVector t = fMt.getTranslationVector();
  vpColVector x(3);
  for (unsigned i = 0; i < 2; ++i) x[i] = fMt[i][0];
  x.normalize();
  if (x[0] * t[0] + x[1] * t[1] > 0.0) x = -x;  // towards the base
  // The handle stands 6 cm off the drawer's face, clear of the palm's 6.5 cm half-length.
  drawer.handle_gap = 0.06;
  const double to_handle = 0.5 * drawer.size[0] + drawer.handle_gap + 0.5 * drawer.handle_size[0];
  vpRotationMatrix fRd;
  const vpColVector z{0.0, 0.0, 1.0};
  const vpColVector y = vpColVector::crossProd(z, x);
  for (unsigned i = 0; i < 3; ++i) fRd[i][0] = x[i], fRd[i][1] = y[i], fRd[i][2] = z[i];
  drawer.fMd = vpHomogeneousMatrix(
      vpTranslationVector(t[0] - to_handle * x[0], t[1] - to_handle * x[1], t[2]), fRd);
  return drawer;
}

}  // namespace

TEST(DrawerPull, TheAdmittanceOpensTheDrawerToItsEndStopAndTheSensorReadsItsFriction) {
  GripperRig rig;
  const robots::DrawerParams drawer = drawer_at_the_fingers(rig);
  rig.world.add_drawer("drawer", drawer);
  rig.grasp();
  ASSERT_EQ(rig.arm.grasped(), "drawer");
  EXPECT_LT(std::abs(rig.world.joint_position("drawer")), 1e-3);

  // The pull: 20 N along the drawer's axis, applied through the admittance, and the
  // gripper kept at the orientation it grasped with by an exact Cartesian term.
  const double pull = 20.0;
  // The pull's axis, x_c: D = 200 N s/m, a sliding speed of (20 - F_c) / (200 + b).
  const vpColVector a = rig.in_c(vpColVector{drawer.fMd[0][0], drawer.fMd[1][0], drawer.fMd[2][0]});
  vpColVector w_d(6, 0.0);
  for (unsigned i = 0; i < 3; ++i) w_d[i] = pull * a[i];
  const vs::ServoParams p = rig.admittance(0, 200.0);
  vs::ServoLoop loop(rig.robot, rig.observe(), p);
  vs::Stage stage = rig.hold_stage("pull", w_d, 8.0);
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
    GripperRig* rig{nullptr};
    robots::DrawerParams drawer;
    std::function<double()> held_back;
    double worst_rel{0.0}, mean_read{0.0}, mean_model{0.0};
    int samples{0};
    void on_step(const vs::StepSummary& s) override {
      const double x = rig->world.joint_position("drawer");
      if (s.stage_time < 1.0 || x > 0.8 * drawer.travel) return;
      const double read = held_back();
      const double model = drawer.coulomb + drawer.viscous * rig->world.joint_velocity("drawer");
      worst_rel = std::max(worst_rel, std::abs(read - model) / model);
      mean_read += read, mean_model += model, ++samples;
    }
  };
  auto watch = std::make_shared<Watch>();
  watch->rig = &rig;
  watch->drawer = drawer;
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
      pull, opening, drawer.travel, watch->mean_read, watch->mean_model, 100.0 * watch->worst_rel,
      watch->samples, p.dt * static_cast<double>(r.iterations));
  EXPECT_NEAR(watch->mean_read, watch->mean_model, 0.1 * watch->mean_model);
  EXPECT_LT(watch->worst_rel, 0.1);
  // At its end stop, and still there while the pull goes on for another second.
  EXPECT_NEAR(opening, drawer.travel, 2e-3);
  stage.guards.clear();
  stage.max_time = 1.0;
  EXPECT_EQ(loop.run(stage).status, vs::ServoStatus::TimeLimit);
  EXPECT_NEAR(rig.world.joint_position("drawer"), drawer.travel, 2e-3);
  EXPECT_LT(std::abs(rig.world.joint_velocity("drawer")), 2e-3);
  std::printf("a second later: open %.4f m at %.4f m/s, held back by %.2f N of the %.0f N pull\n",
              rig.world.joint_position("drawer"), rig.world.joint_velocity("drawer"), held_back(),
              pull);
  EXPECT_GT(held_back(), 0.8 * pull);
  EXPECT_EQ(rig.arm.grasped(), "drawer");
}

TEST(LidTurn, TheWristTurnsTheLidOnlyPastItsBreakawayTorqueAndTheSensorReadsItsFriction) {
  // The wrist's joint loop needs a stiffness of its own to turn anything: the
  // computed-torque law alone makes it about 1 N m/rad. The floor is thesis Table 6.1's
  // WAM gains; the lead bound lets a blocked wrist push with up to 8 N m/rad x 0.3 rad.
  robots::InnerLoopParams loop;
  loop.min_stiffness = vpColVector({900.0, 2500.0, 600.0, 500.0, 50.0, 50.0, 8.0});
  loop.max_lead = 0.3;
  GripperRig rig(loop);
  // D = 4 N m s/rad about z_c (index 5 of the twist: the gripper's axis, down the lid's):
  // a blocked wrist reaches the set torque with the time constant D / K, K about
  // 8 N m/rad (the floor on the last joint), 0.5 s.
  const vs::ServoParams p = rig.admittance(5, 4.0);
  vs::ServoLoop servo(rig.robot, rig.observe(), p);
  // Facing the lid first (thesis §5.2.1.5, "the robot's end-effector is aligned facing the
  // lid"): the gripper's axis along the lid's normal, down. A weld made at a tilt would
  // lock the tilt in, and turning about the lid's axis would then bend the grasp.
  const vpColVector down{0.0, 0.0, -1.0};
  vs::Stage face("face", tasks::axis_alignment("fMc", "c", {0.0, 0.0, 1.0}, down), 0.5, 200);
  face.tolerance_rad = 1e-3;
  ASSERT_EQ(servo.run(face).status, vs::ServoStatus::Converged);

  // The lid's 8 cm box between the open fingers (9 cm), its axis vertical, its sides
  // square to the fingers.
  robots::JarLidParams lid;
  const vpHomogeneousMatrix fMt = rig.arm.fMt();
  const double yaw = std::atan2(fMt[1][0], fMt[0][0]);
  lid.fMl = vpHomogeneousMatrix(vpTranslationVector(fMt[0][3], fMt[1][3], fMt[2][3]),
                                vpRotationMatrix(vpRxyzVector(0.0, 0.0, yaw)));
  rig.world.add_jar_lid("lid", lid);
  rig.grasp();
  ASSERT_EQ(rig.arm.grasped(), "lid");

  // A torque about the lid's axis, and what the world holds the wrist back with about it.
  const vpColVector axis = rig.in_c(vpColVector{0.0, 0.0, 1.0});
  const auto torque = [&](double tau) {
    vpColVector w(6, 0.0);
    for (unsigned i = 0; i < 3; ++i) w[3 + i] = tau * axis[i];
    return w;
  };
  const auto held_back = [&] {
    const vpColVector w = rig.arm.sensor_wrench_e();
    return -(w[3] * axis[0] + w[4] * axis[1] + w[5] * axis[2]);
  };

  // Below the breakaway: 1 N m of 1.2 holds, and the sensor reads the whole of it.
  EXPECT_EQ(servo.run(rig.hold_stage("twist", torque(1.0), 3.0)).status,
            vs::ServoStatus::TimeLimit);
  const double still = rig.world.joint_position("lid");
  const double held_below = held_back();
  // Past it: 2 N m turns the lid, against its Coulomb friction.
  double turning_read = 0.0;
  int turning_samples = 0;
  struct Watch final : vs::Observer {
    std::function<void()> f;
    void on_step(const vs::StepSummary& s) override {
      if (s.stage_time > 1.0) f();
    }
  };
  auto watch = std::make_shared<Watch>();
  watch->f = [&] { turning_read += held_back(), ++turning_samples; };
  servo.add_observer(watch);
  vs::Stage turn = rig.hold_stage("turn", torque(2.0), 15.0);
  turn.guards.push_back({"turned 60 degrees", [&](const vs::StepSummary&) {
                           return rig.world.joint_position("lid") > M_PI / 3.0;
                         }});
  const vs::StageResult r = servo.run(turn);
  turning_read /= std::max(1, turning_samples);
  std::printf(
      "lid: at 1.0 N m turned %.5f rad, the sensor holding %.3f N m; at 2.0 N m %s after "
      "%.2f s (%.3f rad), the sensor reading %.3f N m against the breakaway %.2f N m\n",
      still, held_below, r.exit_name.c_str(), p.dt * static_cast<double>(r.iterations),
      rig.world.joint_position("lid"), turning_read, lid.breakaway_torque);
  EXPECT_LT(std::abs(still), 2e-3);
  EXPECT_NEAR(held_below, 1.0, 0.1);
  EXPECT_EQ(r.exit_name, "turned 60 degrees") << r.reason;
  EXPECT_EQ(rig.arm.grasped(), "lid");
  ASSERT_GT(turning_samples, 5);
  EXPECT_NEAR(turning_read, lid.breakaway_torque, 0.1 * lid.breakaway_torque);
}
