#include <vistask/robots/dynamics/urdf_model.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <tinyxml2.h>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <vistask/core/error.hpp>

namespace vistask::robots {

namespace {

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Vector3d;

// ---- conversions ----

Isometry3d to_eigen(const vpHomogeneousMatrix& M) {
  Isometry3d T = Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) T.linear()(r, c) = M[r][c];
    T.translation()[r] = M[r][3];
  }
  return T;
}

vpHomogeneousMatrix to_visp(const Isometry3d& T) {
  vpHomogeneousMatrix M;
  for (unsigned r = 0; r < 3; ++r) {
    for (unsigned c = 0; c < 3; ++c) M[r][c] = T.linear()(r, c);
    M[r][3] = T.translation()[r];
  }
  return M;
}

// URDF's rpy: R = Rz(yaw) Ry(pitch) Rx(roll), fixed axes.
Matrix3d rpy_to_rotation(const Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy[2], Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy[1], Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy[0], Vector3d::UnitX()))
      .toRotationMatrix();
}

Vector3d rotation_to_rpy(const Matrix3d& R) {
  const double cos_pitch = std::hypot(R(0, 0), R(1, 0));
  const double pitch = std::atan2(-R(2, 0), cos_pitch);
  if (cos_pitch < 1e-10) {
    // Gimbal lock: only yaw -+ roll is defined; put it all in yaw.
    const double yaw = std::atan2(-R(0, 1), R(1, 1));
    return Vector3d(0.0, pitch, yaw);
  }
  return Vector3d(std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0)));
}

// ---- reading ----

struct Inertial {
  double mass{0.0};
  Isometry3d origin{Isometry3d::Identity()};  // the centre-of-mass frame in the link frame
  Matrix3d inertia{Matrix3d::Zero()};         // about the centre of mass, its frame's axes
};

struct Link {
  std::string name;
  int line{0};
  std::optional<Inertial> inertial;
  int parent_joint{-1};
  std::vector<int> child_joints;
};

struct Joint {
  std::string name;
  std::string type;
  int parent{-1};
  int child{-1};
  Isometry3d origin{Isometry3d::Identity()};
  Vector3d axis{Vector3d::UnitX()};  // URDF's default
  double lower{0.0}, upper{0.0}, effort{0.0}, velocity{0.0};
  double damping{0.0}, friction{0.0};
};

class Reader {
 public:
  explicit Reader(std::string path) : path_(std::move(path)) {}

  [[noreturn]] void fail(const std::string& what) const { throw Error(path_ + ": " + what); }
  [[noreturn]] void fail(int line, const std::string& what) const {
    throw Error(path_ + ":" + std::to_string(line) + ": " + what);
  }
  [[noreturn]] void fail(const tinyxml2::XMLElement* e, const std::string& what) const {
    fail(e->GetLineNum(), what);
  }

