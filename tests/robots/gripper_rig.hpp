#pragma once
// The WAM with the two-finger gripper behind its vpRobot joint-velocity drive (a
// DynamicJointDrive at 1 kHz under 25 Hz servo periods), pointing down over the floor of
// its workspace: the rig of the grasp, scene-view and compliance tests; and a world stepped
// without an arm.

#include <cmath>
#include <functional>
#include <memory>

#include <vistask/robots/arms/arm_models.hpp>
#include <vistask/robots/arms/dh_kinematics.hpp>
#include <vistask/robots/arms/simulated_arm.hpp>
#include <vistask/robots/dynamics/arm_models.hpp>
#include <vistask/robots/dynamics/dynamic_joint_drive.hpp>
#include <vistask/robots/dynamics/tool_model.hpp>

namespace vistask::robots::test {

// Steps a world without an arm for `seconds`, applying `wrench` before each step.
inline void run(DynamicWorld& world, double seconds, const std::function<void()>& wrench) {
  const int steps = static_cast<int>(std::lround(seconds / world.params().time_step));
  for (int k = 0; k < steps; ++k) {
    wrench();
    world.step();
  }
}

struct GripperRig {
  std::shared_ptr<DynamicJointDrive> drive;
  SimulatedArm robot{std::make_shared<const DhKinematics>(barrett_wam()), vpHomogeneousMatrix(),
                     0.04};
  DynamicWorld world;
  DynamicArm& arm;

  explicit GripperRig(InnerLoopParams loop = {})
      : drive(std::make_shared<DynamicJointDrive>(barrett_wam_dynamics(), loop)),
        world(drive->arm().world()),
        arm(drive->arm()) {
    arm.attach_tool(two_finger_gripper());
    robot.set_joint_drive(drive);
    vpColVector q0(7, 0.0);
    q0[1] = 0.5, q0[3] = 1.8, q0[5] = 0.8;
    robot.setPosition(vpRobot::JOINT_STATE, q0);
    robot.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
  }

  // Servo periods of 40 ms with a joint velocity command.
  void hold(double seconds, const vpColVector& qdot = vpColVector(7, 0.0)) {
    for (int k = 0; k < static_cast<int>(std::lround(seconds / 0.04)); ++k)
      robot.setVelocity(vpRobot::JOINT_STATE, qdot);
  }

  // Closes the fingers on what lies between them, and lets the grasp settle.
  void grasp() {
    hold(0.2);
    arm.set_gripper_opening(0.0);
    hold(0.4);
  }

  // A table 3 cm under the tool point, and a 0.3 kg box of 5 x 5 x 6 cm between the open
  // fingers on it.
  void add_table_and_box() {
    const vpTranslationVector t = arm.fMt().getTranslationVector();
    world.add_plane("table", vpHomogeneousMatrix(t[0], t[1], t[2] - 0.03, 0, 0, 0), 0.5, 0.5);
    world.add_box("box", 0.3, {0.05, 0.05, 0.06}, vpHomogeneousMatrix(t[0], t[1], t[2], 0, 0, 0));
  }
};

}  // namespace vistask::robots::test
