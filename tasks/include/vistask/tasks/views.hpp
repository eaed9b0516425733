#pragma once
//! \file views.hpp
//! Observations at one instant: for each camera of a rig, the pixel position of each
//! visible feature, and the named poses measured at that instant (a detected tag pose
//! "cMt", an end-effector pose "wMe" read from the robot). A feature missing from a
//! camera's view is not visible there; it is never stored as (0, 0). Desired positions are
//! not observations: they are tasks::Target values.

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpImagePoint.h>

namespace vistask::tasks {

//! The visible features of one camera, by name, in pixels.
class CameraView {
 public:
  //! Sets (or replaces) the pixel position of a feature.
  void set(const std::string& feature, const vpImagePoint& p_px) { points_[feature] = p_px; }
  //! Removes a feature (it becomes not visible).
  void erase(const std::string& feature) { points_.erase(feature); }
  //! The feature's pixel position, or nullptr when it is not visible.
  const vpImagePoint* find(const std::string& feature) const {
    auto it = points_.find(feature);
    return it == points_.end() ? nullptr : &it->second;
  }
  bool contains(const std::string& feature) const { return points_.count(feature) != 0; }
  std::size_t size() const { return points_.size(); }
  const std::map<std::string, vpImagePoint>& points() const { return points_; }

 private:
  std::map<std::string, vpImagePoint> points_;
};

//! One CameraView per camera of the rig, indexed like the rig's cameras, and the poses
//! measured at the same instant, by ViSP frame name ("cMt": pose of t in c).
class Views {
 public:
  Views() = default;
  explicit Views(std::size_t camera_count) : cameras_(camera_count) {}

  std::size_t camera_count() const { return cameras_.size(); }
  CameraView& camera(std::size_t i) { return cameras_.at(i); }
  const CameraView& camera(std::size_t i) const { return cameras_.at(i); }
  CameraView& operator[](std::size_t i) { return cameras_[i]; }
  const CameraView& operator[](std::size_t i) const { return cameras_[i]; }

  //! Sets (or replaces) a measured pose.
  void set_pose(const std::string& name, const vpHomogeneousMatrix& aMb) { poses_[name] = aMb; }
  //! The pose, or nullptr when it was not measured.
  const vpHomogeneousMatrix* pose(const std::string& name) const {
    auto it = poses_.find(name);
    return it == poses_.end() ? nullptr : &it->second;
  }
  const std::map<std::string, vpHomogeneousMatrix>& poses() const { return poses_; }

 private:
  std::vector<CameraView> cameras_;
  std::map<std::string, vpHomogeneousMatrix> poses_;
};

}  // namespace vistask::tasks