  std::vector<double> numbers(const tinyxml2::XMLElement* e, const char* attribute,
                              std::size_t count, const std::string& owner) const {
    const char* text = e->Attribute(attribute);
    if (!text) fail(e, owner + ": <" + e->Name() + "> has no " + attribute + " attribute");
    std::vector<double> values;
    const char* p = text;
    while (true) {
      while (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r') ++p;
      if (*p == '\0') break;
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(p, &end);
      if (end == p || errno == ERANGE || !std::isfinite(v)) {
        values.clear();
        break;
      }
      values.push_back(v);
      p = end;
    }
    if (values.size() != count)
      fail(e, owner + ": <" + e->Name() + " " + attribute + "=\"" + text + "\"> is not " +
                  std::to_string(count) + (count == 1 ? " finite number" : " finite numbers"));
    return values;
  }

  double number(const tinyxml2::XMLElement* e, const char* attribute,
                const std::string& owner) const {
    return numbers(e, attribute, 1, owner)[0];
  }

  std::optional<double> optional_number(const tinyxml2::XMLElement* e, const char* attribute,
                                        const std::string& owner) const {
    if (!e->Attribute(attribute)) return std::nullopt;
    return number(e, attribute, owner);
  }

  Isometry3d origin(const tinyxml2::XMLElement* parent, const std::string& owner) const {
    Isometry3d T = Isometry3d::Identity();
    const tinyxml2::XMLElement* o = parent->FirstChildElement("origin");
    if (!o) return T;
    if (o->Attribute("xyz")) {
      const std::vector<double> xyz = numbers(o, "xyz", 3, owner);
      T.translation() = Vector3d(xyz[0], xyz[1], xyz[2]);
    }
    if (o->Attribute("rpy")) {
      const std::vector<double> rpy = numbers(o, "rpy", 3, owner);
      T.linear() = rpy_to_rotation(Vector3d(rpy[0], rpy[1], rpy[2]));
    }
    return T;
  }

  const tinyxml2::XMLElement* child(const tinyxml2::XMLElement* e, const char* name,
                                    const std::string& owner) const {
    const tinyxml2::XMLElement* c = e->FirstChildElement(name);
    if (!c) fail(e, owner + " has no <" + name + ">");
    return c;
  }

  std::string attribute(const tinyxml2::XMLElement* e, const char* name,
                        const std::string& owner) const {
    const char* v = e->Attribute(name);
    if (!v || !*v) fail(e, owner + ": <" + e->Name() + "> has no " + name + " attribute");
    return v;
  }

  Inertial inertial(const tinyxml2::XMLElement* e, const std::string& owner) const {
    Inertial in;
    in.origin = origin(e, owner);
    const tinyxml2::XMLElement* mass = child(e, "mass", owner + "'s <inertial>");
    in.mass = number(mass, "value", owner);
    if (!(in.mass > 0.0)) fail(mass, owner + ": mass " + format_value(in.mass) + " kg is not > 0");
    const tinyxml2::XMLElement* I = child(e, "inertia", owner + "'s <inertial>");
    const double xx = number(I, "ixx", owner), xy = number(I, "ixy", owner),
                 xz = number(I, "ixz", owner), yy = number(I, "iyy", owner),
                 yz = number(I, "iyz", owner), zz = number(I, "izz", owner);
    in.inertia << xx, xy, xz, xy, yy, yz, xz, yz, zz;
    const Eigen::SelfAdjointEigenSolver<Matrix3d> eig(in.inertia);
    if (!(eig.eigenvalues().minCoeff() > 0.0))
      fail(I, owner + ": inertia is not positive definite (smallest principal moment " +
                  format_value(eig.eigenvalues().minCoeff()) + " kg m^2)");
    return in;
  }

  void read_document(tinyxml2::XMLDocument& doc) const {
    std::error_code ec;
    if (!std::filesystem::exists(path_, ec)) fail("no such file");
    if (std::filesystem::is_directory(path_, ec)) fail("is a directory, not a URDF file");
    std::ifstream in(path_, std::ios::binary);
    if (!in) fail("cannot be opened for reading");
    std::ostringstream text;
    text << in.rdbuf();
    const std::string s = text.str();
    if (doc.Parse(s.c_str(), s.size()) != tinyxml2::XML_SUCCESS) {
      const char* detail = doc.ErrorStr();
      throw Error(path_ + ":" + std::to_string(doc.ErrorLineNum()) +
                  ": not a well-formed XML file (" + (detail ? detail : "?") + ")");
    }
  }

 private:
  std::string path_;
};

// Lumped mass properties, in the frame f.
struct Lump {
  double mass{0.0};
  int parts{0};
  Vector3d moment{Vector3d::Zero()};  // sum of m c
  // sum of the inertias about the origin of f, in f's axes
  Matrix3d inertia_origin{Matrix3d::Zero()};

  void add(double m, const Vector3d& c, const Matrix3d& I_c) {
    mass += m;
    ++parts;
    moment += m * c;
    inertia_origin += I_c + m * (c.squaredNorm() * Matrix3d::Identity() - c * c.transpose());
  }
  Vector3d com() const { return moment / mass; }
  Matrix3d inertia_com() const {
    const Vector3d c = com();
    return inertia_origin - mass * (c.squaredNorm() * Matrix3d::Identity() - c * c.transpose());
  }
};

double signed_angle(const Vector3d& from, const Vector3d& to, const Vector3d& about) {
  return std::atan2(from.cross(to).dot(about), from.dot(to));
}

// ---- writing ----

std::string num(double x) {
  if (std::abs(x) < 1e-12) return "0";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.12g", x);
  return buf;
}

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string comment_text(std::string s) {
  // "--" may not appear inside an XML comment.
  for (std::size_t i = s.find("--"); i != std::string::npos; i = s.find("--", i))
    s.insert(i + 1, " ");
  return s;
}

std::string origin_element(const Isometry3d& T) {
  const Vector3d t = T.translation();
  const Vector3d rpy = rotation_to_rpy(T.linear());
  return "<origin xyz=\"" + num(t[0]) + " " + num(t[1]) + " " + num(t[2]) + "\" rpy=\"" +
         num(rpy[0]) + " " + num(rpy[1]) + " " + num(rpy[2]) + "\"/>";
}

}  // namespace

