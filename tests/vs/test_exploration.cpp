#include <vistask/vs/exploration.hpp>

#include <gtest/gtest.h>

#include <vistask/core/error.hpp>

#include "test_robot.hpp"

using namespace vistask;

namespace {
vs::Observe observer(vs::test::IntegratingArm& arm, const vpColVector& goal) {
  return [&arm, goal](tasks::Views& v) {
    vs::test::fill_views(arm.q(), v);
    return true;
  };
}
}  // namespace

TEST(Exploration, OneSidedAtJointLimitsAndForward) {
  vpColVector q0(4, 0.0), goal(4, 0.2), q_min(4, -1.0), q_max(4, 1.0);
  q_max[1] = 0.005;  // joint 1 cannot move up by 0.01
  vs::test::IntegratingArm arm(q0, 0.04);
  vs::Plant plant(arm, observer(arm, goal), vpRobot::JOINT_STATE, 0.04);
  vs::ExplorationParams ep;
  const auto r = vs::explore_jacobian(plant, vs::test::reach(goal), ep, q_min, q_max);
  ASSERT_EQ(r.status, vs::ExplorationStatus::Ok);
  EXPECT_EQ(r.moves, 3u * 4u + 2u);  // joint 1 one-sided
  ep.central = false;
  const auto f = vs::explore_jacobian(plant, vs::test::reach(goal), ep);
  ASSERT_EQ(f.status, vs::ExplorationStatus::Ok);
  EXPECT_EQ(f.moves, 8u);
  EXPECT_LT((f.J - r.J).frobeniusNorm(), 0.05 * r.J.frobeniusNorm());
  q_min[2] = -0.001;
  q_max[2] = 0.001;
  EXPECT_EQ(vs::explore_jacobian(plant, vs::test::reach(goal), ep, q_min, q_max).status,
            vs::ExplorationStatus::JointLimit);
}

TEST(Exploration, MissingFeatureAndNoObservation) {
  vpColVector q0(4, 0.0), goal(4, 0.2);
  vs::test::IntegratingArm arm(q0, 0.04);
  vs::Plant plant(arm, observer(arm, goal), vpRobot::JOINT_STATE, 0.04);
  EXPECT_EQ(vs::explore_jacobian(plant, tasks::point_to_point("tip", "nowhere"), {}).status,
            vs::ExplorationStatus::FeaturesLost);
  vs::Plant blind(
      arm, [](tasks::Views&) { return false; }, vpRobot::JOINT_STATE, 0.04);
  EXPECT_EQ(vs::explore_jacobian(blind, vs::test::reach(goal), {}).status,
            vs::ExplorationStatus::FeaturesLost);
}

TEST(Exploration, BadParamsThrowNamingTheValue) {
  vs::ExplorationParams ep;
  ep.step = 0.0;
  try {
    ep.validate();
    FAIL();
  } catch (const vistask::Error& e) {
    EXPECT_NE(std::string(e.what()).find("step = 0"), std::string::npos);
  }
  ep = {};
  ep.steps = vpColVector(3, 0.01);
  ep.steps[1] = -1;
  EXPECT_THROW(ep.validate(), vistask::Error);
}
