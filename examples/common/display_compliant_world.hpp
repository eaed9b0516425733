#pragma once
//! \file display_compliant_world.hpp
//! The display interface's Compliant mode on the dynamic WAM, for example 11, study 3 and
//! their tests. The arm is the WAM with the two-finger gripper behind its vpRobot
//! joint-velocity drive (robots::DynamicJointDrive, 1 kHz under 25 Hz servo periods), the
//! joint loop's stiffness floored at thesis Table 6.1's WAM gains with a lead of 0.3 rad
//! (InnerLoopParams::min_stiffness, max_lead: docs/dynamics.md, the wrist turns nothing
//! without them). Its DynamicWorld holds a drawer (robots::DrawerParams) whose handle faces
//! the robot's base, and a jar's lid (robots::JarLidParams) beside it; the scene's RGB-D
//! sensor k renders both at their joints' positions (robots::SceneView), so the interface
//! is clicked on what the world really shows.
//!
//! The interface's Compliant seams are wired here:
//!   surface_normal   PCL's integral-image normal (perception::IntegralNormalEstimator,
//!                    Average 3D Gradient as thesis §5.2.2.3) at the clicked pixel;
//!   compliant_align  one stage: release what the gripper holds, lift straight up, over the
//!                    surface, down onto it facing it, close the fingers, done once the
//!                    grasp's weld holds (ApproachTerm below);
//!   compliant_run    the pull or push (pull_stage), or the turn (rotate_stage), of
//!                    compliant_tasks.hpp on the servo loop's admittance mode.
//! Facing the surface (thesis §5.2.1.5, "the end-effector is aligned facing ..."): the
//! gripper's axis z_c points down in both cases, which is how the WAM's fingers take a bar
//! from above; a handle (a normal within 37 deg of horizontal) is pinched front and back,
//! the fingers closing along the normal's horizontal part (a drawer slides horizontally);
//! a lid (a normal within 37 deg of vertical) is taken at the centroid of its top face
//! (the cloud's points around the click on the click's plane), the fingers closing along
//! x_w (or -x_w, whichever turns the wrist less), to which the jar's square lid stands
//! square.
//!
//! Frames: the world's base frame f is the arm's base w; c is the tool point between the
//! fingers (the loop's commanded frame, identity model Jacobian for CAMERA_FRAME twists);
//! k the RGB-D sensor (ViSP camera axes).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpRGBa.h>

#include <vistask/core/error.hpp>
#include <vistask/core/look_at.hpp>
#include <vistask/interfaces/display/compliant_tasks.hpp>
#include <vistask/interfaces/display/display_interface.hpp>
#include <vistask/perception/cloud.hpp>
#include <vistask/perception/normals.hpp>
#include <vistask/robots/arms/arm_models.hpp>
#include <vistask/robots/arms/dh_kinematics.hpp>
#include <vistask/robots/arms/joint_drive.hpp>
#include <vistask/robots/arms/simulated_arm.hpp>
#include <vistask/robots/dynamics/arm_models.hpp>
#include <vistask/robots/dynamics/dynamic_joint_drive.hpp>
#include <vistask/robots/dynamics/dynamic_world.hpp>
#include <vistask/robots/dynamics/scene_view.hpp>
#include <vistask/robots/dynamics/tool_model.hpp>
#include <vistask/robots/rgbd/rgbd_sensor.hpp>

#include <vistask/tasks/cartesian.hpp>
#include <vistask/tasks/primitive.hpp>
#include <vistask/tasks/task.hpp>
#include <vistask/vs/servo_loop.hpp>
#include "recording_drive.hpp"

