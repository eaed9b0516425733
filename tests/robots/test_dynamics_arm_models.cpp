// dynamics_model(name): each name gives the dynamic arm whose kinematics are those of the
// kinematic arm of that name (the one make_hexagon_scene and the examples build), and any
// other name is refused by name.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <vistask/core/error.hpp>
#include <vistask/robots/dynamics/arm_models.hpp>
#include <vistask/robots/scenes/hexagon_scene.hpp>

using namespace vistask;
using namespace vistask::robots;

namespace {

double max_abs_diff(const vpMatrix& a, const vpMatrix& b) {
  double d = 0.0;
  for (unsigned r = 0; r < a.getRows(); ++r)
    for (unsigned c = 0; c < a.getCols(); ++c) d = std::max(d, std::abs(a[r][c] - b[r][c]));
  return d;
}

}  // namespace

TEST(DynamicsModel, EachNameHasTheKinematicsOfTheKinematicArmOfThatName) {
  ASSERT_EQ(dynamic_arm_names(), (std::vector<std::string>{"wam", "jaco", "viper850"}));
  for (const std::string& name : dynamic_arm_names()) {
    const ArmDynamicsModel model = dynamics_model(name);
    EXPECT_NO_THROW(model.validate()) << name;
    const auto kinematic = make_hexagon_scene(name).arm;
    ASSERT_EQ(model.kinematics.dof(), kinematic->dof()) << name;
    ASSERT_EQ(model.links.size(), kinematic->dof()) << name;
    EXPECT_LT(max_abs_diff(model.kinematics.q_min(), kinematic->q_min()), 1e-12) << name;
    EXPECT_LT(max_abs_diff(model.kinematics.q_max(), kinematic->q_max()), 1e-12) << name;
    std::mt19937 rng(13);
    for (int trial = 0; trial < 50; ++trial) {
      vpColVector q(kinematic->dof());
      for (unsigned j = 0; j < q.size(); ++j)
        q[j] = std::uniform_real_distribution<double>(kinematic->q_min()[j],
                                                      kinematic->q_max()[j])(rng);
      EXPECT_LT(max_abs_diff(model.kinematics.fMe(q), kinematic->fMe(q)), 1e-9)
          << name << " trial " << trial;
    }
  }
}

TEST(DynamicsModel, AnUnknownArmIsRefusedByName) {
  for (const std::string name : {"camera", "ur5", ""}) {
    try {
      dynamics_model(name);
      ADD_FAILURE() << "'" << name << "' was accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("'" + name + "'"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("wam, jaco or viper850"), std::string::npos) << e.what();
    }
  }
}
