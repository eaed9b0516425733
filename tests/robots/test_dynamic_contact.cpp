// Contact on the dynamic arms (robots/dynamics): tools with collision shapes, fixed surfaces
// (a plane at any tilt, a ball, a cylinder), the wrist force/torque sensor, the penetration
// bound, and the wrench algebra they rest on.
#include <vistask/robots/dynamics/dynamic_arm.hpp>
#include <vistask/robots/dynamics/dynamic_world.hpp>
#include <vistask/robots/dynamics/joint_control.hpp>
#include <vistask/robots/dynamics/pen_trace.hpp>
#include <vistask/robots/dynamics/tool_model.hpp>
#include <vistask/robots/dynamics/wrist_sensor.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../support/error_of.hpp"

#include <visp3/core/vpRotationMatrix.h>
#include <visp3/core/vpThetaUVector.h>

#include <vistask/core/error.hpp>

using namespace vistask::robots;
using ::testing::HasSubstr;

namespace {

using vistask::test::error_of;

vpColVector column(std::initializer_list<double> values) {
  vpColVector v(static_cast<unsigned>(values.size()));
  unsigned i = 0;
  for (double x : values) v[i++] = x;
  return v;
}

vpTranslationVector cross(const vpTranslationVector& a, const vpTranslationVector& b) {
  return vpTranslationVector(a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                             a[0] * b[1] - a[1] * b[0]);
}

// A bent WAM, away from its limits and singularities, with the pen pointing down-ish.
const vpColVector kWamPose = column({0.2, 0.6, -0.1, 1.7, 0.1, 0.7, 0.0});

// The surface put in front of the pen's tip, `gap` [m] beyond it along the pen's axis z_t.
// A cylinder (radius 6 cm, 30 cm long, its axis along the pen's x_t) is met square on its
// top line, or aside, 0.3 rad round its axis from there; or on its flat cap, its axis the
// pen's.
enum class Surface { Plane, TiltedPlane, Ball, Cylinder, CylinderAside, CylinderCap };

constexpr double kCylinderRadius = 0.06;
constexpr double kCylinderLength = 0.3;

// The cylinder's frame c in the pen's frame t at the start: its axis z_c along x_t, x_c along
// -z_t, so that the pen's axis meets the surface at (R cos phi, R sin phi, 0) in c, `gap`
// beyond the tip, phi radians round the axis from the top line.
vpHomogeneousMatrix cylinder_in_pen_frame(double gap, double phi) {
  // The outward normal there is (0, sin phi, -cos phi) in t; the axis R behind it.
  const vpHomogeneousMatrix tRc(0, 0, 0, 0, M_PI / 2, 0);
  return vpHomogeneousMatrix(0, -kCylinderRadius * std::sin(phi),
                             gap + kCylinderRadius * std::cos(phi), 0, 0, 0) *
         tRc;
}

// The distance [m] of a point in f from the cylinder's axis, and the unit radial direction
// from the axis to it.
double from_axis(const vpHomogeneousMatrix& fMc, const vpTranslationVector& p_f,
                 vpTranslationVector* radial_f = nullptr) {
  const vpHomogeneousMatrix cMf = fMc.inverse();
  const vpTranslationVector p_c = cMf.getRotationMatrix() * p_f + cMf.getTranslationVector();
  const double r = std::hypot(p_c[0], p_c[1]);
  if (radial_f)
    *radial_f = fMc.getRotationMatrix() * vpTranslationVector(p_c[0] / r, p_c[1] / r, 0.0);
  return r;
}

// Returns the surface's outward normal at the point the pen's axis meets it, in f.
vpTranslationVector add_surface_ahead(DynamicWorld& world, const vpHomogeneousMatrix& fMt,
                                      Surface kind, double gap) {
  const vpRotationMatrix fRt = fMt.getRotationMatrix();
  const vpTranslationVector z(fRt[0][2], fRt[1][2], fRt[2][2]);
  const vpTranslationVector tip = fMt.getTranslationVector();
  switch (kind) {
    case Surface::Plane:
    case Surface::TiltedPlane: {
      // The plane's normal z_s against the pen's axis (tilted by 0.3 rad about x_t).
      const double tilt = kind == Surface::TiltedPlane ? 0.3 : 0.0;
      const vpHomogeneousMatrix fMs = fMt * vpHomogeneousMatrix(0, 0, gap, M_PI + tilt, 0, 0);
      world.add_plane("table", fMs, 0.4, 0.4);
      const vpRotationMatrix fRs = fMs.getRotationMatrix();
      return vpTranslationVector(fRs[0][2], fRs[1][2], fRs[2][2]);
    }
    case Surface::Ball: {
      const double r = 0.08;
      world.add_ball("ball", tip + z * (gap + r), r);
      return z * -1.0;
    }
    case Surface::Cylinder:
    case Surface::CylinderAside: {
      const double phi = kind == Surface::CylinderAside ? 0.3 : 0.0;
      const vpHomogeneousMatrix fMc = fMt * cylinder_in_pen_frame(gap, phi);
      world.add_cylinder("cylinder", fMc, kCylinderRadius, kCylinderLength);
      // The outward normal there: x_c turned by phi about z_c.
      const vpRotationMatrix fRc = fMc.getRotationMatrix();
      return fRc * vpTranslationVector(std::cos(phi), std::sin(phi), 0.0);
    }
    case Surface::CylinderCap: {
      // Its axis z_c against the pen's z_t (turned by pi about x_t), its cap z_c = L/2 `gap`
      // beyond the tip.
      const vpHomogeneousMatrix fMc =
          fMt * vpHomogeneousMatrix(0, 0, gap + 0.5 * kCylinderLength, M_PI, 0, 0);
      world.add_cylinder("cylinder", fMc, kCylinderRadius, kCylinderLength);
      return z * -1.0;
    }
  }
  return {};
}

struct Press {
  std::vector<vpColVector> q;    // every step's joints
  vpColVector sensor_e;          // the sensor's reading at the end
  vpColVector contact_e;         // the true contact wrench at the end
  vpHomogeneousMatrix fMe;       // at the end
  vpTranslationVector normal_f;  // the surface's normal where the pen meets it
  double max_depth{0.0};         // over the run
  bool penetration_reported{false};
  std::vector<ContactPoint> contacts;  // of the last step
};

// The pen pressed into the surface along its normal with `force` [N] by
// tau = g(q) + fJt^T F - D qdot, from a tip `gap` short of the surface, for `seconds`.
Press press(Surface kind, double force, double seconds, double gap = 0.005,
            const std::function<void(const DynamicArm&)>& at_end = {}) {
  DynamicWorld world;
  DynamicArm arm(world, barrett_wam_dynamics(), kWamPose);
  arm.attach_tool(pen_tool());
  const vpTranslationVector n = add_surface_ahead(world, arm.fMt(), kind, gap);
  const vpColVector damping = column({2.0, 2.0, 1.0, 1.0, 0.2, 0.2, 0.05});
  Press out;
  out.normal_f = n;
  const int steps = static_cast<int>(std::lround(seconds / arm.params().time_step));
  for (int k = 0; k < steps; ++k) {
    vpColVector F(6, 0.0);
    for (unsigned i = 0; i < 3; ++i) F[i] = -force * n[i];
    vpColVector tau = gravity_compensation(arm) + arm.fJt().t() * F;
    const vpColVector qd = arm.qdot();
    for (unsigned j = 0; j < arm.dof(); ++j) tau[j] -= damping[j] * qd[j];
    arm.set_torque(tau);
    out.penetration_reported |= arm.step() == StepStatus::Penetration;
    out.max_depth = std::max(out.max_depth, world.max_depth());
    out.q.push_back(arm.q());
  }
  out.sensor_e = arm.sensor_wrench_e();
  out.contact_e = arm.contact_wrench_e();
  out.fMe = arm.fMe();
  out.contacts = world.contacts();
  if (at_end) at_end(arm);
  return out;
}

class PressOnSurface : public ::testing::TestWithParam<Surface> {};

}  // namespace

