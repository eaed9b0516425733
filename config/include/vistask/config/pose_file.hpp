#pragma once
//! \file pose_file.hpp
//! Poses in ViSP's vpPoseVector YAML (vpArray2D::saveYAML, as ViSP's hand-eye tutorials
//! write eMc): a 6 x 1 array (t_x, t_y, t_z [m], theta-u [rad]):
//! \code{.yaml}
//! rows: 6
//! cols: 1
//! data:
//!   - [0.04]
//!   ...
//! \endcode

#include <string>

#include <visp3/core/vpHomogeneousMatrix.h>

namespace vistask::config {

//! Writes aMb as a vpPoseVector YAML file through vpPoseVector::saveYAML, `header` (YAML
//! comment lines, each starting with '#') first. Throws vistask::Error when it cannot.
void write_pose_file(const std::string& path, const vpHomogeneousMatrix& aMb,
                     const std::string& header = "");

//! Reads a vpPoseVector YAML file, checked by a YAML parser (ViSP's loadYAML takes any text
//! for a number): 6 rows, 1 column, finite values. Throws vistask::Error naming the file, the
//! line and the key.
vpHomogeneousMatrix read_pose_file(const std::string& path);

}  // namespace vistask::config
