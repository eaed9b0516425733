#include "yaml_reader.hpp"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <vistask/core/error.hpp>

namespace vistask::config::detail {

YAML::Node load_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("'" + path + "': cannot open the file");
  std::ostringstream text;
  text << in.rdbuf();
  try {
    return YAML::Load(text.str());
  } catch (const YAML::ParserException& e) {
    throw Error(path + ":" + std::to_string(e.mark.line + 1) + ": not YAML: " + e.msg);
  }
}

Node root(const std::string& path) {
  return Node(path, load_file(path), "");
}

void Node::fail(const std::string& what) const {
  throw Error(file_ + ":" + std::to_string(line()) + ": " +
              (key_.empty() ? std::string("the file") : "key '" + key_ + "'") + ": " + what);
}

void Node::expect_map(std::initializer_list<const char*> allowed) const {
  if (!node_.IsMap()) fail(node_.IsNull() ? "is empty, a mapping is needed" : "is not a mapping");
  const std::set<std::string> names(allowed.begin(), allowed.end());
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string name = it->first.Scalar();
    if (names.count(name) == 0) {
      std::string list;
      for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
      Node(file_, it->first, key_.empty() ? name : key_ + "." + name)
          .fail("unknown key (known here: " + list + ")");
    }
  }
}

void Node::expect_sequence(std::optional<std::size_t> size) const {
  if (!node_.IsSequence()) fail("is not a list");
  if (size && node_.size() != *size)
    fail("has " + std::to_string(node_.size()) + " elements, needs " + std::to_string(*size));
}

Node Node::at(const char* name) const {
  if (auto n = find(name)) return *n;
  throw Error(file_ + ":" + std::to_string(line()) + ": key '" +
              (key_.empty() ? std::string(name) : key_ + "." + name) + "' is missing");
}

std::optional<Node> Node::find(const char* name) const {
  if (!node_.IsMap()) fail("is not a mapping");
  const YAML::Node child = node_[name];
  if (!child) return std::nullopt;
  return Node(file_, child, key_.empty() ? name : key_ + "." + name);
}

Node Node::operator[](std::size_t i) const {
  return Node(file_, node_[i], key_ + "[" + std::to_string(i) + "]");
}

double Node::number() const {
  if (!node_.IsScalar()) fail("is not a number");
  double v = 0.0;
  try {
    v = node_.as<double>();
  } catch (const YAML::BadConversion&) {
    fail("'" + node_.Scalar() + "' is not a number");
  }
  if (!std::isfinite(v)) fail("'" + node_.Scalar() + "' is not a finite number");
  return v;
}

double Node::positive() const {
  const double v = number();
  if (!(v > 0.0)) fail(format_value(v) + " must be positive");
  return v;
}

long long Node::integer(long long lo, long long hi) const {
  if (!node_.IsScalar()) fail("is not an integer");
  long long v = 0;
  try {
    v = node_.as<long long>();
  } catch (const YAML::BadConversion&) {
    fail("'" + node_.Scalar() + "' is not an integer");
  }
  if (v < lo || v > hi)
    fail(std::to_string(v) + " is not in " + std::to_string(lo) + ".." + std::to_string(hi));
  return v;
}

std::string Node::string() const {
  if (!node_.IsScalar() || node_.Scalar().empty()) fail("is not a name");
  return node_.Scalar();
}

std::vector<double> Node::numbers(std::optional<std::size_t> size) const {
  expect_sequence(size);
  std::vector<double> out;
  for (std::size_t i = 0; i < node_.size(); ++i) out.push_back((*this)[i].number());
  return out;
}

vpTranslationVector Node::vector3() const {
  const std::vector<double> v = numbers(3);
  return vpTranslationVector(v[0], v[1], v[2]);
}

vpCameraParameters Node::intrinsics() const {
  expect_map({"px", "py", "u0", "v0"});
  return vpCameraParameters(at("px").positive(), at("py").positive(), at("u0").number(),
                            at("v0").number());
}

vpHomogeneousMatrix Node::pose() const {
  expect_map({"t", "theta_u"});
  const vpTranslationVector t = at("t").vector3();
  const vpTranslationVector tu = at("theta_u").vector3();
  return vpHomogeneousMatrix(t, vpThetaUVector(tu[0], tu[1], tu[2]));
}

robots::Camera Node::camera() const {
  expect_map({"name", "intrinsics", "width", "height", "mount", "pose"});
  robots::Camera c;
  c.name = at("name").string();
  c.intrinsics = at("intrinsics").intrinsics();
  if (auto w = find("width")) c.width = static_cast<unsigned>(w->integer(1, 32767));
  if (auto h = find("height")) c.height = static_cast<unsigned>(h->integer(1, 32767));
  const Node mount = at("mount");
  const std::string m = mount.string();
  if (m == "eye_to_hand")
    c.mount = robots::Mount::EyeToHand;
  else if (m == "eye_in_hand")
    c.mount = robots::Mount::EyeInHand;
  else
    mount.fail("'" + m + "' is not eye_to_hand or eye_in_hand");
  c.pose = at("pose").pose();
  try {
    c.validate();
  } catch (const Error& e) {
    fail(e.what());
  }
  return c;
}

std::vector<robots::Camera> cameras(const Node& list) {
  list.expect_sequence();
  if (list.size() == 0) list.fail("holds no camera");
  std::vector<robots::Camera> out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    out.push_back(list[i].camera());
    for (std::size_t j = 0; j < i; ++j)
      if (out[j].name == out[i].name)
        list[i].at("name").fail("'" + out[i].name + "' names two cameras");
  }
  return out;
}

}  // namespace vistask::config::detail