TEST(WristSensor, WithoutNoiseItIsTheFirstOrderStepResponse) {
  WristSensorParams p;
  p.force_noise = p.torque_noise = 0.0;
  WristSensor s(p, 0.001);
  const double a = 0.001 / (0.001 + 1.0 / (2.0 * M_PI * 50.0));
  EXPECT_NEAR(s.alpha(), a, 1e-15);
  const vpColVector w = column({1, -2, 3, 0.1, -0.2, 0.3});
  for (int k = 1; k <= 20; ++k) {
    ASSERT_TRUE(s.sample(w));
    for (unsigned i = 0; i < 6; ++i)
      ASSERT_NEAR(s.reading()[i], w[i] * (1.0 - std::pow(1.0 - a, k)), 1e-12) << k;
  }
  s.reset();
  EXPECT_EQ(s.reading().frobeniusNorm(), 0.0);
}

TEST(WristSensor, ItsNoiseIsTheStatedNoiseThroughTheFilter) {
  WristSensorParams p;  // 0.05 N, 0.0025 N m, 50 Hz
  WristSensor s(p, 0.001);
  // A first-order filter passes a white noise of sigma as sigma sqrt(a / (2 - a)).
  const double gain = std::sqrt(s.alpha() / (2.0 - s.alpha()));
  const vpColVector w(6, 0.0);
  for (int k = 0; k < 200; ++k) s.sample(w);
  double sf = 0, st = 0;
  const int n = 40000;
  for (int k = 0; k < n; ++k) {
    s.sample(w);
    for (unsigned i = 0; i < 3; ++i) {
      sf += s.reading()[i] * s.reading()[i];
      st += s.reading()[i + 3] * s.reading()[i + 3];
    }
  }
  EXPECT_NEAR(std::sqrt(sf / (3 * n)), p.force_noise * gain, 0.1 * p.force_noise * gain);
  EXPECT_NEAR(std::sqrt(st / (3 * n)), p.torque_noise * gain, 0.1 * p.torque_noise * gain);
}

