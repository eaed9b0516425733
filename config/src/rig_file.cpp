#include <vistask/config/rig_file.hpp>

#include "yaml_reader.hpp"

namespace vistask::config {

robots::CameraRig read_rig_file(const std::string& path) {
  const detail::Node root = detail::root(path);
  root.expect_map({"cameras"});
  return robots::CameraRig(detail::cameras(root.at("cameras")));
}

}  // namespace vistask::config
