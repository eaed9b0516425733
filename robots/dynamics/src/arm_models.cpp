#include <vistask/robots/dynamics/arm_models.hpp>

#include <vistask/core/error.hpp>

namespace vistask::robots {

std::vector<std::string> dynamic_arm_names() {
  return {"wam", "jaco", "viper850"};
}

ArmDynamicsModel dynamics_model(const std::string& arm) {
  if (arm == "wam") return barrett_wam_dynamics();
  if (arm == "jaco") return kinova_jaco_dynamics();
  if (arm == "viper850") return viper850_dynamics();
  throw Error("dynamics_model: no dynamic model of the arm '" + arm + "' (wam, jaco or viper850)");
}

}  // namespace vistask::robots