namespace vistask::examples {

namespace display = interfaces::display;

//! The grasp approach as the align stage runs it, decided afresh from the pose each step:
//!   Release  while the gripper still holds something or has not opened: hold still;
//!   Lift     straight up to the pre-grasp height (the fingers rise out of what they held);
//!   Over     to the pre-grasp point above the grasp point, turning to face the surface;
//!   Down     onto the grasp point.
struct ApproachPlan {
  enum class Phase { Release, Lift, Over, Down };
  //! The grasp point and the pre-grasp point above it, in f [m].
  vpTranslationVector grasp_f, pre_f;
  //! The gripper's axes z_c and x_c (the fingers' closing axis) facing the surface, in f.
  vpColVector z_f, x_f;
  //! True once nothing is held and the fingers are open.
  std::function<bool()> released;
  //! Over ends within this horizontal distance and angle of the pre-grasp [m, rad].
  double over_radius{0.01};
  double over_angle{0.05};

  Phase phase(const vpHomogeneousMatrix& fMc) const {
    if (released && !released()) return Phase::Release;
    const double dx = fMc[0][3] - grasp_f[0], dy = fMc[1][3] - grasp_f[1];
    const bool above = std::hypot(dx, dy) < over_radius;
    double c = 0.0;
    for (unsigned i = 0; i < 3; ++i) c += fMc[i][2] * z_f[i] + fMc[i][0] * x_f[i];
    const bool facing = c > 2.0 * std::cos(over_angle);
    if (above && facing) return Phase::Down;
    if (fMc[2][3] < pre_f[2] - 0.01 && !above) return Phase::Lift;
    return Phase::Over;
  }
};

//! One part of the approach as a Cartesian term on the pose "fMc": the position of c
//! (Metre, 3 rows, against the phase's point: the pose's own in Release, straight above it
//! in Lift, the pre-grasp in Over, the grasp point in Down), or the alignment of c's axis z
//! or x with the plan's (Radian, 3 rows, e = fRc x_c - d; d the axis's own until Over).
//! The Jacobians against the twist of c in c are FramePosition's [fRc 0] and
//! AxisAlignment's [0 -fRc [x_c]x] (tasks/cartesian.hpp).
class ApproachTerm final : public tasks::Primitive {
 public:
  enum class Part { Position, AxisZ, AxisX };
  ApproachTerm(std::shared_ptr<const ApproachPlan> plan, Part part)
      : plan_(std::move(plan)), part_(part) {}
  std::string name() const override {
    return part_ == Part::Position ? "approach_position"
                                   : (part_ == Part::AxisZ ? "approach_axis_z" : "approach_axis_x");
  }
  tasks::Space space() const override { return tasks::Space::Cartesian; }
  tasks::Unit unit() const override {
    return part_ == Part::Position ? tasks::Unit::Metre : tasks::Unit::Radian;
  }
  std::size_t rows() const override { return 3; }
  tasks::Decidability decidability() const override { return tasks::Decidability::Euclidean; }
  std::size_t constrained_dof(std::size_t) const override {
    return part_ == Part::Position ? 3 : 2;
  }
  std::string twist_frame() const override { return "c"; }
  bool time_varying() const override { return false; }

  tasks::EvalResult evaluate(const tasks::EvalContext& ctx, double* e) const override {
    const vpHomogeneousMatrix* M = ctx.views.pose("fMc");
    if (M == nullptr) return tasks::EvalResult::with(tasks::EvalStatus::PoseMissing, "fMc");
    const ApproachPlan::Phase ph = plan_->phase(*M);
    if (part_ == Part::Position) {
      vpTranslationVector goal(M->getTranslationVector());
      if (ph == ApproachPlan::Phase::Lift) goal[2] = plan_->pre_f[2];
      if (ph == ApproachPlan::Phase::Over) goal = plan_->pre_f;
      if (ph == ApproachPlan::Phase::Down) goal = plan_->grasp_f;
      for (unsigned i = 0; i < 3; ++i) e[i] = (*M)[i][3] - goal[i];
      return {};
    }
    const unsigned col = part_ == Part::AxisZ ? 2 : 0;
    const vpColVector& d = part_ == Part::AxisZ ? plan_->z_f : plan_->x_f;
    const bool turn = ph == ApproachPlan::Phase::Over || ph == ApproachPlan::Phase::Down;
    for (unsigned i = 0; i < 3; ++i) e[i] = turn ? (*M)[i][col] - d[i] : 0.0;
    return {};
  }

