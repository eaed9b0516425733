#pragma once
//! \file scene_file.hpp
//! The hexagon grasp (robots/scenes/hexagon_scene.hpp) as a YAML file: the arm, the scene's
//! parameters, optionally the camera rig, and the task sequence, so that
//! 01_hexagon_grasp's scene and task change without recompiling
//! (examples/scenes/hexagon.yaml holds the built-in run):
//! \code{.yaml}
//! arm: wam                        # wam, jaco or viper850
//! scene:                          # robots::HexagonSceneParams, SI units
//!   grasp_w: [0.60, 0.0, 0.10]    # required [m]
//!   approach_w: [1.0, 0.0, -0.7]  # required (a direction)
//!   closing_w: [0.0, 1.0, 0.0]    # the other keys are optional, with the defaults of
//!   apothem: 0.025                #   HexagonSceneParams
//!   length: 0.06
//!   contact_depth: 0.13
//!   approach_offset: 0.08
//!   pregrasp_back: 0.15
//!   pregrasp_up: 0.06
//!   camera_distance: 1.0
//!   camera_elevation_deg: 40.0
//!   baseline: 0.35
//!   intrinsics: {px: 800.0, py: 800.0, u0: 320.0, v0: 240.0}
//!   q_seed: [...]                 # [rad], one per joint
//! rig:                            # optional: these cameras instead of the scene's two
//!   cameras: [...]                # (rig_file.hpp)
//! stages: [...]                   # (task_file.hpp)
//! \endcode
//! A malformed file throws vistask::Error naming the file, the line and the key.

#include <optional>
#include <string>

#include <vistask/robots/cameras/camera_rig.hpp>
#include <vistask/robots/scenes/hexagon_scene.hpp>
#include <vistask/vs/stage.hpp>

namespace vistask::config {

//! A scene file, read and validated: the scene built from it, and its task sequence.
struct HexagonSceneFile {
  //! The arm's name (wam, jaco or viper850).
  std::string arm;
  //! The scene: the arm's inverse kinematics solved, the markers and the rig.
  robots::HexagonScene scene;
  //! The stages, their features checked against the scene's markers.
  vs::Sequence sequence;
};

//! Reads a scene file and builds its scene (throws vistask::Error naming the file, line and
//! key; a scene that cannot be built names the `scene` key).
HexagonSceneFile read_hexagon_scene_file(const std::string& path);

}  // namespace vistask::config
