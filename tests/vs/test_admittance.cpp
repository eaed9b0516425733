#include <vistask/vs/admittance.hpp>

#include <cmath>

#include <gtest/gtest.h>

#include <vistask/core/error.hpp>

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