  tasks::EvalResult twist_jacobian(const tasks::EvalContext& ctx, double* J) const override {
    const vpHomogeneousMatrix* M = ctx.views.pose("fMc");
    if (M == nullptr) return tasks::EvalResult::with(tasks::EvalStatus::PoseMissing, "fMc");
    for (unsigned r = 0; r < 3; ++r)
      for (unsigned c = 0; c < 6; ++c) J[6 * r + c] = 0.0;
    if (part_ == Part::Position) {
      for (unsigned r = 0; r < 3; ++r)
        for (unsigned c = 0; c < 3; ++c) J[6 * r + c] = (*M)[r][c];
      return {};
    }
    // d(fRc x)/dt = fRc (w x x) = -fRc [x]x w, x the unit axis of c (z or x).
    const unsigned col = part_ == Part::AxisZ ? 2 : 0;
    double X[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};  // [x]x
    const double x[3] = {col == 0 ? 1.0 : 0.0, 0.0, col == 2 ? 1.0 : 0.0};
    X[0][1] = -x[2], X[0][2] = x[1], X[1][0] = x[2], X[1][2] = -x[0], X[2][0] = -x[1],
    X[2][1] = x[0];
    for (unsigned r = 0; r < 3; ++r)
      for (unsigned c = 0; c < 3; ++c) {
        double s = 0.0;
        for (unsigned k = 0; k < 3; ++k) s += (*M)[r][k] * X[k][c];
        J[6 * r + 3 + c] = -s;
      }
    return {};
  }

  bool same_as(const Primitive& other) const override {
    const auto* o = dynamic_cast<const ApproachTerm*>(&other);
    return o != nullptr && o->plan_ == plan_ && o->part_ == part_;
  }

 private:
  std::shared_ptr<const ApproachPlan> plan_;
  Part part_;
};

//! What varies between runs of the compliant world (study 3 draws them; the defaults are
//! example 11's).
struct CompliantWorldParams {
  //! The arm's start pose [rad] (the gripper pointing down over the floor of its
  //! workspace, gripper_rig.hpp's).
  vpColVector q0{std::vector<double>{0.0, 0.5, 0.0, 1.8, 0.0, 0.8, 0.0}};
  //! The drawer's Coulomb friction [N] (robots::DrawerParams: 3 N, wooden runners).
  double drawer_coulomb{3.0};
  //! The lid: breakaway torque [N m] and the turn after which it is loose [rad]. 0.9 rad:
  //! a jar whose thread lets go within a sixth of a turn past its breakaway (the world's
  //! default turn and a half needs the wrist to let go and take the lid again, which the
  //! interface's repeated turns about one grasp do not do).
  double lid_breakaway{1.2};
  double lid_loose_angle{0.9};
  //! Seed of the sensor's depth noise.
  std::uint64_t seed{1};
};

class CompliantWorld {
 public:
  //! The servo period [s] and the compliant stages' settings: 20 N pulls, 2 N m turns.
  static constexpr double kDt = 0.04;
  //! How long one turn runs before the user lets go (the interface's compliant/active,
  //! then compliant/adjust for the next) [s].
  static constexpr double kTurnTime = 3.0;

