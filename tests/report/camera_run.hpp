#pragma once
// A real servo run for the report tests: ViSP's free-flying camera servoed by calibrated
// IBVS onto four points of a square (the scenario of ViSP's tutorial-ibvs-4pts), in two
// stages (approach to 5 px, then 0.5 px), with a StageLog on the loop from its first step.

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <visp3/core/vpMath.h>
#include <visp3/core/vpMeterPixelConversion.h>
#include <visp3/core/vpPoint.h>
#include <visp3/robot/vpSimulatorCamera.h>

#include <vistask/report/stage_log.hpp>
#include <vistask/vs/interaction.hpp>
#include <vistask/vs/servo_loop.hpp>

namespace vistask::report::testing {

struct CameraRun {
  vpCameraParameters cam{800.0, 800.0, 320.0, 240.0};
  std::vector<vpImagePoint> desired;
  std::shared_ptr<StageLog> log = std::make_shared<StageLog>();
  vs::Trace trace;
  std::vector<vs::StageResult> results;
  vs::Sequence sequence;
};

inline CameraRun run_camera() {
  CameraRun out;
  const vpHomogeneousMatrix cdMo(0, 0, 0.75, 0, 0, 0);
  const vpHomogeneousMatrix cMo0(0.15, -0.1, 1., vpMath::rad(10), vpMath::rad(-10),
                                 vpMath::rad(50));
  std::vector<vpPoint> points = {vpPoint(-0.1, -0.1, 0), vpPoint(0.1, -0.1, 0),
                                 vpPoint(0.1, 0.1, 0), vpPoint(-0.1, 0.1, 0)};
  vpSimulatorCamera robot;
  robot.setSamplingTime(0.040);
  const vpHomogeneousMatrix wMo = robot.getPosition() * cMo0;
  const vpCameraParameters cam = out.cam;
  auto pixel = [&cam](const vpPoint& p) {
    vpImagePoint ip;
    vpMeterPixelConversion::convertPoint(cam, p.get_x(), p.get_y(), ip);
    return ip;
  };
  std::map<std::string, std::size_t> index;
  tasks::Task task;
  for (std::size_t i = 0; i < points.size(); ++i) {
    points[i].track(cdMo);
    const std::string p = "p" + std::to_string(i);
    index[p] = i;
    out.desired.push_back(pixel(points[i]));
    task = task && tasks::point_to_target(p, tasks::Target::fixed(pixel(points[i])));
  }
  auto observe = [&](tasks::Views& views) {
    const vpHomogeneousMatrix cMo = robot.getPosition().inverse() * wMo;
    views = tasks::Views(1);
    for (std::size_t i = 0; i < points.size(); ++i) {
      points[i].track(cMo);
      views[0].set("p" + std::to_string(i), pixel(points[i]));
    }
    return true;
  };
  auto depth = [&](std::size_t, const std::string& f) -> std::optional<double> {
    return points[index.at(f)].get_Z();
  };
  vs::ServoParams params;
  params.dt = 0.040;
  params.mode = vs::CommandMode::CameraTwist;
  params.law.lambda = 0.5;
  params.source = vs::JacobianSource::Model;
  params.model.features = vs::eye_in_hand_points({cam}, depth);
  vs::ServoLoop loop(robot, observe, params);
  loop.add_observer(out.log);
  out.sequence.then({"approach", task, 5.0, 500}).then({"final", task, 0.5, 500});
  for (std::size_t i = 0; i < out.sequence.size(); ++i)
    out.results.push_back(loop.run(out.sequence[i]));
  out.trace = loop.trace();
  return out;
}

}  // namespace vistask::report::testing