void UrdfLoadOptions::validate() const {
  if (!(parallel_tolerance >= 1e-12 && parallel_tolerance < 0.1))
    throw Error("UrdfLoadOptions::parallel_tolerance must be in [1e-12, 0.1) rad (got " +
                format_value(parallel_tolerance) + ")");
}

ArmDynamicsModel load_urdf_model(const std::string& path, const UrdfLoadOptions& options) {
  options.validate();
  const Reader rd(path);
  tinyxml2::XMLDocument doc;
  rd.read_document(doc);
  const tinyxml2::XMLElement* robot = doc.RootElement();
  if (!robot) rd.fail("no <robot> element (the document is empty)");
  if (std::string(robot->Name()) != "robot")
    rd.fail(robot, "no <robot> element (the root element is <" + std::string(robot->Name()) + ">)");
  const std::string robot_name = rd.attribute(robot, "name", "<robot>");

  // Links and joints, by name.
  std::vector<Link> links;
  std::map<std::string, int> link_index;
  for (const tinyxml2::XMLElement* e = robot->FirstChildElement("link"); e;
       e = e->NextSiblingElement("link")) {
    Link l;
    l.name = rd.attribute(e, "name", "<link>");
    l.line = e->GetLineNum();
    const std::string owner = "link \"" + l.name + "\"";
    if (link_index.count(l.name)) rd.fail(e, owner + " is defined twice");
    if (const tinyxml2::XMLElement* in = e->FirstChildElement("inertial"))
      l.inertial = rd.inertial(in, owner);
    link_index[l.name] = static_cast<int>(links.size());
    links.push_back(std::move(l));
  }
  if (links.empty()) rd.fail(robot, "<robot name=\"" + robot_name + "\"> has no <link>");

  std::vector<Joint> joints;
  std::vector<const tinyxml2::XMLElement*> joint_elements;
  std::map<std::string, int> joint_names;
  for (const tinyxml2::XMLElement* e = robot->FirstChildElement("joint"); e;
       e = e->NextSiblingElement("joint")) {
    Joint j;
    j.name = rd.attribute(e, "name", "<joint>");
    const std::string owner = "joint \"" + j.name + "\"";
    if (joint_names.count(j.name)) rd.fail(e, owner + " is defined twice");
    j.type = rd.attribute(e, "type", owner);
    if (j.type != "revolute" && j.type != "fixed") {
      const std::string why =
          j.type == "continuous"
              ? " (a joint without position limits; give it type revolute and a <limit>)"
              : std::string(j.type == "prismatic" || j.type == "floating" || j.type == "planar"
                                ? ""
                                : " (not a URDF joint type)");
      rd.fail(e, owner + " is of type \"" + j.type + "\"" + why +
                     ": only revolute and fixed joints are supported");
    }
    if (const tinyxml2::XMLElement* m = e->FirstChildElement("mimic"))
      rd.fail(m, owner + " mimics another joint: mimic joints are not supported");
    const auto link_of = [&](const char* role) {
      const tinyxml2::XMLElement* r = rd.child(e, role, owner);
      const std::string name = rd.attribute(r, "link", owner);
      const auto it = link_index.find(name);
      if (it == link_index.end())
        rd.fail(r, owner + ": its " + role + " link \"" + name + "\" is not defined");
      return it->second;
    };
    j.parent = link_of("parent");
    j.child = link_of("child");
    if (j.parent == j.child)
      rd.fail(e, owner + " joins link \"" + links[j.parent].name + "\" to itself");
    j.origin = rd.origin(e, owner);
    if (j.type == "revolute") {
      if (const tinyxml2::XMLElement* a = e->FirstChildElement("axis")) {
        const std::vector<double> xyz = rd.numbers(a, "xyz", 3, owner);
        j.axis = Vector3d(xyz[0], xyz[1], xyz[2]);
        if (!(j.axis.norm() > 1e-12)) rd.fail(a, owner + ": its axis is the zero vector");
        j.axis.normalize();
      }
      const tinyxml2::XMLElement* lim = e->FirstChildElement("limit");
      if (!lim)
        rd.fail(e, owner +
                       " has no <limit> (a revolute joint needs lower, upper, effort and "
                       "velocity)");
      for (const char* a : {"lower", "upper", "effort", "velocity"})
        if (!lim->Attribute(a)) rd.fail(lim, owner + ": <limit> has no " + a + " attribute");
      j.lower = rd.number(lim, "lower", owner);
      j.upper = rd.number(lim, "upper", owner);
      j.effort = rd.number(lim, "effort", owner);
      j.velocity = rd.number(lim, "velocity", owner);
      if (!(j.lower < j.upper))
        rd.fail(lim, owner + ": <limit> lower " + format_value(j.lower) +
                         " rad is not below upper " + format_value(j.upper) + " rad");
      if (!(j.effort > 0.0))
        rd.fail(lim, owner + ": <limit> effort " + format_value(j.effort) + " N m is not > 0");
      if (!(j.velocity > 0.0))
        rd.fail(lim,
                owner + ": <limit> velocity " + format_value(j.velocity) + " rad/s is not > 0");
      if (const tinyxml2::XMLElement* dyn = e->FirstChildElement("dynamics")) {
        j.damping = rd.optional_number(dyn, "damping", owner).value_or(0.0);
        j.friction = rd.optional_number(dyn, "friction", owner).value_or(0.0);
        if (!(j.damping >= 0.0))
          rd.fail(dyn, owner + ": damping " + format_value(j.damping) + " is negative");
        if (!(j.friction >= 0.0))
          rd.fail(dyn, owner + ": friction " + format_value(j.friction) + " is negative");
      }
    }
    const int index = static_cast<int>(joints.size());
    Link& child = links[j.child];
    if (child.parent_joint >= 0)
      rd.fail(e, "link \"" + child.name + "\" is the child of two joints, \"" +
                     joints[child.parent_joint].name + "\" and \"" + j.name + "\"");
    child.parent_joint = index;
    links[j.parent].child_joints.push_back(index);
    joint_names[j.name] = index;
    joints.push_back(std::move(j));
    joint_elements.push_back(e);
  }

  // The root, and every link reachable from it.
  int root = -1;
  for (std::size_t i = 0; i < links.size(); ++i)
    if (links[i].parent_joint < 0) {
      if (root >= 0)
        rd.fail("two root links, \"" + links[root].name + "\" (line " +
                std::to_string(links[root].line) + ") and \"" + links[i].name + "\" (line " +
                std::to_string(links[i].line) + "): the links do not form one tree");
      root = static_cast<int>(i);
    }
  if (root < 0) rd.fail("no root link: the joints form a loop");

  // Poses at q = 0 in f (the root's frame), in depth-first order from the root.
  std::vector<Isometry3d> fML(links.size(), Isometry3d::Identity());
  std::vector<int> order{root};
  for (std::size_t k = 0; k < order.size(); ++k)
    for (int j : links[order[k]].child_joints) {
      fML[joints[j].child] = fML[joints[j].parent] * joints[j].origin;
      order.push_back(joints[j].child);
    }
  if (order.size() != links.size())
    for (std::size_t i = 0; i < links.size(); ++i)
      if (std::find(order.begin(), order.end(), static_cast<int>(i)) == order.end())
        rd.fail("link \"" + links[i].name + "\" (line " + std::to_string(links[i].line) +
                ") is not connected to the root link \"" + links[root].name + "\"");

  // Does the subtree below a link hold a revolute joint? (Reverse depth-first order.)
  std::vector<bool> moves_below(links.size(), false);
  for (auto it = order.rbegin(); it != order.rend(); ++it)
    for (int j : links[*it].child_joints)
      if (joints[j].type == "revolute" || moves_below[joints[j].child]) moves_below[*it] = true;

  // The chain of revolute joints from the root.
  std::vector<int> chain;
  for (int cur = root;;) {
    int next = -1;
    for (int j : links[cur].child_joints) {
      if (joints[j].type != "revolute" && !moves_below[joints[j].child]) continue;
      if (next >= 0)
        rd.fail(joint_elements[j], "the movable joints branch at link \"" + links[cur].name +
                                       "\" (joints \"" + joints[next].name + "\" and \"" +
                                       joints[j].name + "\"): only a serial chain is supported");
      next = j;
    }
    if (next < 0) break;
    if (joints[next].type == "revolute") chain.push_back(next);
    cur = joints[next].child;
  }
  const unsigned n = static_cast<unsigned>(chain.size());
  if (n == 0) rd.fail(robot, "<robot name=\"" + robot_name + "\"> has no revolute joint");

  // The moving body of each link: 0 the base, k the body that revolute joint k moves.
  std::vector<int> body(links.size(), 0);
  for (int l : order) {
    const int pj = links[l].parent_joint;
    if (pj < 0) continue;
    const auto it = std::find(chain.begin(), chain.end(), pj);
    body[l] =
        it != chain.end() ? static_cast<int>(it - chain.begin()) + 1 : body[joints[pj].parent];
  }
  for (unsigned k = 0; k < n; ++k) {
    const Link& l = links[joints[chain[k]].child];
    if (!l.inertial)
      rd.fail(l.line,
              "link \"" + l.name +
                  "\" has no <inertial>: a link that a revolute joint moves needs a mass and an "
                  "inertia");
  }

  // The end-effector link.
  int ee = joints[chain.back()].child;
  if (options.end_effector_link.empty()) {
    while (links[ee].child_joints.size() == 1) ee = joints[links[ee].child_joints[0]].child;
  } else {
    const auto it = link_index.find(options.end_effector_link);
    if (it == link_index.end())
      rd.fail("no link named \"" + options.end_effector_link + "\" (end_effector_link)");
    ee = it->second;
    if (body[ee] != static_cast<int>(n))
      rd.fail(links[ee].line, "end_effector_link \"" + links[ee].name +
                                  "\" is not the last moving link \"" +
                                  links[joints[chain.back()].child].name + "\" nor fixed to it");
  }

  // Joint axes at q = 0 in f: through the origin of the joint's child frame, along its axis.
  std::vector<Vector3d> p(n), u(n);
  for (unsigned k = 0; k < n; ++k) {
    const Joint& j = joints[chain[k]];
    p[k] = fML[j.child].translation();
    u[k] = (fML[j.child].linear() * j.axis).normalized();
  }

  // DH frames 0..n at q = 0 (see the header), each from the previous one as the DH table
  // gives it, so that the table is what the frames are: frame k-1's z is axis k.
  std::vector<Isometry3d> fMk(n + 1);
  {
    const Vector3d z = u[0];
    Vector3d x = Vector3d::UnitX() - z.x() * z;
    if (x.norm() < 1e-6) x = Vector3d::UnitY() - z.y() * z;
    x.normalize();
    fMk[0] = Isometry3d::Identity();
    fMk[0].linear() << x, z.cross(x), z;
    fMk[0].translation() = p[0] - p[0].dot(z) * z;
  }
  std::vector<DhJoint> dh(n);
  for (unsigned k = 1; k <= n; ++k) {
    const Vector3d o = fMk[k - 1].translation();
    const Vector3d x_prev = fMk[k - 1].linear().col(0), z_prev = fMk[k - 1].linear().col(2);
    Vector3d c1, c2, x, z;  // the common normal's feet on axis k and axis k+1; frame k's axes
    if (k < n) {
      z = u[k];
      const Vector3d w = z_prev.cross(z);
      if (w.norm() > options.parallel_tolerance) {
        // The feet in the form that stays accurate on nearly parallel axes (|w|^2, not
        // 1 - (z_prev . z)^2); x along w, which is exact where c2 - c1 is rounding.
        const Vector3d r = p[k] - o;
        const double w2 = w.squaredNorm();
        c1 = o + (r.cross(z).dot(w) / w2) * z_prev;
        c2 = p[k] + (r.cross(z_prev).dot(w) / w2) * z;
        x = w.normalized();
        if ((c2 - c1).dot(x) < 0.0) x = -x;
      } else {
        // Parallel within the tolerance: the normal through the previous origin, and z
        // taken parallel to z_prev (the arm turns about an axis off the URDF's by at most
        // the tolerance).
        z = z_prev.dot(z) > 0.0 ? z_prev : Vector3d(-z_prev);
        c1 = o;
        Vector3d normal = p[k] + (o - p[k]).dot(u[k]) * u[k] - o;
        normal -= normal.dot(z_prev) * z_prev;
        x = normal.norm() > 1e-12 * (1.0 + o.norm()) ? Vector3d(normal.normalized()) : x_prev;
        c2 = c1 + normal;
      }
    } else {
      // The last frame: frame n-1 moved along its z to the height of the end effector.
      z = z_prev;
      x = x_prev;
      c1 = o + (fML[ee].translation() - o).dot(z_prev) * z_prev;
      c2 = c1;
    }
    const Joint& j = joints[chain[k - 1]];
    DhJoint& row = dh[k - 1];
    row.d = (c1 - o).dot(z_prev);
    row.theta_offset = signed_angle(x_prev, x, z_prev);
    row.a = (c2 - c1).dot(x);
    row.alpha = signed_angle(z_prev, z, x);
    row.q_min = j.lower;
    row.q_max = j.upper;
    row.qdot_max = j.velocity;
    try {
      fMk[k] = fMk[k - 1] * to_eigen(DhKinematics(robot_name, {row}).link_transform(0, 0.0));
    } catch (const Error& e) {
      rd.fail(e.what());
    }
    if (k < n) {
      // Axis k+1 of the table against the URDF's.
      const Vector3d zk = fMk[k].linear().col(2);
      const double angle = zk.cross(u[k]).norm();
      const double offset = (p[k] - fMk[k].translation()).cross(zk).norm();
      const double bound = options.parallel_tolerance + 1e-9;
      if (angle > bound || zk.dot(u[k]) < 0.0 ||
          offset > bound * (1.0 + (p[k] - fMk[k].translation()).norm()))
        rd.fail(joint_elements[chain[k]],
                "the DH frame of joint \"" + joints[chain[k]].name + "\" misses its axis by " +
                    format_value(angle) + " rad, " + format_value(offset) + " m (internal error)");
    }
  }
  const auto kinematics = [&]() {
    try {
      return DhKinematics(robot_name, dh, to_visp(fMk[0]), to_visp(fMk[n].inverse() * fML[ee]));
    } catch (const Error& e) {
      rd.fail(e.what());
    }
  };
  ArmDynamicsModel model{kinematics(), {}, {}, {}, {}, {}};

  // The bodies' mass properties, lumped over fixed joints, in the DH frames.
  std::vector<Lump> lumps(n + 1);
  for (std::size_t l = 0; l < links.size(); ++l) {
    if (!links[l].inertial || body[l] == 0) continue;
    const Inertial& in = *links[l].inertial;
    const Isometry3d fMc = fML[l] * in.origin;
    lumps[body[l]].add(in.mass, fMc.translation(),
                       fMc.linear() * in.inertia * fMc.linear().transpose());
  }
  model.links.resize(n);
  model.tau_max.resize(n);
  model.viscous_friction.resize(n);
  model.coulomb_friction.resize(n);
  for (unsigned k = 1; k <= n; ++k) {
    const Lump& lump = lumps[k];
    const Matrix3d R = fMk[k].linear();
    const Vector3d com = fMk[k].inverse() * lump.com();
    Matrix3d I = R.transpose() * lump.inertia_com() * R;
    I = 0.5 * (I + I.transpose()).eval();
    LinkInertia& li = model.links[k - 1];
    li.mass = lump.mass;
    li.com = vpTranslationVector(com[0], com[1], com[2]);
    li.inertia.resize(3, 3);
    for (unsigned r = 0; r < 3; ++r)
      for (unsigned c = 0; c < 3; ++c) li.inertia[r][c] = I(r, c);
    // Checked here rather than left to ArmDynamicsModel::validate, which would name the
    // moving body's index and not the URDF link.
    const Eigen::SelfAdjointEigenSolver<Matrix3d> eig(I);
    const Vector3d pm = eig.eigenvalues();
    const double slack = 1e-9 * pm.sum();
    if (pm[0] + pm[1] < pm[2] - slack) {
      const Link& l = links[joints[chain[k - 1]].child];
      rd.fail(l.line, "link \"" + l.name + "\"" +
                          (lump.parts > 1 ? " with the links fixed to it" : std::string()) +
                          ": principal moments " + format_value(pm[0]) + ", " +
                          format_value(pm[1]) + ", " + format_value(pm[2]) +
                          " kg m^2 violate the triangle inequality");
    }
    const Joint& j = joints[chain[k - 1]];
    model.tau_max[k - 1] = j.effort;
    model.viscous_friction[k - 1] = j.damping;
    model.coulomb_friction[k - 1] = j.friction;
  }
  model.source = "URDF file " + path;
  try {
    model.validate();
  } catch (const Error& e) {
    rd.fail(e.what());
  }
  return model;
}