TEST(WristSensor, BadSamplesAndParamsAreRefusedByName) {
  WristSensor s(WristSensorParams{}, 0.001);
  EXPECT_FALSE(s.sample(vpColVector(5, 0.0)));
  EXPECT_FALSE(s.sample(column({0, 0, NAN, 0, 0, 0})));
  EXPECT_EQ(s.reading().frobeniusNorm(), 0.0);
  WristSensorParams p;
  p.cutoff_hz = 600;
  EXPECT_THAT(error_of([&] { WristSensor(p, 0.001); }), HasSubstr("cutoff_hz = 600"));
  p = {};
  p.force_noise = -1;
  EXPECT_THAT(error_of([&] { WristSensor(p, 0.001); }), HasSubstr("force_noise"));
  EXPECT_THAT(error_of([&] { WristSensor(WristSensorParams{}, 0.0); }), HasSubstr("period"));
}

TEST(WristSensor, AWrenchMovedToAnotherFrameIsTheSameForceAtTheSamePoint) {
  // A force f applied at a point p: its wrench about a's origin is (f, p x f); about b's, in
  // b's axes, (R_ba f, p_b x R_ba f) with p_b the point in b.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 20; ++trial) {
    const vpTranslationVector f(u(rng), u(rng), u(rng)), p(u(rng), u(rng), u(rng));
    const vpHomogeneousMatrix aMb(u(rng), u(rng), u(rng), u(rng), u(rng), u(rng));
    const vpTranslationVector t = cross(p, f);
    const vpColVector w_a = column({f[0], f[1], f[2], t[0], t[1], t[2]});
    const vpHomogeneousMatrix bMa = aMb.inverse();
    const vpTranslationVector f_b = bMa.getRotationMatrix() * f;
    const vpTranslationVector p_b = bMa.getRotationMatrix() * p + bMa.getTranslationVector();
    const vpTranslationVector t_b = cross(p_b, f_b);
    const vpColVector w_b = change_wrench_frame(w_a, aMb);
    for (unsigned i = 0; i < 3; ++i) {
      EXPECT_NEAR(w_b[i], f_b[i], 1e-12);
      EXPECT_NEAR(w_b[i + 3], t_b[i], 1e-12);
    }
  }
  EXPECT_THAT(error_of([] { change_wrench_frame(vpColVector(3), vpHomogeneousMatrix()); }),
              HasSubstr("3 entries"));
}

TEST(ToolModel, TheToolsAreValidAndBadToolsAreNamed) {
  for (const ToolModel& t : {pen_tool(), pointing_finger()}) {
    EXPECT_NO_THROW(t.validate()) << t.name;
    EXPECT_GT(t.eMt.getTranslationVector()[2], 0.05) << t.name;
  }
  ToolModel t = pen_tool();
  t.mass = 0;
  EXPECT_THAT(error_of([&] { t.validate(); }), HasSubstr("tool 'pen': mass"));
  t = pen_tool();
  t.shapes.clear();
  EXPECT_THAT(error_of([&] { t.validate(); }), HasSubstr("no collision shape"));
  t = pen_tool();
  t.shapes[1].radius = -0.001;
  EXPECT_THAT(error_of([&] { t.validate(); }), HasSubstr("sphere radius"));
  DynamicArm arm(barrett_wam_dynamics(), {}, kWamPose);
  EXPECT_FALSE(arm.has_tool());
  EXPECT_THAT(error_of([&] { arm.tool(); }), HasSubstr("no tool"));
  EXPECT_EQ(arm.sensor_wrench_e().frobeniusNorm(), 0.0);
  vpColVector w;
  EXPECT_FALSE(arm.wrench_sensor()(w));
  arm.attach_tool(pen_tool());
  EXPECT_THAT(error_of([&] { arm.attach_tool(pointing_finger()); }), HasSubstr("already attached"));
}

TEST(ToolModel, TheToolPointAndItsJacobianAgreeWithFiniteDifferences) {
  DynamicArm arm(barrett_wam_dynamics(), {}, kWamPose);
  arm.attach_tool(pen_tool());
  EXPECT_LT((arm.fMt().getTranslationVector() - (arm.fMe() * pen_tool().eMt).getTranslationVector())
                .frobeniusNorm(),
            1e-12);
  const vpMatrix J = arm.fJt();
  const double h = 1e-6;
  for (unsigned j = 0; j < arm.dof(); ++j) {
    vpColVector q = kWamPose;
    q[j] += h;
    arm.set_state(q);
    const vpTranslationVector plus = arm.fMt().getTranslationVector();
    q[j] -= 2 * h;
    arm.set_state(q);
    const vpTranslationVector minus = arm.fMt().getTranslationVector();
    for (unsigned r = 0; r < 3; ++r) EXPECT_NEAR(J[r][j], (plus[r] - minus[r]) / (2 * h), 1e-7);
  }
}

