#pragma once
// A real servo run for the report tests: ViSP's free-flying camera servoed by calibrated
// IBVS onto four points of a square (the scenario of ViSP's tutorial-ibvs-4pts), in two
// stages (approach to 5 px, then 0.5 px), with a StageLog on the loop from its first step.

#include <memory>
#include <string>
#include <vector>

#include <vistask/report/stage_log.hpp>
#include <vistask/vs/servo_loop.hpp>

#include "../../examples/common/four_points.hpp"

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
  examples::FourPoints scene(out.cam);
  out.desired = scene.desired();
  const tasks::Task& task = scene.task();
  const vs::ServoParams params = scene.ibvs_params();
  vs::ServoLoop loop(scene.robot(), scene.observe(), params);
  loop.add_observer(out.log);
  out.sequence.then({"approach", task, 5.0, 500}).then({"final", task, 0.5, 500});
  for (std::size_t i = 0; i < out.sequence.size(); ++i)
    out.results.push_back(loop.run(out.sequence[i]));
  out.trace = loop.trace();
  return out;
}

}  // namespace vistask::report::testing
