#include <vistask/robots/dynamics/arm_dynamics_model.hpp>

#include <algorithm>
#include <cmath>
#include <string>

#include <visp3/core/vpRotationMatrix.h>
#include <visp3/robot/vpViper850.h>

#include <vistask/core/error.hpp>
#include <vistask/robots/arms/arm_models.hpp>

namespace vistask::robots {

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string link_name(std::size_t i) {
  return "link " + std::to_string(i + 1);
}

bool finite(const vpMatrix& m) {
  for (unsigned r = 0; r < m.getRows(); ++r)
    for (unsigned c = 0; c < m.getCols(); ++c)
      if (!std::isfinite(m[r][c])) return false;
  return true;
}

vpMatrix symmetric(double xx, double xy, double xz, double yy, double yz, double zz) {
  vpMatrix I(3, 3);
  I[0][0] = xx;
  I[0][1] = I[1][0] = xy;
  I[0][2] = I[2][0] = xz;
  I[1][1] = yy;
  I[1][2] = I[2][1] = yz;
  I[2][2] = zz;
  return I;
}

LinkInertia link(double mass, double cx, double cy, double cz, const vpMatrix& inertia) {
  LinkInertia l;
  l.mass = mass;
  l.com = vpTranslationVector(cx, cy, cz);
  l.inertia = inertia;
  return l;
}

vpColVector column(std::initializer_list<double> values) {
  vpColVector v(static_cast<unsigned>(values.size()));
  unsigned i = 0;
  for (double x : values) v[i++] = x;
  return v;
}

// Cylinders between the origins of consecutive DH frames, in the frame of the link.
std::vector<LinkInertia> cylinder_links(const DhKinematics& arm, const std::vector<double>& masses,
                                        double radius) {
  std::vector<LinkInertia> links;
  for (unsigned i = 0; i < arm.dof(); ++i) {
    // Link i+1 moves with frame i+1; the previous origin is (i)M(i+1)^-1's translation.
    const vpHomogeneousMatrix iMi1 = arm.link_transform(i, 0.0);
    const vpTranslationVector previous = iMi1.inverse().getTranslationVector();
    vpTranslationVector to(0, 0, 0);
    if (i + 1 == arm.dof()) to = arm.flange_Me().getTranslationVector();
    links.push_back(uniform_cylinder(masses[i], radius, previous, to));
  }
  return links;
}

}  // namespace

void LinkInertia::validate(const std::string& owner) const {
  if (!(mass > 0.0) || !std::isfinite(mass))
    throw Error(owner + ": mass must be finite and > 0 (got " + std::to_string(mass) + ")");
  if (!std::isfinite(com[0]) || !std::isfinite(com[1]) || !std::isfinite(com[2]))
    throw Error(owner + ": centre of mass is not finite");
  if (inertia.getRows() != 3 || inertia.getCols() != 3 || !finite(inertia))
    throw Error(owner + ": inertia must be a finite 3x3 matrix");
  for (unsigned r = 0; r < 3; ++r)
    for (unsigned c = 0; c < r; ++c)
      if (std::abs(inertia[r][c] - inertia[c][r]) > 1e-12)
        throw Error(owner + ": inertia is not symmetric");
  vpColVector moments;
  vpMatrix axes;
  vpMatrix(inertia).eigenValues(moments, axes);
  const double a = moments[0], b = moments[1], c = moments[2];
  if (!(std::min({a, b, c}) > 0.0))
    throw Error(owner + ": inertia is not positive definite (smallest principal moment " +
                std::to_string(std::min({a, b, c})) + " kg m^2)");
  const double slack = 1e-9 * (a + b + c);
  if (a + b < c - slack || b + c < a - slack || a + c < b - slack)
    throw Error(owner + ": principal moments " + std::to_string(a) + ", " + std::to_string(b) +
                ", " + std::to_string(c) + " kg m^2 violate the triangle inequality");
}

