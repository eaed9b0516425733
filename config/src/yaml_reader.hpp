#pragma once
// The YAML reading shared by the file readers: a node with the file and the key path it was
// reached by, so that every error names the file, the line and the key.

#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpTranslationVector.h>

#include <vistask/robots/cameras/camera.hpp>

namespace vistask::config::detail {

//! Parses a file (vistask::Error on a file that cannot be read or is not YAML, with the line).
YAML::Node load_file(const std::string& path);

//! A node of a file, the key path that led to it ("scene.apothem", "stages[1].task[0]").
class Node {
 public:
  Node(std::string file, YAML::Node node, std::string key)
      : file_(std::move(file)), node_(std::move(node)), key_(std::move(key)) {}

  const std::string& key() const { return key_; }
  const YAML::Node& yaml() const { return node_; }
  //! 1-based line of the node.
  int line() const { return node_.Mark().line + 1; }

  //! Throws vistask::Error "FILE:LINE: key 'KEY': what".
  [[noreturn]] void fail(const std::string& what) const;

  //! Checks that it is a mapping whose keys are all in `allowed` (an unknown key is named,
  //! with its line, and the allowed keys are listed).
  void expect_map(std::initializer_list<const char*> allowed) const;
  //! Checks that it is a sequence (of `size` elements when given).
  void expect_sequence(std::optional<std::size_t> size = std::nullopt) const;
  std::size_t size() const { return node_.size(); }

  //! The child at `name` (a missing key is named, at the mapping's line).
  Node at(const char* name) const;
  //! The child at `name`, if present.
  std::optional<Node> find(const char* name) const;
  //! Element i of a sequence.
  Node operator[](std::size_t i) const;

  double number() const;                                //!< a finite number
  double positive() const;                              //!< a finite number > 0
  long long integer(long long lo, long long hi) const;  //!< an integer in [lo, hi]
  std::string string() const;                           //!< a non-empty scalar
  std::vector<double> numbers(std::optional<std::size_t> size = std::nullopt) const;
  vpTranslationVector vector3() const;  //!< [x, y, z]
  //! {px, py, u0, v0} [px], focal lengths positive.
  vpCameraParameters intrinsics() const;
  //! {t: [x, y, z] [m], theta_u: [x, y, z] [rad]}.
  vpHomogeneousMatrix pose() const;
  //! A camera of a rig (rig_file.hpp).
  robots::Camera camera() const;

 private:
  std::string file_;
  YAML::Node node_;
  std::string key_;
};

//! The root of a file.
Node root(const std::string& path);

//! The rig of a `cameras` list (rig_file.hpp).
std::vector<robots::Camera> cameras(const Node& list);

}  // namespace vistask::config::detail