  explicit CompliantWorld(const CompliantWorldParams& wp = {})
      : wp_(wp),
        drive_(std::make_shared<robots::DynamicJointDrive>(robots::barrett_wam_dynamics(),
                                                           inner_loop())),
        robot(std::make_shared<const robots::DhKinematics>(robots::barrett_wam()),
              vpHomogeneousMatrix(), kDt),
        world(drive_->arm().world()),
        arm(drive_->arm()),
        view_(world),
        sensor_(sensor_params(wp.seed)),
        normals_(normal_params()) {
    arm.attach_tool(robots::two_finger_gripper());
    recorder_ = std::make_shared<RecordingDrive>(drive_);
    robot.set_joint_drive(recorder_);
    robot.setPosition(vpRobot::JOINT_STATE, wp.q0);
    robot.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
    robot.set_eMc(arm.tool().eMt);
    hold(0.2);
    place_objects();
    params = loop_params();
    loop = std::make_unique<vs::ServoLoop>(robot, observe(), params);
    display::DisplayHooks h;
    h.hand_w = [this] { return arm.fMt().getTranslationVector(); };
    // Only the Compliant mode is on the cycle here: the object modes' trajectory is unused.
    h.move_to = [](const display::Waypoint& w) {
      vs::Stage s("move", tasks::frame_position("fMc", "c", w.p_w), 0.5, 500);
      s.tolerance_m = 0.002;
      return s;
    };
    h.surface_normal = [this](const display::ClickPoint& c, const display::SceneFrame& f) {
      return surface_normal(c, f);
    };
    h.compliant_align = [this](const display::CompliantTarget& t) { return align_stage(t); };
    h.compliant_run = [this](const display::CompliantTarget& t, display::CompliantAction a) {
      return run_stage(t, a);
    };
    display::DisplayParams dp;
    dp.cycle = {display::Mode::Compliant};
    ui = std::make_unique<display::DisplayInterface>(std::move(h), dp);
    render();
    ui->start();
  }

  // ---- the world -------------------------------------------------------------------------

  const robots::DrawerParams& drawer() const { return drawer_; }
  const robots::JarLidParams& lid() const { return lid_; }
  double drawer_opening() const { return world.joint_position("drawer"); }
  double lid_angle() const { return world.joint_position("lid"); }
  //! The lid is loose once turned past its loose angle (its friction then gone).
  bool lid_loose() const { return lid_angle() >= lid_.loose_angle; }
  //! The force along the pull axis that the world holds the gripper back with [N] (positive
  //! against a pull), and the torque about the lid's axis [N m].
  double pull_force() const {
    const vpColVector w = arm.sensor_wrench_e();  // e's axes are c's (eMt translates)
    const vpColVector a = in_c(drawer_axis_f());
    return -(w[0] * a[0] + w[1] * a[1] + w[2] * a[2]);
  }
  double lid_torque() const {
    const vpColVector w = arm.sensor_wrench_e();
    const vpColVector a = in_c(vpColVector{0.0, 0.0, 1.0});
    return -(w[3] * a[0] + w[4] * a[1] + w[5] * a[2]);
  }
  vpColVector drawer_axis_f() const {
    return vpColVector{drawer_.fMd[0][0], drawer_.fMd[1][0], drawer_.fMd[2][0]};
  }

  //! The pixel of the sensor's image where a point of f projects.
  vpImagePoint pixel_f(const vpTranslationVector& p_f) const {
    const vpTranslationVector p = wMk_.inverse() * p_f;
    const vpCameraParameters& c = sensor_.params().intrinsics;
    return vpImagePoint(c.get_v0() + c.get_py() * p[1] / p[2],
                        c.get_u0() + c.get_px() * p[0] / p[2]);
  }
  //! The centres of the handle bar's front face (the closed drawer's) and of the lid's top.
  vpTranslationVector handle_front_f() const {
    const double x = 0.5 * drawer_.size[0] + drawer_.handle_gap + drawer_.handle_size[0];
    return drawer_.fMd * vpTranslationVector(x, 0.0, 0.0);
  }
  vpTranslationVector lid_top_f() const {
    return lid_.fMl * vpTranslationVector(0.0, 0.0, 0.5 * lid_.size[2]);
  }

  //! Renders the sensor's frame of the world now and gives it to the interface.
  void render() {
    view_.update(solids_);
    sensor_.render(solids_, wMk_, rgbd_);
    perception::cloud_from_depth(rgbd_.depth, rgbd_.colour, rgbd_.intrinsics, cloud_);
    display::SceneFrame f;
    f.cloud = cloud_;
    f.wMk = wMk_;
    ui->update_scene(std::move(f));
    normal_image_.normals.clear();
  }
  //! The last frame's registered depth as a cloud in k, and its colour image.
  const perception::OrganisedCloud& cloud() const { return cloud_; }
  const vpImage<vpRGBa>& colour() const { return rgbd_.colour; }
  const vpHomogeneousMatrix& wMk() const { return wMk_; }

