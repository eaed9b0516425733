#include <vistask/config/scene_file.hpp>

#include <memory>

#include <vistask/core/error.hpp>
#include <vistask/robots/arms/arm_models.hpp>

#include "task_detail.hpp"
#include "yaml_reader.hpp"

namespace vistask::config {

namespace {

// The arms of make_hexagon_scene(arm_name), built the same way.
std::shared_ptr<const robots::ArmKinematics> arm_model(const detail::Node& n) {
  const std::string name = n.string();
  if (name == "wam") return std::make_shared<const robots::DhKinematics>(robots::barrett_wam());
  if (name == "jaco") return std::make_shared<const robots::DhKinematics>(robots::kinova_jaco());
  if (name == "viper850") return robots::viper850();
  n.fail("'" + name + "' is not wam, jaco or viper850");
}

robots::HexagonSceneParams scene_params(const detail::Node& n, unsigned dof) {
  n.expect_map({"grasp_w", "approach_w", "closing_w", "apothem", "length", "contact_depth",
                "approach_offset", "pregrasp_back", "pregrasp_up", "camera_distance",
                "camera_elevation_deg", "baseline", "intrinsics", "q_seed"});
  robots::HexagonSceneParams p;
  p.grasp_w = n.at("grasp_w").vector3();
  p.approach_w = n.at("approach_w").vector3();
  if (p.approach_w.frobeniusNorm() < 1e-9) n.at("approach_w").fail("has no direction");
  if (const auto c = n.find("closing_w")) p.closing_w = c->vector3();
  for (const auto& [key, value] : {std::pair<const char*, double*>{"apothem", &p.apothem},
                                   {"length", &p.length},
                                   {"contact_depth", &p.contact_depth},
                                   {"approach_offset", &p.approach_offset},
                                   {"camera_distance", &p.camera_distance},
                                   {"baseline", &p.baseline}})
    if (const auto v = n.find(key)) *value = v->positive();
  if (const auto v = n.find("pregrasp_back")) p.pregrasp_back = v->number();
  if (const auto v = n.find("pregrasp_up")) p.pregrasp_up = v->number();
  if (const auto v = n.find("camera_elevation_deg")) {
    p.camera_elevation_deg = v->number();
    if (!(p.camera_elevation_deg > 0.0 && p.camera_elevation_deg < 90.0))
      v->fail(format_value(p.camera_elevation_deg) + " is not in (0, 90) [deg]");
  }
  if (const auto v = n.find("intrinsics")) p.intrinsics = v->intrinsics();
  if (const auto v = n.find("q_seed")) {
    const std::vector<double> q = v->numbers(dof);
    p.q_seed.resize(dof);
    for (unsigned i = 0; i < dof; ++i) p.q_seed[i] = q[i];
  }
  try {
    p.validate();
  } catch (const Error& e) {
    n.fail(e.what());
  }
  return p;
}

}  // namespace

HexagonSceneFile read_hexagon_scene_file(const std::string& path) {
  const detail::Node root = detail::root(path);
  root.expect_map({"arm", "scene", "rig", "stages"});
  const auto arm = arm_model(root.at("arm"));
  const detail::Node scene = root.at("scene");
  const robots::HexagonSceneParams params = scene_params(scene, arm->dof());
  HexagonSceneFile out = [&] {
    try {
      return HexagonSceneFile{root.at("arm").string(), robots::make_hexagon_scene(arm, params), {}};
    } catch (const Error& e) {
      scene.fail(e.what());
    }
  }();
  if (const auto rig = root.find("rig")) {
    rig->expect_map({"cameras"});
    const detail::Node list = rig->at("cameras");
    out.scene.rig = robots::CameraRig(detail::cameras(list));
    // Every marker in every camera at the grasp and the pre-grasp, as make_hexagon_scene
    // checks for its own cameras.
    for (const vpColVector* q : {&out.scene.q_goal, &out.scene.q_pregrasp}) {
      const tasks::Views views = out.scene.rig.project(arm->fMe(*q), out.scene.markers);
      for (std::size_t c = 0; c < views.camera_count(); ++c)
        if (views[c].size() != out.scene.markers.size())
          list[c].fail("camera '" + out.scene.rig.camera(c).name +
                       "' does not see every marker at the " +
                       (q == &out.scene.q_goal ? "grasp" : "pre-grasp") + " pose");
    }
  }
  out.sequence = detail::stages(root.at("stages"), out.scene.feature_names());
  return out;
}

}  // namespace vistask::config
