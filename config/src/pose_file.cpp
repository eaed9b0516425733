#include <vistask/config/pose_file.hpp>

#include <visp3/core/vpPoseVector.h>

#include <vistask/core/error.hpp>

#include "yaml_reader.hpp"

namespace vistask::config {

void write_pose_file(const std::string& path, const vpHomogeneousMatrix& aMb,
                     const std::string& header) {
  const vpPoseVector p(aMb);
  if (!vpPoseVector::saveYAML(path, p, header.c_str()))
    throw Error("write_pose_file: cannot write '" + path + "'");
}

vpHomogeneousMatrix read_pose_file(const std::string& path) {
  const detail::Node root = detail::root(path);
  root.expect_map({"rows", "cols", "data"});
  if (root.at("rows").integer(0, 1000000) != 6) root.at("rows").fail("must be 6 (a vpPoseVector)");
  if (root.at("cols").integer(0, 1000000) != 1) root.at("cols").fail("must be 1 (a vpPoseVector)");
  const detail::Node data = root.at("data");
  data.expect_sequence(6);
  vpPoseVector p;
  for (std::size_t i = 0; i < 6; ++i) p[static_cast<unsigned>(i)] = data[i].numbers(1)[0];
  return vpHomogeneousMatrix(p);
}

}  // namespace vistask::config