  //! The joint velocity commanded in the last servo period [rad/s].
  const vpColVector& commanded() const { return recorder_->command(); }
  //! The stages' joint readout.
  vpColVector q() const { return robot.q(); }

  //! Holds the arm still for `seconds` (waiting states do it through the interface).
  void hold(double seconds) {
    for (int k = 0; k < static_cast<int>(std::lround(seconds / kDt)); ++k)
      robot.setVelocity(vpRobot::JOINT_STATE, vpColVector(7, 0.0));
  }

  // ---- the seams -------------------------------------------------------------------------

  //! The surface normal at the lifted pixel, in k, from the integral-image normals within
  //! kNormalWindow px of it: their mean, then the mean of those within 40 deg of it (the
  //! clicked face's, not a neighbouring face's); none where the window has none (no depth,
  //! the image's border). One pixel's normal on the handle's 1 cm of front face seen at
  //! 0.9 m is off by up to 17 deg in the sensor's depth noise, and a pixel at the face's
  //! edge has none; the window's mean is within a few degrees.
  std::optional<vpTranslationVector> surface_normal(const display::ClickPoint& c,
                                                    const display::SceneFrame& f) {
    if (!c.ok()) return std::nullopt;
    if (normal_image_.normals.empty()) normals_.compute(f.cloud, normal_image_);
    const int w = int(normal_image_.width), h = int(normal_image_.height);
    const auto mean_within = [&](const vpTranslationVector* ref) {
      vpTranslationVector sum(0, 0, 0);
      for (int v = std::max(0, c.v - kNormalWindow); v <= std::min(h - 1, c.v + kNormalWindow); ++v)
        for (int u = std::max(0, c.u - kNormalWindow); u <= std::min(w - 1, c.u + kNormalWindow);
             ++u) {
          const perception::SurfaceNormal& n = normal_image_.at(unsigned(u), unsigned(v));
          if (!n.valid()) continue;
          const vpTranslationVector nv(n.nx, n.ny, n.nz);
          if (ref == nullptr || nv[0] * (*ref)[0] + nv[1] * (*ref)[1] + nv[2] * (*ref)[2] >
                                    std::cos(40.0 * M_PI / 180.0))
            sum = sum + nv;
        }
      return sum;
    };
    const vpTranslationVector all = mean_within(nullptr);
    if (all.frobeniusNorm() < 1e-9) return std::nullopt;
    const vpTranslationVector ref = all * (1.0 / all.frobeniusNorm());
    const vpTranslationVector face = mean_within(&ref);
    if (face.frobeniusNorm() < 1e-9) return ref;
    return face * (1.0 / face.frobeniusNorm());
  }

