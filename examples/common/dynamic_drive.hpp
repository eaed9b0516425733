#pragma once
//! \file dynamic_drive.hpp
//! `--dynamics` of the servo examples: the same robots::SimulatedArm, its joints moved by a
//! DART arm with link inertias under a 1 kHz computed-torque loop (robots::DynamicJointDrive,
//! robots/dynamics) instead of integrating the commanded velocity exactly. The servo loop,
//! the task and the cameras are unchanged. Only examples that link vistask::dynamics
//! include this header.

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include <vistask/robots/arms/simulated_arm.hpp>
#include <vistask/robots/dynamics/arm_models.hpp>
#include <vistask/robots/dynamics/dynamic_joint_drive.hpp>

namespace vistask::examples {

//! The help text of the --dynamics flag.
inline constexpr const char* kDynamicsHelp =
    "drive the arm's joints through its dynamic model (DART, link inertias, torque limits) "
    "under a 1 kHz joint loop (docs/dynamics.md)";

//! Puts a DynamicJointDrive of the arm named `arm` (robots::dynamics_model) under
//! `sim_arm`, reset to its current joints, and returns it for its figures. Throws
//! vistask::Error naming an arm without a dynamic model.
inline std::shared_ptr<robots::DynamicJointDrive> drive_dynamically(robots::SimulatedArm& sim_arm,
                                                                    const std::string& arm) {
  auto drive = std::make_shared<robots::DynamicJointDrive>(robots::dynamics_model(arm));
  sim_arm.set_joint_drive(drive);
  return drive;
}

//! Steps of the plant since the drive was made (its simulated time over its time step).
inline long inner_steps(const robots::DynamicJointDrive& drive) {
  return std::lround(drive.arm().time() / drive.arm().params().time_step);
}

//! The inner loop's figures in one phrase: the plant's simulated time and steps, the steps
//! slowed to fit the torque limits (DynamicJointDrive::scaled_steps) and those still clipped
//! (saturated_steps).
inline std::string describe_inner_loop(const robots::DynamicJointDrive& drive) {
  char text[300];
  std::snprintf(text, sizeof text,
                "%.3f s simulated in %ld steps of %.0f ms under a %.0f Hz joint loop, %zu slowed "
                "to fit the torque limits, %zu clipped",
                drive.arm().time(), inner_steps(drive), 1e3 * drive.arm().params().time_step,
                drive.loop().bandwidth_hz, drive.scaled_steps(), drive.saturated_steps());
  return text;
}

//! The report's paragraph on the dynamic arm and its inner loop.
inline std::string dynamic_arm_paragraph(const robots::DynamicJointDrive& drive) {
  return "The arm was dynamic (--dynamics): its joints followed the velocity commands through "
         "its dynamic model in DART (" +
         drive.arm().model().source + "). Inner loop: " + describe_inner_loop(drive) + ".";
}

}  // namespace vistask::examples
