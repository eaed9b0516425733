#pragma once
//! \file context.hpp
//! What a primitive sees when it is evaluated: the observations, the camera it is
//! evaluated in (image terms are evaluated once per camera), the time and the joint
//! readout. Poses measured or read from the robot are in the views (Views::pose).

#include <cstddef>

#include <visp3/core/vpColVector.h>

#include <vistask/tasks/views.hpp>

namespace vistask::tasks {

struct EvalContext {
  //! The observations of this instant.
  const Views& views;
  //! The camera an image term is evaluated in (0 for Cartesian and joint terms).
  std::size_t camera{0};
  //! Time since the start of the run [s].
  double time{0.0};
  //! The joint readout (size dof; for a free-flying camera, the integral of its twists).
  //! Empty when there is none.
  const vpColVector& q;

  //! The view of `camera`.
  const CameraView& view() const { return views[camera]; }
};

}  // namespace vistask::tasks
