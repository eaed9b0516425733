#pragma once
//! \file four_points.hpp
//! The scenario of ViSP's tutorial-ibvs-4pts as a vistask task, shared by example 02, the
//! test against vpServo (tests/vs/test_ibvs.cpp) and the report tests' servo run: ViSP's
//! free-flying camera (vpSimulatorCamera, 40 ms steps) sees the four corners of a square of
//! side 0.2 m in the object plane z_o = 0, from cMo = (0.15, -0.1, 1 m, 10°, -10°, 50°); the
//! task stacks one point-to-target term per corner, its target the corner's pixel in the
//! desired view cdMo = (0, 0, 0.75 m, 0, 0, 0).

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpImagePoint.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpMeterPixelConversion.h>
#include <visp3/core/vpPoint.h>
#include <visp3/robot/vpSimulatorCamera.h>

#include <vistask/tasks/task.hpp>
#include <vistask/vs/interaction.hpp>
#include <vistask/vs/servo_loop.hpp>

namespace vistask::examples {

class FourPoints {
 public:
  // (Parentheses: braces would take vpHomogeneousMatrix's initializer-list constructor.)
  const vpHomogeneousMatrix cdMo = vpHomogeneousMatrix(0, 0, 0.75, 0, 0, 0);
  const vpHomogeneousMatrix cMo_start =
      vpHomogeneousMatrix(0.15, -0.1, 1., vpMath::rad(10), vpMath::rad(-10), vpMath::rad(50));

  explicit FourPoints(const vpCameraParameters& cam) : cam_(cam) {
    robot_.setSamplingTime(0.040);
    wMo_ = robot_.getPosition() * cMo_start;
    for (std::size_t i = 0; i < points_.size(); ++i) {
      points_[i].track(cdMo);
      desired_.push_back(pixel(points_[i]));
      task_ = task_ && tasks::point_to_target(name(i), tasks::Target::fixed(desired_.back()));
    }
  }
  // The loop's callbacks hold a reference to this scenario.
  FourPoints(const FourPoints&) = delete;
  FourPoints& operator=(const FourPoints&) = delete;

  //! The corner i's feature name, "p<i>".
  static std::string name(std::size_t i) { return "p" + std::to_string(i); }
  const vpCameraParameters& cam() const { return cam_; }
  vpSimulatorCamera& robot() { return robot_; }
  const vpHomogeneousMatrix& wMo() const { return wMo_; }
  //! The square's corners in o.
  const std::vector<vpPoint>& points() const { return points_; }
  //! The four point-to-target terms and their targets (the corners in the desired view).
  const tasks::Task& task() const { return task_; }
  const std::vector<vpImagePoint>& desired() const { return desired_; }

  //! The loop's observation: the corners where the camera now sees them.
  vs::Observe observe() {
    return [this](tasks::Views& views) {
      const vpHomogeneousMatrix cMo = robot_.getPosition().inverse() * wMo_;
      views = tasks::Views(1);
      for (std::size_t i = 0; i < points_.size(); ++i) {
        points_[i].track(cMo);
        views[0].set(name(i), pixel(points_[i]));
      }
      return true;
    };
  }

  //! Calibrated IBVS as vpServo's EYEINHAND_CAMERA with the current interaction matrix:
  //! camera twist, λ = 0.5, the point Jacobian at the depths of the last observation.
  vs::ServoParams ibvs_params() {
    vs::ServoParams params;
    params.dt = 0.040;
    params.mode = vs::CommandMode::CameraTwist;
    params.law.lambda = 0.5;
    params.source = vs::JacobianSource::Model;
    params.model.features = vs::eye_in_hand_points(
        {cam_}, [this](std::size_t, const std::string& f) -> std::optional<double> {
          return points_.at(std::stoul(f.substr(1))).get_Z();
        });
    return params;
  }

  vpImagePoint pixel(const vpPoint& p) const {
    vpImagePoint ip;
    vpMeterPixelConversion::convertPoint(cam_, p.get_x(), p.get_y(), ip);
    return ip;
  }

 private:
  vpCameraParameters cam_;
  vpSimulatorCamera robot_;
  vpHomogeneousMatrix wMo_;
  std::vector<vpPoint> points_{vpPoint(-0.1, -0.1, 0), vpPoint(0.1, -0.1, 0), vpPoint(0.1, 0.1, 0),
                               vpPoint(-0.1, 0.1, 0)};
  std::vector<vpImagePoint> desired_;
  tasks::Task task_;
};

}  // namespace vistask::examples
