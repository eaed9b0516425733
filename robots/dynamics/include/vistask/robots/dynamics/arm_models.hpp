#pragma once
//! \file dynamics/arm_models.hpp
//! The dynamic model of a simulated arm by its name, the names the examples, the scene files
//! and robots::make_hexagon_scene use (wam, jaco, viper850).

#include <string>
#include <vector>

#include <vistask/robots/dynamics/arm_dynamics_model.hpp>

namespace vistask::robots {

//! The names dynamics_model() knows, in order: wam, jaco, viper850.
std::vector<std::string> dynamic_arm_names();

//! The ArmDynamicsModel of the arm named `arm`: barrett_wam_dynamics() for "wam",
//! kinova_jaco_dynamics() for "jaco", viper850_dynamics() for "viper850" (the same joint
//! order, limits and end-effector frame as the kinematic arm of that name). Throws
//! vistask::Error naming `arm` and the known names for any other name (the free-flying
//! "camera" has no dynamic model).
ArmDynamicsModel dynamics_model(const std::string& arm);

}  // namespace vistask::robots