TEST(ToolModel, TheToolsMassIsCompensatedLikeTheLinks) {
  // With the pen attached, g(q) holds the arm and the pen: the tool point drifts by less
  // than a millimetre in 2 s.
  DynamicArm arm(barrett_wam_dynamics(), {}, kWamPose);
  arm.attach_tool(pen_tool());
  const vpTranslationVector start = arm.fMt().getTranslationVector();
  for (int k = 0; k < 2000; ++k) {
    arm.set_torque(gravity_compensation(arm));
    arm.step();
  }
  EXPECT_LT((arm.fMt().getTranslationVector() - start).frobeniusNorm(), 1e-3);
  EXPECT_EQ(arm.contact_wrench_e().frobeniusNorm(), 0.0);  // touching nothing
}

TEST_P(PressOnSurface, FourNewtonsAlongTheNormalReadFourOnTheSensorAfterHalfASecond) {
  const Press r = press(GetParam(), 4.0, 0.5);
  // The world pushes the pen back along the surface's normal n with 4 N: in f, the sensor's
  // force is 4 n; across n it is nothing.
  const vpRotationMatrix fRe = r.fMe.getRotationMatrix();
  const vpTranslationVector f_f =
      fRe * vpTranslationVector(r.sensor_e[0], r.sensor_e[1], r.sensor_e[2]);
  const double along = f_f[0] * r.normal_f[0] + f_f[1] * r.normal_f[1] + f_f[2] * r.normal_f[2];
  const double across = (f_f - r.normal_f * along).frobeniusNorm();
  std::printf("sensor: %.3f N along the normal, %.3f N across; deepest contact %.2e m\n", along,
              across, r.max_depth);
  EXPECT_NEAR(along, 4.0, 0.2);
  EXPECT_LT(across, 0.2);
  EXPECT_FALSE(r.penetration_reported);
  EXPECT_LT(r.max_depth, 2e-3);
  // Every contact is the pen's tip on the surface, its normal n.
  ASSERT_FALSE(r.contacts.empty());
  for (const ContactPoint& c : r.contacts) {
    ASSERT_TRUE(c.body_a == "tool" || c.body_b == "tool");
    const double sign = c.body_a == "tool" ? 1.0 : -1.0;
    const double cosine = sign * (c.normal_f[0] * r.normal_f[0] + c.normal_f[1] * r.normal_f[1] +
                                  c.normal_f[2] * r.normal_f[2]);
    EXPECT_GT(cosine, 0.99);
  }
}

INSTANTIATE_TEST_SUITE_P(Surfaces, PressOnSurface,
                         ::testing::Values(Surface::Plane, Surface::TiltedPlane, Surface::Ball,
                                           Surface::Cylinder, Surface::CylinderAside,
                                           Surface::CylinderCap));

TEST(Contact, OnABallTheContactLiesOnTheSphereAndItsNormalIsRadial) {
  // The ball of add_surface_ahead: radius 0.08 m, centred on the pen's axis.
  vpTranslationVector centre;
  const Press r = press(Surface::Ball, 4.0, 0.3);
  ASSERT_FALSE(r.contacts.empty());
  // Each contact point minus the radius along its normal is the ball's centre.
  for (const ContactPoint& c : r.contacts) {
    EXPECT_TRUE((c.body_a == "tool" && c.body_b == "ball") ||
                (c.body_a == "ball" && c.body_b == "tool"));
    const vpTranslationVector n = c.normal_f * (c.body_a == "tool" ? 1.0 : -1.0);
    centre = c.point_f - n * 0.08;
  }
  // The ball was placed 0.085 m ahead of the tip at the start, along the pen's axis: its
  // centre recovered from the contact is that point (the arm moved the tip by the gap).
  DynamicArm start(barrett_wam_dynamics(), {}, kWamPose);
  start.attach_tool(pen_tool());
  const vpHomogeneousMatrix fMt = start.fMt();
  const vpRotationMatrix R = fMt.getRotationMatrix();
  const vpTranslationVector z(R[0][2], R[1][2], R[2][2]);
  const vpTranslationVector expected = fMt.getTranslationVector() + z * 0.085;
  EXPECT_LT((centre - expected).frobeniusNorm(), 1e-3);
}

