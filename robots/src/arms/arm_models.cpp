#include <vistask/robots/arms/arm_models.hpp>

#include <cmath>

#include <visp3/core/vpMath.h>
#include <visp3/core/vpRotationMatrix.h>
#include <visp3/core/vpRxyzVector.h>
#include <visp3/core/vpTranslationVector.h>

namespace vistask::robots {

namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

// Source: Barrett Technology, "WAM Arm - User's Manual", document D1001, version AH.00
// (2008), section 9.2: Table 5 "7-DOF WAM frame parameters" (Spong-Hutchinson-Vidyasagar
// DH, i.e. standard distal DH, metres and radians) and Table 6 "Joint Limits". Frame 7 is
// the tool plate (d7 = 0.06 m); a tool is added by the user as flange_Me.
// Joint speed limits are not in that manual; 1.5 rad/s for joints 1-4 and 2.5 rad/s for
// the wrist (joints 5-7) are simulation choices of vistask, of the order of the speeds
// Barrett's controllers allow.
DhKinematics barrett_wam() {
  // clang-format off
  //                  a       alpha      d     offset  q_min   q_max  qdot_max
  std::vector<DhJoint> joints{
      {0.0,    -kPi / 2, 0.0,  0.0, -2.6,  2.6,  1.5},
      {0.0,     kPi / 2, 0.0,  0.0, -2.0,  2.0,  1.5},
      {0.045,  -kPi / 2, 0.55, 0.0, -2.8,  2.8,  1.5},
      {-0.045,  kPi / 2, 0.0,  0.0, -0.9,  3.1,  1.5},
      {0.0,    -kPi / 2, 0.3,  0.0, -4.76, 1.24, 2.5},
      {0.0,     kPi / 2, 0.0,  0.0, -1.6,  1.6,  2.5},
      {0.0,     0.0,     0.06, 0.0, -3.0,  3.0,  2.5},
  };
  // clang-format on
  return DhKinematics("barrett_wam", std::move(joints));
}

// Source: Kinova, "DH Parameters of Jaco" (version 1.0.8, July 25 2013) and its JACO2
// counterpart, as transcribed in Peter Corke's Robotics Toolbox (models/DH/Jaco) and in
// the JACO2 constants of wpi_jaco_wrapper (jaco_kinematics.h). Model: JACO2 6 DOF with
// the curved (non-spherical) wrist, product code j2n6s300, whose two wrist bends are
// 2*aa = 60 deg. Lengths: D1 = 0.2755, D2 = 0.4100, D3 = 0.2073, D4 = D5 = 0.0741,
// D6 = 0.1600, e2 = 0.0098 m. Kinova's table (alpha, a, d, theta):
//   1: pi/2, 0,  D1,   -q1          4: 2aa, 0, -d4b, q4
//   2: pi,   D2, 0,    q2 - pi/2    5: 2aa, 0, -d5b, q5 - pi
//   3: pi/2, 0,  -e2,  q3 + pi/2    6: pi,  0, -d6b, q6 + 100 deg
// with d4b = D3 + sa/s2a D4, d5b = sa/s2a (D4 + D5), d6b = sa/s2a D5 + D6.
// Joint 1 turns the other way (theta1 = -q1); since Rz(-q) = Rx(pi) Rz(q) Rx(pi), the
// same chain is fM0 = Rx(pi) and row 1 = (alpha -pi/2, a 0, d -D1, theta q1), so q are
// exactly Kinova's actuator angles.
// Joint limits: Kinova's kinova-ros description of j2n6s300 (kinova_description/urdf):
// joints 1, 4, 5, 6 continuous, limited to +-2 pi; joint 2 within +-2.35 rad and joint 3
// within +-2.65 rad of the 180 deg actuator position. Joint speed limits: the maximum
// speeds of the kinova-ros README, 36 deg/s for joints 1-3 and 48 deg/s for joints 4-6.
DhKinematics kinova_jaco() {
  const double D1 = 0.2755, D2 = 0.4100, D3 = 0.2073, D4 = 0.0741, D5 = 0.0741, D6 = 0.1600;
  const double e2 = 0.0098;
  const double aa = kPi / 6.0;
  const double sa = std::sin(aa), s2a = std::sin(2.0 * aa);
  const double d4b = D3 + sa / s2a * D4;
  const double d5b = sa / s2a * D4 + sa / s2a * D5;
  const double d6b = sa / s2a * D5 + D6;
  const double big = vpMath::rad(36.0), small = vpMath::rad(48.0);
  const double turn = 2.0 * kPi;
  // clang-format off
  //                  a    alpha     d     offset              q_min        q_max       qdot_max
  std::vector<DhJoint> joints{
      {0.0, -kPi / 2, -D1,  0.0,               -turn,       turn,       big},
      {D2,   kPi,      0.0, -kPi / 2,          kPi - 2.35,  kPi + 2.35, big},
      {0.0,  kPi / 2, -e2,   kPi / 2,          kPi - 2.65,  kPi + 2.65, big},
      {0.0,  2 * aa,  -d4b,  0.0,              -turn,       turn,       small},
      {0.0,  2 * aa,  -d5b, -kPi,              -turn,       turn,       small},
      {0.0,  kPi,     -d6b,  vpMath::rad(100), -turn,       turn,       small},
  };
  // clang-format on
  vpHomogeneousMatrix fM0(vpTranslationVector(0, 0, 0), vpRotationMatrix(vpRxyzVector(kPi, 0, 0)));
  return DhKinematics("kinova_jaco2_j2n6s300", std::move(joints), fM0);
}

std::shared_ptr<const ArmKinematics> viper850() {
  return std::make_shared<const Viper850Kinematics>();
}

}  // namespace vistask::robots
