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

#include "../robots/gripper_rig.hpp"

#include <vistask/interfaces/display/compliant_tasks.hpp>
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

// The WAM with the two-finger gripper pointing down (gripper_rig.hpp), the tool point
// (between the fingers) the commanded frame c. The fingers close along x_e.
struct CompliantRig : robots::test::GripperRig {
  explicit CompliantRig(robots::InnerLoopParams loop = {}) : GripperRig(loop) {
    robot.set_eMc(arm.tool().eMt);
  }

  // A direction of f in the tool frame c.
  vpColVector in_c(const vpColVector& d_f) const {
    const vpRotationMatrix cRf = arm.fMt().getRotationMatrix().inverse();
    const vpTranslationVector d = cRf * vpTranslationVector(d_f[0], d_f[1], d_f[2]);
    return vpColVector{d[0], d[1], d[2]};
  }

  // The admittance loop; each compliant stage brings its own admittance.
  vs::ServoParams loop_params() const {
    return vs::frame_admittance_params(arm.wrench_sensor(arm.tool().eMt), vs::ServoParams{}.dt);
  }

  // The gripper's axis now, in f.
  vpColVector z_f() const {
    const vpHomogeneousMatrix fMt = arm.fMt();
    return vpColVector{fMt[0][2], fMt[1][2], fMt[2][2]};
  }

  vs::Observe observe() {
    return [this](tasks::Views& views) {
      views = tasks::Views();
      views.set_pose("fMc", arm.fMt());
      return true;
    };
  }
};

// A drawer whose handle lies between the open fingers: it opens along x_e's horizontal
// direction, towards the robot's base, so the fingers pinch the handle bar front and back.
robots::DrawerParams drawer_at_the_fingers(const CompliantRig& rig) {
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
  CompliantRig rig;
  const robots::DrawerParams drawer = drawer_at_the_fingers(rig);
  rig.world.add_drawer("drawer", drawer);
  rig.grasp();
  ASSERT_EQ(rig.arm.grasped(), "drawer");
  EXPECT_LT(std::abs(rig.world.joint_position("drawer")), 1e-3);

  // The pull: 20 N along the drawer's axis through the admittance (CompliantParams's
  // defaults), the gripper's axis held where it grasped.
  const vpColVector a = rig.in_c(vpColVector{drawer.fMd[0][0], drawer.fMd[1][0], drawer.fMd[2][0]});
  const vs::ServoParams p = rig.loop_params();
  vs::ServoLoop loop(rig.robot, rig.observe(), p);
  interfaces::display::CompliantParams cp;
  cp.max_time = 8.0;
  const double pull = cp.force;
  vs::Stage stage = interfaces::display::pull_stage("pull", a, rig.z_f(), p.wrench, cp, p.dt);
  // The force along the axis that the world holds the tool back with: the friction while
  // the drawer slides, most of the pull once the stop blocks it (the stage's "blocked").
  const auto held_back = [&rig, a] {
    const vpColVector w = rig.arm.sensor_wrench_e();  // e's axes are t's (eMt translates)
    return -(w[0] * a[0] + w[1] * a[1] + w[2] * a[2]);
  };

  // The sensor along the axis while the drawer slides, against the model's friction at the
  // drawer's own speed: F_c + b v (the drawer's inertia adds m a, small once steady).
  struct Watch final : vs::Observer {
    CompliantRig* rig{nullptr};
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
  CompliantRig rig(loop);
  const vs::ServoParams p = rig.loop_params();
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

  // The lid's axis, and the turn about it at a torque (CompliantParams's dampings: a
  // blocked wrist reaches the set torque with the time constant D / K, K about 8 N m/rad,
  // the floor on the last joint: 0.5 s).
  const vpColVector axis = rig.in_c(vpColVector{0.0, 0.0, 1.0});
  const auto turn_at = [&](const char* name, double tau, double seconds) {
    interfaces::display::CompliantParams cp;
    cp.torque = tau;
    cp.max_time = seconds;
    return interfaces::display::rotate_stage(name, axis, rig.z_f(), cp, p.dt);
  };
  const auto held_back = [&] {
    const vpColVector w = rig.arm.sensor_wrench_e();
    return -(w[3] * axis[0] + w[4] * axis[1] + w[5] * axis[2]);
  };

  // Below the breakaway: 1 N m of 1.2 holds, and the sensor reads the whole of it.
  EXPECT_EQ(servo.run(turn_at("twist", 1.0, 3.0)).status, vs::ServoStatus::TimeLimit);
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
  vs::Stage turn = turn_at("turn", 2.0, 15.0);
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
