#pragma once
//! \file cameras/camera.hpp
//! A simulated pinhole camera, fixed in the world (eye-to-hand) or on the end-effector
//! (eye-in-hand).

#include <string>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpHomogeneousMatrix.h>

namespace vistask::robots {

//! Where a camera is fixed.
enum class Mount {
  EyeToHand,  //!< fixed in the world: Camera::pose is wMc
  EyeInHand,  //!< fixed on the end-effector: Camera::pose is eMc
};

//! One camera of a rig: intrinsics, image size and mounting.
struct Camera {
  //! Camera name, unique in a rig.
  std::string name{"camera"};
  //! Pinhole intrinsics (px, py, u0, v0 in pixels); only the model without distortion.
  vpCameraParameters intrinsics{600.0, 600.0, 320.0, 240.0};
  //! Image width [px].
  unsigned width{640};
  //! Image height [px].
  unsigned height{480};
  //! Eye-to-hand or eye-in-hand.
  Mount mount{Mount::EyeToHand};
  //! wMc for Mount::EyeToHand, eMc for Mount::EyeInHand.
  vpHomogeneousMatrix pose;

  //! Throws vistask::Error naming the camera and the bad value (empty name, zero image
  //! size, non-positive focal lengths, a distortion model, a non-rigid pose).
  void validate() const;
  //! Pose of the camera in the world given the end-effector pose wMe.
  vpHomogeneousMatrix wMc(const vpHomogeneousMatrix& wMe) const;
};

}  // namespace vistask::robots
