#include <vistask/robots/scenes/hexagon_scene.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

#include <vistask/core/error.hpp>
#include <vistask/core/look_at.hpp>
#include <vistask/core/rotation.hpp>
#include <vistask/robots/arms/arm_models.hpp>

namespace vistask::robots {

namespace {

vpTranslationVector normalised(const vpTranslationVector& v, const char* what) {
  const double n = v.frobeniusNorm();
  if (!(n > 1e-9) || !std::isfinite(n))
    throw Error(std::string("HexagonSceneParams: ") + what + " has no direction");
  return v / n;
}

vpTranslationVector cross(const vpTranslationVector& a, const vpTranslationVector& b) {
  return vpTranslationVector::cross(a, b);
}

double dot(const vpTranslationVector& a, const vpTranslationVector& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

// Column j of a rotation matrix: the direction of axis j of the rotated frame.
vpTranslationVector axis(const vpRotationMatrix& R, unsigned j) {
  return vpTranslationVector(R[0][j], R[1][j], R[2][j]);
}

// Pose of the grasp frame g in w from the approach (z_g) and closing (y_g) directions.
vpHomogeneousMatrix grasp_pose(const HexagonSceneParams& p) {
  const vpTranslationVector z = normalised(p.approach_w, "approach_w");
  vpTranslationVector y = p.closing_w - z * dot(p.closing_w, z);
  y = normalised(y, "closing_w (after removing its approach component)");
  const vpTranslationVector x = cross(y, z);
  return vpHomogeneousMatrix(p.grasp_w, rotation_from_axes(x, y, z));
}

Marker at_e(const std::string& name, double x, double y, double z) {
  return {name, Attachment::EndEffector, vpTranslationVector(x, y, z)};
}

Marker at_w(const std::string& name, const vpHomogeneousMatrix& wMg, double x, double y, double z) {
  vpHomogeneousMatrix gMp(vpTranslationVector(x, y, z), vpRotationMatrix());
  return {name, Attachment::World, (wMg * gMp).getTranslationVector()};
}

vpColVector middle_of_range(const ArmKinematics& arm) {
  const vpColVector lo = arm.q_min(), hi = arm.q_max();
  vpColVector q(arm.dof());
  for (unsigned i = 0; i < arm.dof(); ++i) q[i] = 0.5 * (lo[i] + hi[i]);
  return q;
}

}  // namespace

void HexagonSceneParams::validate() const {
  auto positive = [](double v, const char* name) {
    if (!std::isfinite(v) || !(v > 0.0)) {
      std::ostringstream msg;
      msg << "HexagonSceneParams: " << name << " = " << v << " must be positive";
      throw Error(msg.str());
    }
  };
  positive(apothem, "apothem");
  positive(length, "length");
  positive(contact_depth, "contact_depth");
  positive(approach_offset, "approach_offset");
  positive(camera_distance, "camera_distance");
  positive(baseline, "baseline");
  if (!(camera_elevation_deg > 0.0 && camera_elevation_deg < 90.0)) {
    std::ostringstream msg;
    msg << "HexagonSceneParams: camera_elevation_deg = " << camera_elevation_deg
        << " must be in (0, 90)";
    throw Error(msg.str());
  }
  if (!std::isfinite(pregrasp_back) || !std::isfinite(pregrasp_up))
    throw Error("HexagonSceneParams: pregrasp offsets must be finite");
  if (contact_depth - 0.6 * length <= 0.0)
    throw Error(
        "HexagonSceneParams: contact_depth must exceed 0.6 * length (p2, p4 lie behind "
        "the bar on the fingers)");
  grasp_pose(*this);  // checks the directions
}

HexagonScene make_hexagon_scene(std::shared_ptr<const ArmKinematics> arm,
                                const HexagonSceneParams& params) {
  if (!arm) throw Error("make_hexagon_scene: the arm model is null");
  params.validate();
  const vpHomogeneousMatrix wMg = grasp_pose(params);
  const vpColVector seed =
      params.q_seed.size() == arm->dof() ? params.q_seed : middle_of_range(*arm);

  const auto q_goal = solve_ik(*arm, wMg, seed);
  if (!q_goal) {
    std::ostringstream msg;
    msg << "make_hexagon_scene: " << arm->name() << " cannot reach the grasp pose at "
        << params.grasp_w.t();
    throw Error(msg.str());
  }
  const vpTranslationVector z_g = axis(wMg.getRotationMatrix(), 2);
  vpHomogeneousMatrix wMe_pre = wMg;
  wMe_pre.insert(vpTranslationVector(wMg.getTranslationVector() - z_g * params.pregrasp_back +
                                     vpTranslationVector(0, 0, params.pregrasp_up)));
  const auto q_pre = solve_ik(*arm, wMe_pre, *q_goal);
  if (!q_pre)
    throw Error("make_hexagon_scene: " + arm->name() + " cannot reach the pre-grasp pose");

  HexagonScene scene{arm, *q_goal, *q_pre, wMg, {}, CameraRig({}), params};

  // Gripper markers in e (= g at the goal); hexagon points in w through wMg.
  const double a = params.apothem, r = 2.0 * a / std::sqrt(3.0), zc = params.contact_depth;
  const double z_front = zc - 0.5 * params.length, z_back = zc + 0.5 * params.length;
  const double z_p2 = zc - 0.6 * params.length - 0.02;
  scene.markers = {
      at_e("p1", 0.0, a, zc),
      at_e("p2", r / 2, a, z_p2),
      at_e("p3", 0.0, -a, zc),
      at_e("p4", r / 2, -a, z_p2),
      at_w("p5", wMg, 0.0, a, zc),
      at_w("p6", wMg, 0.0, -a, zc),
      at_w("h1", wMg, r / 2, a, z_front),
      at_w("h2", wMg, r / 2, a, z_back),
      at_w("h3", wMg, r / 2, -a, z_front),
      at_w("h4", wMg, r / 2, -a, z_back),
      at_w("p5_pre", wMg, 0.0, a, zc - params.approach_offset),
      at_w("p6_pre", wMg, 0.0, -a, zc - params.approach_offset),
  };

  // Two cameras beside and above the approach path, looking at its middle; their baseline
  // runs along the approach direction. "up" in the images is the approach direction.
  const vpRotationMatrix wRg = wMg.getRotationMatrix();
  const vpTranslationVector y_g = axis(wRg, 1), up_g = axis(wRg, 0) * -1.0;
  const vpTranslationVector target =
      (wMg *
       vpHomogeneousMatrix(
           vpTranslationVector(0, 0, zc - 0.5 * (params.approach_offset + params.pregrasp_back)),
           vpRotationMatrix()))
          .getTranslationVector();
  const double elevation = params.camera_elevation_deg * M_PI / 180.0;
  const vpTranslationVector side = y_g * std::cos(elevation) + up_g * std::sin(elevation);
  std::vector<Camera> cameras;
  const char* names[2] = {"left", "right"};
  for (int k = 0; k < 2; ++k) {
    const double shift = (k == 0 ? -0.5 : 0.5) * params.baseline;
    const vpTranslationVector eye = target + side * params.camera_distance + z_g * shift;
    Camera cam;
    cam.name = names[k];
    cam.intrinsics = params.intrinsics;
    cam.mount = Mount::EyeToHand;
    cam.pose = look_at(eye, target, z_g);
    cameras.push_back(cam);
  }
  scene.rig = CameraRig(std::move(cameras));

  for (const vpColVector* q : {&scene.q_goal, &scene.q_pregrasp}) {
    const tasks::Views views = scene.rig.project(arm->fMe(*q), scene.markers);
    for (std::size_t c = 0; c < views.camera_count(); ++c)
      if (views[c].size() != scene.markers.size())
        throw Error("make_hexagon_scene: some markers are outside camera '" +
                    scene.rig.camera(c).name + "' at the " +
                    (q == &scene.q_goal ? "grasp" : "pre-grasp") + " pose");
  }
  return scene;
}

HexagonScene make_hexagon_scene(const std::string& arm_name) {
  // Grasp positions chosen in each arm's workspace so that the grasp and pre-grasp
  // configurations keep at least 0.7 rad from every joint limit.
  HexagonSceneParams p;
  p.approach_w = vpTranslationVector(1.0, 0.0, -0.7);
  if (arm_name == "wam") {
    p.grasp_w = vpTranslationVector(0.60, 0.0, 0.10);
    return make_hexagon_scene(std::make_shared<const DhKinematics>(barrett_wam()), p);
  }
  if (arm_name == "jaco") {
    p.grasp_w = vpTranslationVector(0.60, 0.0, 0.45);
    return make_hexagon_scene(std::make_shared<const DhKinematics>(kinova_jaco()), p);
  }
  if (arm_name == "viper850") {
    p.grasp_w = vpTranslationVector(0.60, 0.0, 0.45);
    return make_hexagon_scene(viper850(), p);
  }
  throw Error("make_hexagon_scene: unknown arm '" + arm_name + "' (wam, jaco or viper850)");
}

tasks::Task HexagonScene::grasp_task() const {
  return tasks::point_to_point("p1", "p5") && tasks::point_to_point("p3", "p6") &&
         tasks::point_to_line("p2", "h1", "h2") && tasks::point_to_line("p4", "h3", "h4");
}

tasks::Task HexagonScene::approach_task() const {
  return tasks::point_to_point("p1", "p5_pre") && tasks::point_to_point("p3", "p6_pre") &&
         tasks::point_to_line("p2", "h1", "h2") && tasks::point_to_line("p4", "h3", "h4");
}

std::vector<std::string> HexagonScene::feature_names() const {
  return robots::feature_names(markers);
}

std::vector<Marker> HexagonScene::gripper_markers() const {
  std::vector<Marker> out;
  for (const Marker& m : markers)
    if (m.attachment == Attachment::EndEffector) out.push_back(m);
  return out;
}

namespace {
double max_marker_distance(const std::vector<Marker>& gripper, const vpHomogeneousMatrix& wMe,
                           const vpHomogeneousMatrix& wMe_ref) {
  double worst = 0.0;
  for (const Marker& m : gripper)
    worst = std::max(worst, (m.position_w(wMe) - m.position_w(wMe_ref)).frobeniusNorm());
  return worst;
}
}  // namespace

double HexagonScene::gripper_error_m(const vpHomogeneousMatrix& wMe) const {
  return max_marker_distance(gripper_markers(), wMe, wMe_goal);
}

double HexagonScene::approach_error_m(const vpHomogeneousMatrix& wMe) const {
  const vpTranslationVector z_g = axis(wMe_goal.getRotationMatrix(), 2);
  vpHomogeneousMatrix wMe_approach = wMe_goal;
  wMe_approach.insert(
      vpTranslationVector(wMe_goal.getTranslationVector() - z_g * params.approach_offset));
  return max_marker_distance(gripper_markers(), wMe, wMe_approach);
}

}  // namespace vistask::robots