  //! The align stage for a clicked surface (see the file's comment).
  vs::Stage align_stage(const display::CompliantTarget& t) {
    auto plan = std::make_shared<ApproachPlan>();
    const vpTranslationVector n = t.normal_w;
    const bool top = std::abs(n[2]) > 0.8;
    plan->z_f = vpColVector{0.0, 0.0, -1.0};
    if (top) {
      plan->x_f = vpColVector{1.0, 0.0, 0.0};
      plan->grasp_f = top_face_centre(t.point_w, n) - vpTranslationVector(0.0, 0.0, kLidGraspDepth);
    } else {
      vpColVector h{n[0], n[1], 0.0};
      if (h.frobeniusNorm() < 1e-6) h = vpColVector{1.0, 0.0, 0.0};
      plan->x_f = h.normalize();
      // The handle is what stands out of the face it is on: the grasp point is the front
      // of the cloud near the click, half the bar's depth behind it.
      const vpTranslationVector hn(h[0], h[1], 0.0);
      plan->grasp_f = handle_front(t.point_w, hn) - hn * kHandleHalfDepth;
    }
    // The fingers are symmetric: of x and -x, the one nearer the gripper's x now (the
    // wrist's range is left for the turns).
    const vpHomogeneousMatrix fMc_now = arm.fMt();
    if (fMc_now[0][0] * plan->x_f[0] + fMc_now[1][0] * plan->x_f[1] + fMc_now[2][0] * plan->x_f[2] <
        0.0)
      plan->x_f = -plan->x_f;
    plan->pre_f = plan->grasp_f + vpTranslationVector(0.0, 0.0, kPreGraspHeight);
    const double open = arm.tool().gripper->max_opening;
    plan->released = [this, open] {
      return arm.grasped().empty() && arm.gripper_opening() > open - 0.005;
    };
    arm.set_gripper_opening(open);
    pulls_ = 0;
    last_plan_ = plan;

    tasks::Task task =
        tasks::Task(std::make_shared<ApproachTerm>(plan, ApproachTerm::Part::Position)) &&
        tasks::Task(std::make_shared<ApproachTerm>(plan, ApproachTerm::Part::AxisZ)) &&
        tasks::Task(std::make_shared<ApproachTerm>(plan, ApproachTerm::Part::AxisX));
    vs::Stage s("align", task, 0.5, 100000);
    s.tolerance_m = 0.002;
    s.tolerance_rad = 0.01;
    s.hold = true;
    s.max_time = 40.0;
    auto closing = std::make_shared<std::optional<double>>();
    s.guards.push_back(
        {"done", [this, plan, closing](const vs::StepSummary& st) {
           const vpHomogeneousMatrix fMc = arm.fMt();
           if (!*closing && plan->phase(fMc) == ApproachPlan::Phase::Down &&
               (fMc.getTranslationVector() - plan->grasp_f).frobeniusNorm() < kGraspTolerance) {
             arm.set_gripper_opening(0.0);
             *closing = st.stage_time;
           }
           return *closing && !arm.grasped().empty() && st.stage_time - **closing > kGraspSettle;
         }});
    return s;
  }

  //! The compliant action for the grasped surface: a pull (the first), a push after a pull
  //! the end stop blocked, and so on; or a turn of kTurnTime.
  vs::Stage run_stage(const display::CompliantTarget& t, display::CompliantAction a) {
    display::CompliantParams cp;
    cp.max_time = 20.0;
    const vpHomogeneousMatrix fMc = arm.fMt();
    const vpColVector z_f{fMc[0][2], fMc[1][2], fMc[2][2]};
    if (a == display::CompliantAction::Rotate) {
      cp.max_time = kTurnTime + 1.0;
      vs::Stage s = display::rotate_stage("rotate", in_c(vpColVector{0.0, 0.0, 1.0}), z_f, cp, kDt);
      s.guards.push_back(
          {"done", [](const vs::StepSummary& st) { return st.stage_time >= kTurnTime; }});
      return s;
    }
    vpColVector h{t.normal_w[0], t.normal_w[1], 0.0};
    if (h.frobeniusNorm() < 1e-6) h = vpColVector{1.0, 0.0, 0.0};
    h.normalize();
    const bool push = pulls_ % 2 == 1;
    vs::Stage s = display::pull_stage(push ? "push" : "pull", in_c(push ? -h : h), z_f,
                                      params.wrench, cp, kDt);
    // At the stage's end stop ("blocked", which the interface takes as done) the next run
    // goes back.
    for (vs::Guard& g : s.guards)
      if (g.name == "blocked") {
        g.when = [this, when = g.when](const vs::StepSummary& st) {
          const bool b = when(st);
          if (b) ++pulls_;
          return b;
        };
      }
    return s;
  }

  // ---- the parts -------------------------------------------------------------------------

 private:
  static constexpr double kHandleHalfDepth = 0.01;
  static constexpr int kNormalWindow = 6;
  //! A click within this of the handle bar across its normal snaps to it [m]: 6 cm, the
  //! bar's half-length; a click on the drawer's face further from it is not on the handle.
  static constexpr double kHandleSnap = 0.06;
  //! The pre-grasp is this far above the grasp point [m]: the fingers' tips (2.5 cm below
  //! the tool point) then clear the open drawer's top on the way from its handle to the lid.
  static constexpr double kPreGraspHeight = 0.15;
  //! The fingers take a lid this far below its top face [m].
  static constexpr double kLidGraspDepth = 0.01;
  static constexpr double kGraspTolerance = 0.004;
  static constexpr double kGraspSettle = 0.4;