void ArmDynamicsModel::validate() const {
  const unsigned n = kinematics.dof();
  const auto size_error = [&](const std::string& what, std::size_t got) {
    throw Error(kinematics.name() + ": " + what + " has " + std::to_string(got) + " entries for " +
                std::to_string(n) + " joints");
  };
  if (links.size() != n) size_error("links", links.size());
  if (tau_max.size() != n) size_error("tau_max", tau_max.size());
  if (viscous_friction.size() != n) size_error("viscous_friction", viscous_friction.size());
  if (coulomb_friction.size() != n) size_error("coulomb_friction", coulomb_friction.size());
  for (std::size_t i = 0; i < links.size(); ++i)
    links[i].validate(kinematics.name() + " " + link_name(i));
  for (unsigned j = 0; j < n; ++j) {
    const std::string name = kinematics.name() + " joint " + std::to_string(j + 1);
    if (!(tau_max[j] > 0.0) || !std::isfinite(tau_max[j]))
      throw Error(name + ": tau_max must be finite and > 0 (got " + std::to_string(tau_max[j]) +
                  ")");
    if (!(viscous_friction[j] >= 0.0) || !std::isfinite(viscous_friction[j]))
      throw Error(name + ": viscous_friction must be finite and >= 0 (got " +
                  std::to_string(viscous_friction[j]) + ")");
    if (!(coulomb_friction[j] >= 0.0) || !std::isfinite(coulomb_friction[j]))
      throw Error(name + ": coulomb_friction must be finite and >= 0 (got " +
                  std::to_string(coulomb_friction[j]) + ")");
  }
}

double ArmDynamicsModel::total_mass() const {
  double m = 0.0;
  for (const LinkInertia& l : links) m += l.mass;
  return m;
}

LinkInertia uniform_box(double mass, const vpTranslationVector& size,
                        const vpTranslationVector& centre) {
  const double x = size[0], y = size[1], z = size[2];
  LinkInertia l;
  l.mass = mass;
  l.com = centre;
  l.inertia = vpMatrix(3, 3, 0.0);
  l.inertia[0][0] = mass * (y * y + z * z) / 12.0;
  l.inertia[1][1] = mass * (x * x + z * z) / 12.0;
  l.inertia[2][2] = mass * (x * x + y * y) / 12.0;
  return l;
}

LinkInertia uniform_cylinder(double mass, double radius, const vpTranslationVector& from,
                             const vpTranslationVector& to) {
  if (!(mass > 0.0) || !(radius > 0.0))
    throw Error("uniform_cylinder: mass and radius must be > 0 (got " + std::to_string(mass) +
                " kg, " + std::to_string(radius) + " m)");
  LinkInertia l;
  l.mass = mass;
  l.com = (from + to) * 0.5;
  const vpTranslationVector axis = to - from;
  const double length = axis.frobeniusNorm();
  if (length < radius) {
    const double moment = 0.4 * mass * radius * radius;
    l.inertia = symmetric(moment, 0, 0, moment, 0, moment);
    return l;
  }
  const double along = 0.5 * mass * radius * radius;
  const double across = mass * (3.0 * radius * radius + length * length) / 12.0;
  // I = across (1 - u u^T) + along u u^T.
  const vpTranslationVector u = axis / length;
  l.inertia.resize(3, 3);
  for (unsigned r = 0; r < 3; ++r)
    for (unsigned c = 0; c < 3; ++c)
      l.inertia[r][c] = (r == c ? across : 0.0) + (along - across) * u[r] * u[c];
  return l;
}

// Barrett's "WAM Inertial Specifications" (September 2008), as libbarrett's wam7w.conf
// gives them: per link the mass [kg], the centre of mass [m] and the inertia about it
// [kg m^2], in the frame of that link's DH frame i (Barrett's D1001 frames, which are
// barrett_wam()'s). Torque limits: the control_signal_limit of that configuration's joint
// controllers (25, 20, 15, 15, 5, 5, 5 N m) plus the largest gravity torque over the joint's
// range (0, 28.1, 6.6, 5.2, 0.15, 0.14, 0 N m: libbarrett adds gravity compensation after
// limiting the controller's output), rounded up. Viscous friction: none published; 0.1 N m s/rad on
// joints 1-4 and 0.01 on the wrist are simulation choices of the order of cable-drive damping.
ArmDynamicsModel barrett_wam_dynamics() {
  ArmDynamicsModel m{barrett_wam(), {}, {}, {}, {}, {}};
  m.links = {
      link(10.7677, -4.43e-3, 121.89e-3, -0.66e-3,
           symmetric(134880.33e-6, -2130.41e-6, -124.85e-6, 113283.69e-6, 685.55e-6, 90463.30e-6)),
      link(3.8749, -2.37e-3, 31.06e-3, 15.42e-3,
           symmetric(21409.58e-6, 271.72e-6, 24.61e-6, 13778.75e-6, -1819.20e-6, 15589.06e-6)),
      link(1.8023, -38.26e-3, 207.51e-3, 0.03e-3,
           symmetric(59110.77e-6, -2496.12e-6, 7.38e-6, 3245.50e-6, -17.67e-6, 59270.43e-6)),
      link(2.17266212, 0.00553408, 0.00006822, 0.11927695,
           symmetric(0.01067491, 0.00004503, -0.00135557, 0.01058659, -0.00011002, 0.00282036)),
      link(0.35655692, 0.00005483, 0.02886286, 0.00148493,
           symmetric(0.00037112, -0.00000008, -0.00000003, 0.00019434, -0.00001613, 0.00038209)),
      link(0.40915886, -0.00005923, -0.01686123, 0.02419052,
           symmetric(0.00054889, 0.00000019, -0.00000010, 0.00023846, -0.00004430, 0.00045133)),
      link(0.07548270, 0.00014836, 0.00007252, -0.00335185,
           symmetric(0.00003911, 0.00000019, 0.0, 0.00003877, 0.0, 0.00007614)),
  };
  m.tau_max = column({25, 50, 25, 25, 6, 6, 5});
  m.viscous_friction = column({0.1, 0.1, 0.1, 0.1, 0.01, 0.01, 0.01});
  m.coulomb_friction = column({0, 0, 0, 0, 0, 0, 0});
  m.source =
      "Barrett WAM Inertial Specifications (Sept. 2008) via libbarrett wam7w.conf; torque "
      "limits its control_signal_limit plus the largest gravity torque; viscous friction a "
      "vistask choice";
  m.validate();
  return m;
}