std::string to_urdf(const ArmDynamicsModel& model) {
  model.validate();
  const DhKinematics& kin = model.kinematics;
  const unsigned n = kin.dof();
  // A_k = Tz(d) Tx(a) Rx(alpha) of joint k: from URDF link k's frame to DH frame k.
  std::vector<Isometry3d> A(n);
  for (unsigned k = 0; k < n; ++k)
    A[k] = to_eigen(kin.link_transform(k, -kin.joints()[k].theta_offset));
  const auto rz = [](double theta) {
    Isometry3d T = Isometry3d::Identity();
    T.linear() = Eigen::AngleAxisd(theta, Vector3d::UnitZ()).toRotationMatrix();
    return T;
  };

  std::ostringstream os;
  const std::string name = xml_escape(kin.name());
  os << "<?xml version=\"1.0\"?>\n"
     << "<!-- " << comment_text(kin.name()) << ": " << n
     << " revolute joints, written by vistask::robots::to_urdf.\n"
     << "     Source of the values: " << comment_text(model.source) << ".\n"
     << "     Link k's frame is DH frame k-1 turned by joint k; each inertial's origin is DH\n"
     << "     frame k, in which the centre of mass and the inertia are given. -->\n"
     << "<robot name=\"" << name << "\">\n"
     << "  <link name=\"world\"/>\n"
     << "  <joint name=\"world_to_base\" type=\"fixed\">\n"
     << "    <parent link=\"world\"/>\n"
     << "    <child link=\"base_link\"/>\n"
     << "  </joint>\n"
     << "  <link name=\"base_link\"/>\n";
  for (unsigned k = 0; k < n; ++k) {
    const DhJoint& j = kin.joints()[k];
    const std::string parent = k == 0 ? "base_link" : "link" + std::to_string(k);
    const std::string child = "link" + std::to_string(k + 1);
    const Isometry3d origin = (k == 0 ? to_eigen(kin.fM0()) : A[k - 1]) * rz(j.theta_offset);
    os << "  <joint name=\"joint" << k + 1 << "\" type=\"revolute\">\n"
       << "    <parent link=\"" << parent << "\"/>\n"
       << "    <child link=\"" << child << "\"/>\n"
       << "    " << origin_element(origin) << "\n"
       << "    <axis xyz=\"0 0 1\"/>\n"
       << "    <limit lower=\"" << num(j.q_min) << "\" upper=\"" << num(j.q_max) << "\" effort=\""
       << num(model.tau_max[k]) << "\" velocity=\"" << num(j.qdot_max) << "\"/>\n"
       << "    <dynamics damping=\"" << num(model.viscous_friction[k]) << "\" friction=\""
       << num(model.coulomb_friction[k]) << "\"/>\n"
       << "  </joint>\n";
    const LinkInertia& li = model.links[k];
    Isometry3d com = A[k];
    com.translation() = A[k] * Vector3d(li.com[0], li.com[1], li.com[2]);
    const vpMatrix& I = li.inertia;
    os << "  <link name=\"" << child << "\">\n"
       << "    <inertial>\n"
       << "      " << origin_element(com) << "\n"
       << "      <mass value=\"" << num(li.mass) << "\"/>\n"
       << "      <inertia ixx=\"" << num(I[0][0]) << "\" ixy=\"" << num(I[0][1]) << "\" ixz=\""
       << num(I[0][2]) << "\" iyy=\"" << num(I[1][1]) << "\" iyz=\"" << num(I[1][2]) << "\" izz=\""
       << num(I[2][2]) << "\"/>\n"
       << "    </inertial>\n"
       << "  </link>\n";
  }
  os << "  <joint name=\"flange\" type=\"fixed\">\n"
     << "    <parent link=\"link" << n << "\"/>\n"
     << "    <child link=\"ee\"/>\n"
     << "    " << origin_element(A[n - 1] * to_eigen(kin.flange_Me())) << "\n"
     << "  </joint>\n"
     << "  <link name=\"ee\"/>\n"
     << "</robot>\n";
  return os.str();
}

std::string urdf_model_directory() {
  std::error_code ec;
  if (std::filesystem::is_directory(VISTASK_URDF_SOURCE_DIR, ec)) return VISTASK_URDF_SOURCE_DIR;
  return VISTASK_URDF_INSTALL_DIR;
}

}  // namespace vistask::robots