  static robots::InnerLoopParams inner_loop() {
    robots::InnerLoopParams loop;
    loop.min_stiffness = vpColVector({900.0, 2500.0, 600.0, 500.0, 50.0, 50.0, 8.0});
    loop.max_lead = 0.3;
    return loop;
  }
  static robots::RgbdSensorParams sensor_params(std::uint64_t seed) {
    robots::RgbdSensorParams p;
    p.seed = seed;
    return p;
  }

  static perception::IntegralNormalParams normal_params() {
    perception::IntegralNormalParams p;
    // PCL's usual 10 px: at the default 20 px the rectangle finds too few neighbours on the
    // handle's front face (about 12 px tall) and some of its pixels have no normal.
    p.smoothing_size_px = 10.0;
    return p;
  }

  vpColVector in_c(const vpColVector& d_f) const {
    const vpRotationMatrix cRf = arm.fMt().getRotationMatrix().inverse();
    const vpTranslationVector d = cRf * vpTranslationVector(d_f[0], d_f[1], d_f[2]);
    return vpColVector{d[0], d[1], d[2]};
  }

  vs::ServoParams loop_params() const {
    vs::ServoParams p = vs::frame_admittance_params(arm.wrench_sensor(arm.tool().eMt), kDt);
    p.record_trace = false;
    return p;
  }

  vs::Observe observe() {
    return [this](tasks::Views& views) {
      views = tasks::Views();
      views.set_pose("fMc", arm.fMt());
      return true;
    };
  }

  //! The drawer beside the start pose's fingers (its handle 0.18 m to the side, 4 cm
  //! lower, facing the base), the lid on the other side, and the sensor behind the base
  //! looking at both from above.
  void place_objects() {
    const vpHomogeneousMatrix fMt = arm.fMt();
    const vpTranslationVector t = fMt.getTranslationVector();
    vpColVector h{-t[0], -t[1], 0.0};  // towards the base
    h.normalize();
    const vpColVector z{0.0, 0.0, 1.0};
    const vpColVector l = vpColVector::crossProd(z, h);
    const auto at = [&](double along_h, double along_l, double up) {
      return vpTranslationVector(t[0] + along_h * h[0] + along_l * l[0],
                                 t[1] + along_h * h[1] + along_l * l[1], t[2] + up);
    };

    drawer_.handle_gap = 0.06;
    drawer_.coulomb = wp_.drawer_coulomb;
    const double to_handle =
        0.5 * drawer_.size[0] + drawer_.handle_gap + 0.5 * drawer_.handle_size[0];
    vpRotationMatrix fRd;
    for (unsigned i = 0; i < 3; ++i) fRd[i][0] = h[i], fRd[i][1] = l[i], fRd[i][2] = z[i];
    const vpTranslationVector handle = at(0.0, kDrawerSide, kDrawerDrop);
    drawer_.fMd = vpHomogeneousMatrix(
        vpTranslationVector(handle[0] - to_handle * h[0], handle[1] - to_handle * h[1], handle[2]),
        fRd);
    world.add_drawer("drawer", drawer_);

    // A 6 cm lid: 1.5 cm of the open fingers' 9 cm to spare on each side.
    lid_.size = vpTranslationVector(0.06, 0.06, 0.025);
    lid_.breakaway_torque = wp_.lid_breakaway;
    lid_.loose_angle = wp_.lid_loose_angle;
    lid_.fMl = vpHomogeneousMatrix(at(0.0, -kLidSide, kLidDrop), vpRotationMatrix());
    world.add_jar_lid("lid", lid_);

    view_.add_body("drawer", 1, vpRGBa(170, 120, 70, 255));
    view_.add_body("lid", 10, vpRGBa(200, 60, 60, 255));
    const vpTranslationVector mid = at(0.0, 0.0, -0.05);
    wMk_ = look_at(at(0.9, 0.0, 0.45), mid);
  }