TEST(Contact, OnACylinderTheContactLiesOnItsSurfaceAndItsNormalIsRadial) {
  // The cylinder met aside, 0.3 rad round its axis from the top line: the normal is not
  // the pen's axis there. Each contact point lies on the surface (FCL puts it half the
  // depth inside), and its normal is the radial direction from the axis to the point.
  vpHomogeneousMatrix tip_centre;  // of the tip sphere, at the end
  const Press r = press(Surface::CylinderAside, 4.0, 0.3, 0.005, [&](const DynamicArm& arm) {
    tip_centre = arm.fMe() * pen_tool().shapes.back().pose;
  });
  ASSERT_FALSE(r.contacts.empty());
  DynamicArm start(barrett_wam_dynamics(), {}, kWamPose);
  start.attach_tool(pen_tool());
  const vpHomogeneousMatrix fMc = start.fMt() * cylinder_in_pen_frame(0.005, 0.3);
  const vpRotationMatrix fRc = fMc.getRotationMatrix();
  const vpTranslationVector axis(fRc[0][2], fRc[1][2], fRc[2][2]);
  double off_surface = 0, off_radial = 0, along_axis = 0;
  for (const ContactPoint& c : r.contacts) {
    EXPECT_TRUE((c.body_a == "tool" && c.body_b == "cylinder") ||
                (c.body_a == "cylinder" && c.body_b == "tool"));
    const vpTranslationVector n = c.normal_f * (c.body_a == "tool" ? 1.0 : -1.0);
    vpTranslationVector radial;
    const double d = from_axis(fMc, c.point_f, &radial);
    off_surface = std::max(off_surface, std::abs(d - kCylinderRadius));
    off_radial = std::max(off_radial, cross(n, radial).frobeniusNorm());
    along_axis = std::max(along_axis, std::abs(n[0] * axis[0] + n[1] * axis[1] + n[2] * axis[2]));
    EXPECT_GT(n[0] * radial[0] + n[1] * radial[1] + n[2] * radial[2], 0.0);  // outwards
    EXPECT_LE(std::abs(d - kCylinderRadius), 0.5 * c.depth + 1e-9);
  }
  // And it is where the tip sphere touches the cylinder: the sphere's centre, on the
  // radial line of the contact, one tip radius (less the depth) outside the surface.
  const vpTranslationVector centre = tip_centre.getTranslationVector();
  vpTranslationVector radial;
  const double d = from_axis(fMc, centre, &radial);
  const vpTranslationVector nearest = centre - radial * (d - kCylinderRadius);
  const ContactPoint& c = r.contacts.front();
  const double from_tip = (c.point_f - nearest).frobeniusNorm();
  std::printf(
      "cylinder: %zu contacts, %.4f mm off the surface, normal %.1e off radial and %.1e along "
      "the axis; %.4f mm from the surface point nearest the tip's centre, %.4f mm deep\n",
      r.contacts.size(), 1e3 * off_surface, off_radial, along_axis, 1e3 * from_tip,
      1e3 * (pen_tool().shapes.back().radius - (d - kCylinderRadius)));
  EXPECT_LE(from_tip, 0.5 * c.depth + 1e-9);
  EXPECT_LT(off_surface, 1e-4);
  EXPECT_LT(off_radial, 1e-9);
  EXPECT_LT(along_axis, 1e-9);
}

TEST(Contact, APenetrationBeyondTheBoundIsReported) {
  // The pen teleported 5 mm into a plane: the step says so, and the depth is measured.
  DynamicWorld world;
  DynamicArm arm(world, barrett_wam_dynamics(), kWamPose);
  arm.attach_tool(pen_tool());
  add_surface_ahead(world, arm.fMt(), Surface::Plane, -0.005);
  arm.set_torque(gravity_compensation(arm));
  EXPECT_EQ(arm.step(), StepStatus::Penetration);
  EXPECT_GT(world.max_depth(), arm.params().max_penetration);
  EXPECT_EQ(to_string(StepStatus::Penetration), "Penetration");
}

TEST(Contact, TheSamePressGivesTheSameTrajectoryBitForBit) {
  for (Surface kind : {Surface::TiltedPlane, Surface::CylinderAside}) {
    const Press a = press(kind, 4.0, 0.3), b = press(kind, 4.0, 0.3);
    ASSERT_EQ(a.q.size(), b.q.size());
    for (std::size_t k = 0; k < a.q.size(); ++k)
      for (unsigned j = 0; j < a.q[k].size(); ++j) ASSERT_EQ(a.q[k][j], b.q[k][j]) << k;
    for (unsigned i = 0; i < 6; ++i) EXPECT_EQ(a.sensor_e[i], b.sensor_e[i]);
  }
}

TEST(Contact, TheSensorCallableGivesTheReadingInTheCommandedFrame) {
  const vpHomogeneousMatrix eMx(0.01, 0.02, 0.1, 0.1, -0.2, 0.3);
  vpColVector w, expected, reading;
  bool ok = false;
  press(Surface::Plane, 2.0, 0.3, 0.005, [&](const DynamicArm& arm) {
    ok = arm.wrench_sensor(eMx)(w);
    reading = arm.sensor_wrench_e();
    expected = change_wrench_frame(reading, eMx);
  });
  ASSERT_TRUE(ok);
  for (unsigned i = 0; i < 6; ++i) EXPECT_EQ(w[i], expected[i]);
  EXPECT_NEAR(reading[2], -2.0, 0.2);
}