ArmDynamicsModel kinova_jaco_dynamics() {
  ArmDynamicsModel m{kinova_jaco(), {}, {}, {}, {}, {}};
  // kinova-ros j2n6s300: shoulder 0.7477, arm 0.99, forearm 0.6763, wrist 1 and 2 0.1785
  // each, hand 0.727 kg plus three fingers of 2 x 0.01 kg.
  m.links = cylinder_links(m.kinematics, {0.7477, 0.99, 0.6763, 0.1785, 0.1785, 0.787}, 0.04);
  m.tau_max = column({30.5, 30.5, 30.5, 6.8, 6.8, 6.8});
  m.viscous_friction = column({0.05, 0.05, 0.05, 0.01, 0.01, 0.01});
  m.coulomb_friction = column({0, 0, 0, 0, 0, 0});
  m.source =
      "link masses of Kinova's j2n6s300 description (kinova-ros); uniform cylinders of radius "
      "0.04 m between the DH origins; torque limits the KA-75+ and KA-58 peak torques; "
      "viscous friction a vistask choice";
  m.validate();
  return m;
}

DhKinematics viper850_dh() {
  // vpViper's table (the ViSP documentation of vpViper), with vpViper850's lengths:
  // a1 0.075, d1 0.335, a2 0.365, a3 0.090, d4 0.405, d6 0.1816 m (flange at the tool
  // changer). Joint limits and speed as Viper850Kinematics.
  const vpViper850 visp;
  const vpColVector lo = visp.getJointMin(), hi = visp.getJointMax();
  const double a1 = 0.075, d1 = 0.335, a2 = 0.365, a3 = 0.090, d4 = 0.405, d6 = 0.1816;
  // clang-format off
  //                    a    alpha     d    offset
  std::vector<DhJoint> joints{
      {a1,  -kPi / 2, d1,  0.0,  lo[0], hi[0], 2.0},
      {a2,   0.0,     0.0, 0.0,  lo[1], hi[1], 2.0},
      {a3,  -kPi / 2, 0.0, -kPi, lo[2], hi[2], 2.0},
      {0.0,  kPi / 2, d4,  0.0,  lo[3], hi[3], 2.0},
      {0.0, -kPi / 2, 0.0, 0.0,  lo[4], hi[4], 2.0},
      {0.0,  0.0,     0.0, -kPi, lo[5], hi[5], 2.0},
  };
  // clang-format on
  const vpHomogeneousMatrix flange_Me(0, 0, d6, 0, 0, 0);
  return DhKinematics("viper850", std::move(joints), vpHomogeneousMatrix(), flange_Me);
}

ArmDynamicsModel viper850_dynamics() {
  ArmDynamicsModel m{viper850_dh(), {}, {}, {}, {}, {}};
  m.links = cylinder_links(m.kinematics, {8.0, 6.0, 4.0, 2.5, 1.0, 0.5}, 0.06);
  m.tau_max = column({150, 150, 80, 20, 20, 10});
  m.viscous_friction = column({1.0, 1.0, 0.5, 0.1, 0.1, 0.05});
  m.coulomb_friction = column({0, 0, 0, 0, 0, 0});
  m.source =
      "Adept's 28 kg total, 22 kg spread over the moving links (8, 6, 4, 2.5, 1, 0.5 kg) as "
      "uniform cylinders of radius 0.06 m between the DH origins; torque limits and viscous "
      "friction vistask choices (the torque limits at least twice the largest gravity torque)";
  m.validate();
  return m;
}

}  // namespace vistask::robots