  static constexpr double kDrawerSide = 0.18;
  static constexpr double kDrawerDrop = -0.04;
  static constexpr double kLidSide = 0.18;
  static constexpr double kLidDrop = -0.06;

  //! The handle near a click: of the cloud's points within kHandleSnap of p_w across the
  //! horizontal unit h_w (and 15 cm along it), those that stand out furthest along h_w
  //! (within 5 mm of the furthest), and of these the nearest to p_w across h_w. A click
  //! beside the bar, on the face it stands on, lands on the bar.
  vpTranslationVector handle_front(const vpTranslationVector& p_w,
                                   const vpTranslationVector& h_w) const {
    struct Near {
      vpTranslationVector p;
      double along, across;
    };
    std::vector<Near> near;
    double best = -1e9;
    for (const perception::CloudPoint& q : cloud_.points) {
      if (!q.valid()) continue;
      const vpTranslationVector q_w = wMk_ * vpTranslationVector(q.x, q.y, q.z);
      const vpTranslationVector d = q_w - p_w;
      const double along = d[0] * h_w[0] + d[1] * h_w[1] + d[2] * h_w[2];
      const double across = (d - h_w * along).frobeniusNorm();
      if (across > kHandleSnap || along > 0.15) continue;
      near.push_back({q_w, along, across});
      best = std::max(best, along);
    }
    std::optional<Near> pick;
    for (const Near& n : near)
      if (n.along > best - 0.005 && (!pick || n.across < pick->across)) pick = n;
    return pick ? pick->p : p_w;
  }

  //! The centre of the cloud's points within 7 cm of p_w on its plane (within 5 mm of it
  //! along n_w), the middle of their extent along x_w and y_w: the top face of a lid
  //! clicked anywhere on it. (The mean would lean towards the sensor, whose far edge of the
  //! face has fewer points.)
  vpTranslationVector top_face_centre(const vpTranslationVector& p_w,
                                      const vpTranslationVector& n_w) const {
    const perception::OrganisedCloud& cloud = cloud_;
    double lo[2] = {1e9, 1e9}, hi[2] = {-1e9, -1e9}, z = 0.0;
    int count = 0;
    for (const perception::CloudPoint& q : cloud.points) {
      if (!q.valid()) continue;
      const vpTranslationVector q_w = wMk_ * vpTranslationVector(q.x, q.y, q.z);
      const vpTranslationVector d = q_w - p_w;
      const double along = d[0] * n_w[0] + d[1] * n_w[1] + d[2] * n_w[2];
      if (std::abs(along) > 0.005 || d.frobeniusNorm() > 0.07) continue;
      for (unsigned i = 0; i < 2; ++i)
        lo[i] = std::min(lo[i], q_w[i]), hi[i] = std::max(hi[i], q_w[i]);
      z += q_w[2];
      ++count;
    }
    if (count == 0) return p_w;
    return vpTranslationVector(0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), z / count);
  }

  CompliantWorldParams wp_;
  std::shared_ptr<robots::DynamicJointDrive> drive_;
  std::shared_ptr<RecordingDrive> recorder_;

 public:
  robots::SimulatedArm robot;
  robots::DynamicWorld world;
  robots::DynamicArm& arm;
  vs::ServoParams params;
  std::unique_ptr<vs::ServoLoop> loop;
  std::unique_ptr<display::DisplayInterface> ui;
  //! The last align stage's plan (its phases, for tests and the report).
  std::shared_ptr<const ApproachPlan> last_plan_;

 private:
  robots::SceneView view_;
  robots::RgbdScene solids_;
  robots::RgbdSensor sensor_;
  robots::RgbdFrame rgbd_;
  perception::OrganisedCloud cloud_;
  vpHomogeneousMatrix wMk_;
  perception::IntegralNormalEstimator normals_;
  perception::NormalImage normal_image_;
  robots::DrawerParams drawer_;
  robots::JarLidParams lid_;
  int pulls_{0};
};

}  // namespace vistask::examples
