#pragma once
//! \file rig_file.hpp
//! Camera rigs in YAML. A rig file is a mapping with one key, `cameras`, a list of cameras:
//! \code{.yaml}
//! cameras:
//!   - name: left                  # unique in the rig
//!     intrinsics: {px: 800.0, py: 800.0, u0: 320.0, v0: 240.0}   # [px], no distortion
//!     width: 640                  # [px], optional (640)
//!     height: 480                 # [px], optional (480)
//!     mount: eye_to_hand          # eye_to_hand (pose is wMc) or eye_in_hand (pose is eMc)
//!     pose: {t: [0.6, -0.2, 0.9], theta_u: [2.2, 0.0, 0.0]}     # t [m], theta-u [rad]
//! \endcode
//! A malformed file throws vistask::Error naming the file, the line and the key.

#include <string>

#include <vistask/robots/cameras/camera_rig.hpp>

namespace vistask::config {

//! Reads a rig file (throws vistask::Error naming the file, line and key).
robots::CameraRig read_rig_file(const std::string& path);

}  // namespace vistask::config
