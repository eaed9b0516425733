#include <vistask/vs/admittance.hpp>

#include <cmath>

#include <gtest/gtest.h>

#include <vistask/core/error.hpp>
#include <vistask/vs/servo_loop.hpp>

using namespace vistask::vs;

TEST(Admittance, AConstantWrenchSettlesAtItsDampedVelocityOrItsSpringPosition) {
  AdmittanceParams p;
  p.stiffness[2] = 200.0;  // a spring on z only
  Admittance a(p);
  vpColVector w(6, 0.0);
  w[0] = 4.0;   // N along x: v -> F / D = 0.1 m/s
  w[2] = 10.0;  // N along z: x -> F / K = 0.05 m, v -> 0
  w[5] = 0.8;   // N m about z: ω -> 0.02 rad/s
  for (int k = 0; k < 5000; ++k) a.step(w, 0.001);
  EXPECT_NEAR(a.twist()[0], 4.0 / 40.0, 1e-9);
  EXPECT_NEAR(a.displacement()[2], 10.0 / 200.0, 1e-6);
  EXPECT_NEAR(a.twist()[2], 0.0, 1e-6);
  EXPECT_NEAR(a.twist()[5], 0.8 / 40.0, 1e-9);
  EXPECT_EQ(a.twist()[1], 0.0);
  a.reset();
  EXPECT_EQ(a.twist().frobeniusNorm(), 0.0);
  EXPECT_EQ(a.displacement().frobeniusNorm(), 0.0);
}

TEST(Admittance, BadParamsAreNamed) {
  AdmittanceParams p;
  p.mass[3] = 0.0;
  try {
    p.validate();
    FAIL() << "no throw";
  } catch (const vistask::Error& e) {
    EXPECT_NE(std::string(e.what()).find("mass[3] = 0"), std::string::npos) << e.what();
  }
  p = {};
  p.damping = vpColVector(5, 1.0);
  EXPECT_THROW(p.validate(), vistask::Error);
  p = {};
  p.stiffness[0] = NAN;
  EXPECT_THROW(Admittance{p}, vistask::Error);
}

TEST(Admittance, AnAxisTheStepWouldMakeUnstableIsRefusedAndTheBoundIsTheStepsOwn) {
  // dt D / M = 0.04 * 40 / 2 = 0.8 by default: stable. D = 120 gives 2.4 on axis 2.
  AdmittanceParams p;
  EXPECT_NO_THROW(p.validate(0.04));
  p.damping[2] = 120.0;
  try {
    p.validate(0.04);
    FAIL() << "no throw";
  } catch (const vistask::Error& e) {
    EXPECT_NE(std::string(e.what()).find("axis 2"), std::string::npos) << e.what();
  }
  // The same axis stepped: it grows without bound, as the bound says.
  Admittance a(p);
  vpColVector w(6, 0.0);
  w[2] = 1.0;
  for (int k = 0; k < 50; ++k) a.step(w, 0.04);
  EXPECT_GT(std::abs(a.twist()[2]), 1e3);
  // A stiffness alone: dt^2 K / M < 4, i.e. K < 4 M / dt^2 = 5000 N/m here.
  p = {};
  p.damping = 0.0;
  p.stiffness[0] = 4900.0;
  EXPECT_NO_THROW(p.validate(0.04));
  p.stiffness[0] = 5100.0;
  EXPECT_THROW(p.validate(0.04), vistask::Error);
  // The servo loop checks it at its own step.
  ServoParams sp;
  sp.mode = CommandMode::Admittance;
  sp.wrench = [](vpColVector& v) {
    v = vpColVector(6, 0.0);
    return true;
  };
  sp.admittance.damping[4] = 200.0;
  EXPECT_THROW(sp.validate(), vistask::Error);
}
