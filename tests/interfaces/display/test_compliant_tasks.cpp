// The compliant stages' shape: the admittance free along or about one direction only,
// the set force or torque applied along it, the "blocked" guard on the sensor, and bad
// input named. (tests/integration/test_dynamic_compliance.cpp runs them on the dynamic WAM
// against the drawer and the jar.)

#include <gtest/gtest.h>

#include "../../support/error_of.hpp"

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include <vistask/core/error.hpp>
#include <vistask/interfaces/display/compliant_tasks.hpp>

namespace {

using vistask::interfaces::display::compliant_admittance;
using vistask::interfaces::display::CompliantParams;
using vistask::interfaces::display::pull_stage;
using vistask::interfaces::display::rotate_stage;

using vistask::test::error_of;

TEST(CompliantAdmittance, YieldsFreelyAlongItsDirectionOnlyAndEveryStepIsStable) {
  const vpColVector d{0.0, 0.6, 0.8};
  const CompliantParams p;
  const vistask::vs::AdmittanceParams a = compliant_admittance(d, false, p, 0.04);
  EXPECT_NO_THROW(a.validate(0.04));
  // x_a along d, the free axis; the others blocked.
  for (unsigned i = 0; i < 3; ++i) EXPECT_NEAR(a.axes[i][0], d[i], 1e-12);
  EXPECT_EQ(a.damping[0], p.force_damping);
  for (unsigned i = 1; i < 3; ++i) EXPECT_EQ(a.damping[i], p.blocked_damping);
  for (unsigned i = 3; i < 6; ++i) EXPECT_EQ(a.damping[i], p.blocked_angular_damping);
  // A unit push along d moves the frame along d at 1 / D; across it 1 / 2000.
  vistask::vs::Admittance adm(a);
  vpColVector w(6, 0.0);
  for (unsigned i = 0; i < 3; ++i) w[i] = d[i];
  for (int k = 0; k < 500; ++k) adm.step(w, 0.04);
  for (unsigned i = 0; i < 3; ++i) EXPECT_NEAR(adm.twist()[i], d[i] / p.force_damping, 1e-9);
  const vistask::vs::AdmittanceParams r = compliant_admittance(d, true, p, 0.04);
  EXPECT_EQ(r.damping[3], p.torque_damping);
  EXPECT_EQ(r.damping[0], p.blocked_damping);
}

TEST(CompliantStages, ThePullAppliesItsForceAlongItsDirectionAndEndsWhenTheSensorIsHeldBack) {
  CompliantParams p;
  vpColVector reading(6, 0.0);
  const vistask::vs::WrenchSensor sensor = [&reading](vpColVector& w) {
    w = reading;
    return true;
  };
  const vpColVector d{1.0, 0.0, 0.0};
  const vistask::vs::Stage s = pull_stage("pull", d, {0.0, 0.0, -1.0}, sensor, p, 0.04);
  EXPECT_NO_THROW(s.validate());
  EXPECT_TRUE(s.hold);
  ASSERT_TRUE(s.settings.applied_wrench);
  EXPECT_EQ((*s.settings.applied_wrench)[0], p.force);
  ASSERT_EQ(s.guards.size(), 1u);
  EXPECT_EQ(s.guards[0].name, "blocked");
  EXPECT_EQ(s.exit_events, std::vector<std::string>{"stop"});
  const vistask::vs::StepSummary any;
  reading[0] = -3.0;  // a sliding drawer's friction
  EXPECT_FALSE(s.guards[0].when(any));
  reading[0] = -17.0;  // the end stop: 85% of 20 N
  EXPECT_TRUE(s.guards[0].when(any));
  const vistask::vs::Stage t = rotate_stage("turn", {0.0, 0.0, -2.0}, {0.0, 0.0, -1.0}, p, 0.04);
  EXPECT_NEAR((*t.settings.applied_wrench)[5], -p.torque, 1e-12);
  EXPECT_NEAR(t.settings.admittance->axes[2][0], -1.0, 1e-12);
}

TEST(CompliantStages, BadInputIsNamed) {
  CompliantParams p;
  const vistask::vs::WrenchSensor none;
  const vistask::vs::WrenchSensor zero = [](vpColVector& w) {
    w = vpColVector(6, 0.0);
    return true;
  };
  EXPECT_NE(error_of([&] {
              pull_stage("p", {1, 0, 0}, {0, 0, -1}, none, p, 0.04);
            }).find("wrench sensor"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              pull_stage("p", {0, 0, 0}, {0, 0, -1}, zero, p, 0.04);
            }).find("pulling direction"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              rotate_stage("r", {0, 0, 1}, {0, NAN, -1}, p, 0.04);
            }).find("gripper's axis"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              compliant_admittance({1, 0, 0}, false, p, 0.0);
            }).find("dt"),
            std::string::npos);
  p.blocked_fraction = 1.5;
  EXPECT_NE(error_of([&] { p.validate(); }).find("blocked_fraction"), std::string::npos);
  p = {};
  p.force = -1.0;
  EXPECT_NE(error_of([&] { p.validate(); }).find("force"), std::string::npos);
}

}  // namespace
