#pragma once
//! \file cameras/marker.hpp
//! 3D points that cameras observe as named features: on the arm or in the scene.

#include <string>
#include <vector>

#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpTranslationVector.h>

namespace vistask::robots {

//! The frame a marker is fixed in.
enum class Attachment {
  EndEffector,  //!< moves with the arm: Marker::position is in e
  World,        //!< fixed in the scene: Marker::position is in w
};

//! A named 3D point; its name is the feature name in Views.
struct Marker {
  //! Feature name, e.g. "gripper_tip".
  std::string name;
  //! Frame of `position`.
  Attachment attachment{Attachment::World};
  //! Position in e (EndEffector) or w (World) [m].
  vpTranslationVector position;

  //! Throws vistask::Error when the name is empty or the position is not finite.
  void validate() const;
  //! Position in the world given the end-effector pose wMe.
  vpTranslationVector position_w(const vpHomogeneousMatrix& wMe) const;
};

//! The feature names of markers, in order.
std::vector<std::string> feature_names(const std::vector<Marker>& markers);

}  // namespace vistask::robots