TEST(DynamicWorld, SurfacesAndArmsAreCheckedByName) {
  DynamicWorld world;
  world.add_plane("table", vpHomogeneousMatrix(), 1, 1);
  EXPECT_THAT(error_of([&] {
                world.add_ball("table", {0, 0, 1}, 0.1);
              }),
              HasSubstr("'table' is already"));
  EXPECT_THAT(error_of([&] { world.add_plane("p", {}, 0, 1); }), HasSubstr("size_x 0"));
  EXPECT_THAT(error_of([&] { world.add_ball("b", {0, 0, 1}, -1); }), HasSubstr("radius"));
  EXPECT_THAT(error_of([&] { world.add_plane("f", {}, 1, 1, -0.5); }), HasSubstr("friction"));
  EXPECT_THAT(error_of([&] { world.add_plane("tool", {}, 1, 1); }), HasSubstr("'tool'"));
  EXPECT_THAT(error_of([&] { world.add_cylinder("table", {}, 0.1, 0.3); }),
              HasSubstr("'table' is already"));
  EXPECT_THAT(error_of([&] { world.add_cylinder("c", {}, 0, 0.3); }), HasSubstr("radius 0"));
  EXPECT_THAT(error_of([&] { world.add_cylinder("c", {}, 0.1, -0.3); }), HasSubstr("length -0.3"));
  EXPECT_THAT(error_of([&] { world.add_cylinder("c", {}, NAN, 0.3); }), HasSubstr("radius nan"));
  EXPECT_THAT(error_of([&] { world.add_cylinder("c", {}, 0.1, 0.3, -1); }), HasSubstr("friction"));
  vpHomogeneousMatrix skewed;
  skewed[0][1] = 0.2;
  EXPECT_THAT(error_of([&] { world.add_cylinder("c", skewed, 0.1, 0.3); }),
              HasSubstr("'c': fMc is not a pose"));
  vpHomogeneousMatrix mirrored;
  mirrored[2][2] = -1;
  EXPECT_THAT(error_of([&] { world.add_cylinder("c", mirrored, 0.1, 0.3); }),
              HasSubstr("fMc is not a pose"));
  vpHomogeneousMatrix lost;
  lost[1][3] = NAN;
  EXPECT_THAT(error_of([&] { world.add_cylinder("c", lost, 0.1, 0.3); }),
              HasSubstr("fMc is not finite"));
  EXPECT_EQ(world.surfaces(), std::vector<std::string>{"table"});
  world.add_cylinder("c", vpHomogeneousMatrix(0, 0, 0.5, 0.3, 0, 0), 0.1, 0.3);
  EXPECT_EQ(world.surfaces(), (std::vector<std::string>{"table", "c"}));
  DynamicsParams p;
  p.max_penetration = 0;
  EXPECT_THAT(error_of([&] { DynamicWorld{p}; }), HasSubstr("max_penetration"));
  {
    DynamicArm first(world, barrett_wam_dynamics(), kWamPose);
    EXPECT_THAT(error_of([&] { DynamicArm(world, kinova_jaco_dynamics()); }),
                HasSubstr("already has an arm"));
  }
  // The first arm left the world with its destruction: another can enter it.
  EXPECT_NO_THROW(DynamicArm(world, kinova_jaco_dynamics()));
}

