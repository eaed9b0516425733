#pragma once
//! \file camera_scene.hpp
//! ViSP's free-flying vpSimulatorCamera (f = 800 px, 640 x 480) looking at the four corners
//! of a 0.2 m square in the object plane z_o = 0, the object at the world origin: the
//! scene of ViSP's tutorial-ibvs-4pts, for the servo tests of the twist-commanded path.

#include <string>
#include <vector>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpMeterPixelConversion.h>
#include <visp3/core/vpPoint.h>
#include <visp3/robot/vpSimulatorCamera.h>

#include <vistask/tasks/task.hpp>
#include <vistask/vs/servo_loop.hpp>

namespace vistask::vs::test {

inline const vpCameraParameters kCam(800.0, 800.0, 320.0, 240.0);

inline std::vector<vpPoint> square() {
  return {vpPoint(-0.1, -0.1, 0), vpPoint(0.1, -0.1, 0), vpPoint(0.1, 0.1, 0),
          vpPoint(-0.1, 0.1, 0)};
}

//! The pixel of object point P seen from cMo.
inline vpImagePoint project(vpPoint P, const vpHomogeneousMatrix& cMo) {
  P.track(cMo);
  double u = 0, v = 0;
  vpMeterPixelConversion::convertPoint(kCam, P.get_x(), P.get_y(), u, v);
  return vpImagePoint(v, u);
}

//! Corners "p0".."p3" as the camera sees them now (object at the world origin).
inline void observe_square(const vpSimulatorCamera& robot, tasks::Views& views) {
  const vpHomogeneousMatrix cMo = const_cast<vpSimulatorCamera&>(robot).getPosition().inverse();
  const auto points = square();
  views = tasks::Views(1);
  for (std::size_t i = 0; i < points.size(); ++i)
    views[0].set("p" + std::to_string(i), project(points[i], cMo));
}

//! Each corner onto its pixel in the view from cdMo (constant targets).
inline tasks::Task square_task(const vpHomogeneousMatrix& cdMo) {
  const auto points = square();
  tasks::Task task;
  for (std::size_t i = 0; i < points.size(); ++i)
    task = task && tasks::point_to_target("p" + std::to_string(i),
                                          tasks::Target::fixed(project(points[i], cdMo)));
  return task;
}

//! ViSP's free camera 4 cm (and `offset`'s turn) off the desired view cdMo of the square,
//! commanded by twists, with the servo tests' exploration step and Broyden alpha.
struct CameraFixture {
  vpHomogeneousMatrix cdMo = vpHomogeneousMatrix(0.0, 0.0, 0.75, 0.0, 0.0, 0.0);
  vpSimulatorCamera robot;
  CameraFixture(const vpHomogeneousMatrix& offset = vpHomogeneousMatrix(0.03, -0.02, 0.04, 0, 0,
                                                                        0)) {
    robot.setSamplingTime(0.04);
    robot.setPosition((offset * cdMo).inverse());  // wMc, object at the world origin
  }
  vs::Observe observe() {
    return [this](tasks::Views& views) {
      observe_square(robot, views);
      return true;
    };
  }
  vs::ServoParams params() const {
    vs::ServoParams p;
    p.mode = vs::CommandMode::CameraTwist;
    p.exploration.step = 0.005;
    p.broyden.alpha = 0.5;
    return p;
  }
};

}  // namespace vistask::vs::test
