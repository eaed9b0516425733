#pragma once
//! \file scenes/hexagon_scene.hpp
//! The grasp of thesis Fig. 3.7B as a simulated scene: an arm whose gripper carries four
//! markers p1..p4, a hexagonal bar with target points p5, p6 and edge lines L1 = (h1, h2),
//! L2 = (h3, h4), two eye-to-hand cameras, and the ground truth to check 3D success.
//!
//! Geometry, in the grasp frame g (the end-effector frame e at the goal, z_g the approach
//! direction, y_g the direction in which the fingers close): the bar's axis is z_g, its
//! flats are at y = +-a (a the apothem); the fingers touch the flats at p5 = (0, a, zc) and
//! p6 = (0, -a, zc). L1 and L2 are the bar edges (x = r/2, y = +-a) along z_g, so p2 and
//! p4, further back on the fingers, stay on them during the whole approach: the
//! point-to-line rows keep the gripper aligned (thesis §3.1.1.2). Approach targets p5_pre,
//! p6_pre are p5, p6 moved back along z_g by the approach offset.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>

#include <vistask/robots/arms/kinematics.hpp>
#include <vistask/robots/cameras/camera_rig.hpp>
#include <vistask/robots/cameras/marker.hpp>
#include <vistask/tasks/task.hpp>

namespace vistask::robots {

//! Where and how the hexagon is grasped.
struct HexagonSceneParams {
  //! Grasp-frame position in the world [m].
  vpTranslationVector grasp_w{0.55, 0.0, 0.10};
  //! Approach direction z_g in the world (normalised internally).
  vpTranslationVector approach_w{1.0, 0.0, 0.0};
  //! Finger-closing direction y_g in the world (made orthogonal to the approach).
  vpTranslationVector closing_w{0.0, 1.0, 0.0};
  //! Apothem of the hexagon (half the distance across flats) [m].
  double apothem{0.025};
  //! Length of the bar along the approach direction [m].
  double length{0.06};
  //! Distance along z_g from e to the finger contact points [m].
  double contact_depth{0.13};
  //! How far back along z_g the approach stage stops [m].
  double approach_offset{0.08};
  //! Nominal pre-grasp pose of e: this far back along z_g [m] ...
  double pregrasp_back{0.15};
  //! ... and this far up (world z) [m].
  double pregrasp_up{0.06};
  //! Distance of the cameras from the grasp point [m].
  double camera_distance{1.0};
  //! Elevation of the cameras' viewing direction above the closing direction y_g, towards
  //! -x_g (up in the default scene) [deg], in (0, 90). Lower sees the gripper's rotation
  //! about y_g better; higher separates the two fingers more.
  double camera_elevation_deg{40.0};
  //! Stereo baseline [m].
  double baseline{0.35};
  //! Pinhole intrinsics of both cameras (no distortion).
  vpCameraParameters intrinsics{800.0, 800.0, 320.0, 240.0};
  //! Joint configuration from which the inverse kinematics of the goal is searched.
  vpColVector q_seed;

  //! Throws vistask::Error naming the bad value.
  void validate() const;
};

//! The scene: constant values only. The arm's joint state lives in a SimulatedArm.
struct HexagonScene {
  std::shared_ptr<const ArmKinematics> arm;
  //! Joints at the grasp (e = g).
  vpColVector q_goal;
  //! Joints at the nominal pre-grasp pose.
  vpColVector q_pregrasp;
  //! Pose of e at the grasp.
  vpHomogeneousMatrix wMe_goal;
  //! Markers: p1..p4 on the gripper (in e), then p5, p6, h1..h4, p5_pre, p6_pre (in w).
  std::vector<Marker> markers;
  //! Two eye-to-hand cameras, "left" and "right".
  CameraRig rig;
  //! The same parameters the scene was made from.
  HexagonSceneParams params;

  //! thesis eq. 3.8 with targets p5, p6: E = (E_pp(p1,p5), E_pp(p3,p6), E_pl(p2,L1),
  //! E_pl(p4,L2)).
  tasks::Task grasp_task() const;
  //! The same with the approach targets p5_pre, p6_pre.
  tasks::Task approach_task() const;
  //! Feature names of all markers.
  std::vector<std::string> feature_names() const;
  //! The gripper markers (p1..p4).
  std::vector<Marker> gripper_markers() const;
  //! Largest distance of a gripper marker from its 3D goal (its position at wMe_goal) [m].
  double gripper_error_m(const vpHomogeneousMatrix& wMe) const;
  //! Largest distance of a gripper marker from its position at wMe_goal moved back by
  //! the approach offset [m].
  double approach_error_m(const vpHomogeneousMatrix& wMe) const;
};

//! Builds the scene for an arm: solves the inverse kinematics of the grasp and of the
//! pre-grasp pose from params.q_seed (or the middle of the joint ranges) and places the
//! cameras beside the approach path. Throws vistask::Error when a pose is out of reach.
HexagonScene make_hexagon_scene(std::shared_ptr<const ArmKinematics> arm,
                                const HexagonSceneParams& params);

//! Ready-made scenes: "wam", "jaco" and "viper850", each in its arm's workspace.
HexagonScene make_hexagon_scene(const std::string& arm_name);

}  // namespace vistask::robots