TEST(PenTrace, TheTraceIsWhereTheTipTouchedThePlaneItWasDraggedOver) {
  // The pen pressed on a tilted plane with 2 N and dragged 5 cm at 5 cm/s by a Cartesian
  // spring on its tip (300 N/m, 30 N s/m, tangential), its orientation held by another
  // (5 N m/rad, 0.5 N m s/rad), after 0.3 s to land (the pen bounces on landing). The drag
  // is one stroke; every point of it lies on the plane, where the tip sphere touches it
  // (its centre minus its radius along the normal), and the stroke is little longer than
  // the straight line from its first point to its last.
  DynamicWorld world;
  DynamicArm arm(world, barrett_wam_dynamics(), kWamPose);
  arm.attach_tool(pen_tool());
  const vpHomogeneousMatrix fMt0 = arm.fMt();
  const vpTranslationVector n = add_surface_ahead(world, fMt0, Surface::TiltedPlane, 0.002);
  const vpHomogeneousMatrix fMs = fMt0 * vpHomogeneousMatrix(0, 0, 0.002, M_PI + 0.3, 0, 0);
  const vpRotationMatrix fRs = fMs.getRotationMatrix();
  const vpTranslationVector d(fRs[0][0], fRs[1][0], fRs[2][0]);  // x_s, in the plane
  const vpTranslationVector start = fMt0.getTranslationVector();
  const vpRotationMatrix R_d = fMt0.getRotationMatrix();
  const CollisionShape tip = pen_tool().shapes.back();
  PenTrace trace;
  std::vector<vpTranslationVector> touch;  // where the tip sphere meets the plane, per step
  std::vector<double> times;
  const vpColVector damping = column({2.0, 2.0, 1.0, 1.0, 0.2, 0.2, 0.05});
  for (int k = 0; k < 1600; ++k) {
    const double t = 0.001 * k;
    const vpHomogeneousMatrix fMt = arm.fMt();
    const vpColVector v = arm.fJt() * arm.qdot();
    const vpTranslationVector x = fMt.getTranslationVector();
    // The goal runs from 0.3 s to 1.3 s, 5 cm along d.
    const vpTranslationVector goal = start + d * (0.05 * std::clamp(t - 0.3, 0.0, 1.0));
    vpColVector F(6, 0.0);
    const vpThetaUVector err(R_d * fMt.getRotationMatrix().t());
    double along_n = 0;
    for (unsigned i = 0; i < 3; ++i) {
      F[i] = 300.0 * (goal[i] - x[i]) - 30.0 * v[i];
      along_n += F[i] * n[i];
      F[i + 3] = 5.0 * err[i] - 0.5 * v[i + 3];
    }
    // The spring's tangential part, and 2 N into the plane.
    for (unsigned i = 0; i < 3; ++i) F[i] -= (along_n + 2.0) * n[i];
    vpColVector tau = gravity_compensation(arm) + arm.fJt().t() * F;
    const vpColVector qd = arm.qdot();
    for (unsigned j = 0; j < arm.dof(); ++j) tau[j] -= damping[j] * qd[j];
    arm.set_torque(tau);
    ASSERT_NE(arm.step(), StepStatus::Penetration) << k;
    trace.record(world);
    const vpHomogeneousMatrix fMc = arm.fMe() * tip.pose;
    touch.push_back(fMc.getTranslationVector() - n * tip.radius);
    times.push_back(arm.time());
  }
  // The last stroke is the drag, from before it started to the end.
  ASSERT_FALSE(trace.strokes().empty());
  const auto [first, last] = trace.strokes().back();
  EXPECT_LT(trace.points()[first].time, 0.3);
  EXPECT_GT(trace.points()[last - 1].time, 1.3);
  ASSERT_GT(last - first, 50u);
  const vpTranslationVector o = fMs.getTranslationVector();
  double off_plane = 0, off_tip = 0;
  for (std::size_t i = first; i < last; ++i) {
    const TracePoint& p = trace.points()[i];
    EXPECT_EQ(p.surface, "table");
    const vpTranslationVector r = p.point_f - o;
    off_plane = std::max(off_plane, std::abs(r[0] * n[0] + r[1] * n[1] + r[2] * n[2]));
    const std::size_t k = static_cast<std::size_t>(
        std::lower_bound(times.begin(), times.end(), p.time - 1e-9) - times.begin());
    ASSERT_LT(k, touch.size());
    off_tip = std::max(off_tip, (p.point_f - touch[k]).frobeniusNorm());
  }
  double stroke = 0;
  for (std::size_t i = first + 1; i < last; ++i)
    stroke += (trace.points()[i].point_f - trace.points()[i - 1].point_f).frobeniusNorm();
  const double chord =
      (trace.points()[last - 1].point_f - trace.points()[first].point_f).frobeniusNorm();
  std::printf(
      "trace: %zu strokes, the drag %zu points and %.1f mm (%.1f mm end to end), "
      "%.3f mm off the plane, %.3f mm from the tip\n",
      trace.strokes().size(), last - first, 1e3 * stroke, 1e3 * chord, 1e3 * off_plane,
      1e3 * off_tip);
  EXPECT_LT(off_plane, 5e-4);
  EXPECT_LT(off_tip, 5e-4);
  EXPECT_GT(chord, 0.04);  // it was dragged some 5 cm
  EXPECT_LT(stroke, 1.3 * chord);
}

