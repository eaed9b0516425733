#include <vistask/vs/admittance.hpp>

#include <cmath>

#include <gtest/gtest.h>

#include <vistask/core/error.hpp>
#include <vistask/vs/servo_loop.hpp>

#include <visp3/core/vpRxyzVector.h>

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

TEST(Admittance, ItsAxesTurnTheWrenchInAndTheTwistBackOut) {
  // a's x is c's (1, 1, 0) / sqrt 2, its y c's (-1, 1, 0) / sqrt 2: free (D = 10) along x_a,
  // stiff (D = 1000) along y_a. A 2 N push along x_c is 1.414 N along x_a and -1.414 N
  // along y_a; it settles at 0.1414 m/s along x_a and -0.001414 along y_a, in c mostly
  // along x_a.
  AdmittanceParams p;
  p.axes = vpRotationMatrix(vpRxyzVector(0.0, 0.0, M_PI / 4.0));
  p.damping = vpColVector({10.0, 1000.0, 40.0, 40.0, 40.0, 40.0});
  p.mass = vpColVector({1.0, 20.0, 2.0, 2.0, 2.0, 2.0});
  Admittance a(p);
  vpColVector w(6, 0.0);
  w[0] = 2.0;
  w[5] = 0.3;  // a torque about z_c is about z_a too
  for (int k = 0; k < 2000; ++k) a.step(w, 0.01);
  const double s = std::sqrt(0.5);
  const double va_x = 2.0 * s / 10.0, va_y = -2.0 * s / 1000.0;
  EXPECT_NEAR(a.twist()[0], s * va_x - s * va_y, 1e-9);
  EXPECT_NEAR(a.twist()[1], s * va_x + s * va_y, 1e-9);
  EXPECT_NEAR(a.twist()[2], 0.0, 1e-12);
  EXPECT_NEAR(a.twist()[5], 0.3 / 40.0, 1e-9);
  p.axes[0][0] = 2.0;
  EXPECT_THROW(p.validate(), vistask::Error);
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

TEST(FrameAdmittanceParams, TheCommandedFramesJacobianIsTheIdentityAndNoOtherFramesIsKnown) {
  const FrameJacobian J_c = commanded_frame_jacobian("c");
  vpMatrix J(2, 2, 7.0);
  ASSERT_TRUE(J_c("c", J));
  ASSERT_EQ(J.getRows(), 6u);
  ASSERT_EQ(J.getCols(), 6u);
  for (unsigned i = 0; i < 6; ++i)
    for (unsigned j = 0; j < 6; ++j) EXPECT_EQ(J[i][j], i == j ? 1.0 : 0.0);
  EXPECT_FALSE(J_c("e", J));
}

TEST(FrameAdmittanceParams, AreValidAtAnyStepAndKeepTheExplorationUnderTheTwistLimit) {
  const WrenchSensor sensor = [](vpColVector& w) {
    w.resize(6, true);
    return true;
  };
  for (const double dt : {0.001, 0.01, 0.04}) {
    const ServoParams p = frame_admittance_params(sensor, dt);
    EXPECT_NO_THROW(p.validate()) << "dt " << dt;
    EXPECT_EQ(p.mode, CommandMode::Admittance);
    EXPECT_EQ(p.source, JacobianSource::Model);
    EXPECT_EQ(p.stall_steps, 0u);
    EXPECT_TRUE(p.wrench);
    EXPECT_LE(p.exploration.step / dt, 0.2) << "vpRobot's default twist limit, dt " << dt;
    vpMatrix J;
    EXPECT_TRUE(p.model.frames("c", J));
  }
}
