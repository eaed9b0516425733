#pragma once
//! \file cameras/camera_rig.hpp
//! A set of simulated cameras projecting markers into Views.

#include <cstddef>
#include <vector>

#include <vistask/robots/cameras/camera.hpp>
#include <vistask/robots/cameras/marker.hpp>
#include <vistask/robots/cameras/pixel_noise.hpp>
#include <vistask/tasks/views.hpp>

namespace vistask::robots {

//! Cameras indexed like Views: camera i of the rig gives Views::camera(i).
class CameraRig {
 public:
  //! Validates each camera and the uniqueness of their names (vistask::Error).
  //! \param cameras the rig's cameras, in the order of Views' camera indices.
  //! \param z_min smallest depth in a camera frame for a point to be visible [m], > 0.
  explicit CameraRig(std::vector<Camera> cameras, double z_min = 0.01);

  //! Number of cameras.
  std::size_t size() const { return cameras_.size(); }
  //! Camera i (bounds-checked).
  const Camera& camera(std::size_t i) const { return cameras_.at(i); }
  //! All cameras.
  const std::vector<Camera>& cameras() const { return cameras_; }
  //! Smallest visible depth [m].
  double z_min() const { return z_min_; }

  //! Pinhole projection (no distortion) of the markers, with the end-effector at wMe. A
  //! marker is in a camera's view iff its depth there exceeds z_min and its pixel, after
  //! noise, lies in [0, width) x [0, height). Noise is drawn (u then v) for every marker
  //! in front of a camera, cameras in order then markers in order. Never throws.
  tasks::Views project(const vpHomogeneousMatrix& wMe, const std::vector<Marker>& markers,
                       NoiseSource* noise = nullptr) const;

 private:
  std::vector<Camera> cameras_;
  double z_min_;
};

}  // namespace vistask::robots