TEST(PenTrace, OnACylinderTheTraceFollowsTheTipAlongTheAxisAndAroundIt) {
  // The pen landed on the cylinder's top line from 2 mm and pressed with 2 N along the
  // inward normal (the radial direction at the tip sphere's centre, the spring's part along
  // it removed), then dragged 4 cm along the axis in 0.8 s and 0.4 rad round it (24 mm of
  // arc) in 0.8 s by a Cartesian spring on the tip sphere's centre (600 N/m, 40 N s/m,
  // tangential) and an orientation spring (5 N m/rad, 0.5 N m s/rad) that turns the pen
  // with the goal, square to the surface. The drag is one stroke; every point of it lies on
  // the cylinder, where the tip sphere touches it (its centre minus its radius along the
  // radial direction), and it covers both drags.
  DynamicWorld world;
  DynamicArm arm(world, barrett_wam_dynamics(), kWamPose);
  arm.attach_tool(pen_tool());
  const vpHomogeneousMatrix fMt0 = arm.fMt();
  const vpHomogeneousMatrix fMc = fMt0 * cylinder_in_pen_frame(0.002, 0.0);
  world.add_cylinder("cylinder", fMc, kCylinderRadius, kCylinderLength);
  const vpRotationMatrix R_d = fMt0.getRotationMatrix();
  const CollisionShape tip = pen_tool().shapes.back();
  PenTrace trace;
  std::vector<vpTranslationVector> touch;  // where the tip sphere meets the cylinder
  std::vector<double> times;
  const vpColVector damping = column({2.0, 2.0, 1.0, 1.0, 0.2, 0.2, 0.05});
  for (int k = 0; k < 2100; ++k) {
    const double t = 0.001 * k;
    const vpHomogeneousMatrix fMt = arm.fMt();
    const vpColVector v = arm.fJt() * arm.qdot();
    // The goal of the tip sphere's centre, a tip radius outside the surface in c: along
    // z_c, then round it from x_c, the pen's axis turned with it (the pen held square to
    // the surface, as round a bottle).
    const double along = 0.04 * std::clamp((t - 0.3) / 0.8, 0.0, 1.0);
    const double round = 0.4 * std::clamp((t - 1.1) / 0.8, 0.0, 1.0);
    const double rho = kCylinderRadius + tip.radius;
    const vpTranslationVector goal =
        fMc.getRotationMatrix() *
            vpTranslationVector(rho * std::cos(round), rho * std::sin(round), along) +
        fMc.getTranslationVector();
    const vpRotationMatrix R_goal = fMc.getRotationMatrix() *
                                    vpRotationMatrix(vpThetaUVector(0, 0, round)) *
                                    fMc.getRotationMatrix().t() * R_d;
    const vpTranslationVector x = (arm.fMe() * tip.pose).getTranslationVector();
    vpTranslationVector n;
    from_axis(fMc, x, &n);
    vpColVector F(6, 0.0);
    const vpThetaUVector err(R_goal * fMt.getRotationMatrix().t());
    double along_n = 0;
    for (unsigned i = 0; i < 3; ++i) {
      F[i] = 600.0 * (goal[i] - x[i]) - 40.0 * v[i];
      along_n += F[i] * n[i];
      F[i + 3] = 5.0 * err[i] - 0.5 * v[i + 3];
    }
    for (unsigned i = 0; i < 3; ++i) F[i] -= (along_n + 2.0) * n[i];
    vpColVector tau = gravity_compensation(arm) + arm.fJt().t() * F;
    const vpColVector qd = arm.qdot();
    for (unsigned j = 0; j < arm.dof(); ++j) tau[j] -= damping[j] * qd[j];
    arm.set_torque(tau);
    ASSERT_NE(arm.step(), StepStatus::Penetration) << k;
    trace.record(world);
    const vpTranslationVector centre = (arm.fMe() * tip.pose).getTranslationVector();
    vpTranslationVector radial;
    from_axis(fMc, centre, &radial);
    touch.push_back(centre - radial * tip.radius);
    times.push_back(arm.time());
  }
  ASSERT_FALSE(trace.strokes().empty());
  const auto [first, last] = trace.strokes().back();
  EXPECT_LT(trace.points()[first].time, 0.3);
  EXPECT_GT(trace.points()[last - 1].time, 1.9);
  ASSERT_GT(last - first, 50u);
  const vpHomogeneousMatrix cMf = fMc.inverse();
  double off_surface = 0, off_tip = 0, z_min = 1, z_max = -1, a_min = 1, a_max = -1;
  for (std::size_t i = first; i < last; ++i) {
    const TracePoint& p = trace.points()[i];
    EXPECT_EQ(p.surface, "cylinder");
    off_surface = std::max(off_surface, std::abs(from_axis(fMc, p.point_f) - kCylinderRadius));
    const std::size_t k = static_cast<std::size_t>(
        std::lower_bound(times.begin(), times.end(), p.time - 1e-9) - times.begin());
    ASSERT_LT(k, touch.size());
    off_tip = std::max(off_tip, (p.point_f - touch[k]).frobeniusNorm());
    const vpTranslationVector p_c =
        cMf.getRotationMatrix() * p.point_f + cMf.getTranslationVector();
    z_min = std::min(z_min, p_c[2]), z_max = std::max(z_max, p_c[2]);
    const double a = std::atan2(p_c[1], p_c[0]);
    a_min = std::min(a_min, a), a_max = std::max(a_max, a);
  }
  double stroke = 0;
  for (std::size_t i = first + 1; i < last; ++i)
    stroke += (trace.points()[i].point_f - trace.points()[i - 1].point_f).frobeniusNorm();
  std::printf(
      "cylinder trace: %zu strokes, the drag %zu points and %.1f mm, %.1f mm along the axis and "
      "%.3f rad round it, %.3f mm off the surface, %.3f mm from the tip\n",
      trace.strokes().size(), last - first, 1e3 * stroke, 1e3 * (z_max - z_min), a_max - a_min,
      1e3 * off_surface, 1e3 * off_tip);
  EXPECT_LT(off_surface, 2e-4);
  EXPECT_LT(off_tip, 5e-4);
  EXPECT_GT(z_max - z_min, 0.03);  // dragged some 4 cm along the axis
  EXPECT_GT(a_max - a_min, 0.3);   // and 0.4 rad round it
}

TEST(PenTrace, NoContactNoPointAndABadSpacingIsNamed) {
  DynamicWorld world;
  DynamicArm arm(world, barrett_wam_dynamics(), kWamPose);
  arm.attach_tool(pen_tool());
  PenTrace trace;
  arm.set_torque(gravity_compensation(arm));
  arm.step();
  EXPECT_FALSE(trace.record(world));
  EXPECT_FALSE(tool_contact(world).has_value());
  EXPECT_EQ(trace.length(), 0.0);
  EXPECT_THAT(error_of([] { PenTrace(-1.0); }), HasSubstr("spacing"));
}
