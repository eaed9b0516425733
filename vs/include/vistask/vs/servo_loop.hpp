#pragma once
//! \file servo_loop.hpp
//! The servo loop: read q → observe Views → evaluate the task → Jacobian (estimated by
//! Broyden, thesis eq. 3.5, or a windowed fit, or a calibrated model) → law (thesis eq.
//! 3.4, prioritised when the task has levels, with the feed-forward of moving targets) →
//! admittance → command shaping (saturation, joint limits) → command the robot. The
//! per-cycle state is one ServoState; observers see every step and stage change.

#include <cstddef>
#include <deque>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpMatrix.h>
#include <visp3/robot/vpRobot.h>

#include <vistask/tasks/task.hpp>
#include <vistask/vs/admittance.hpp>
#include <vistask/vs/broyden.hpp>
#include <vistask/vs/command.hpp>
#include <vistask/vs/exploration.hpp>
#include <vistask/vs/interaction.hpp>
#include <vistask/vs/jacobian_estimator.hpp>
#include <vistask/vs/plant.hpp>
#include <vistask/vs/priority_law.hpp>
#include <vistask/vs/servo_state.hpp>
#include <vistask/vs/servo_status.hpp>
#include <vistask/vs/stage.hpp>
#include <vistask/vs/step_summary.hpp>
#include <vistask/vs/trace.hpp>
#include <vistask/vs/uvs_law.hpp>
#include <vistask/vs/windowed_estimator.hpp>

namespace vistask::vs {

//! Parameters of the servo loop. The defaults are meant to be kept: uncalibrated Broyden
//! UVS with them runs the README's task (the hexagon grasp, approach to 1 px then grasp to
//! 0.5 px) to convergence at 0.3 px of pixel noise on the simulated WAM, Jaco and Viper850.
//! The choices that make it so — UvsParams::lambda 3 /s, BroydenParams::alpha 0.25 and
//! min_step 0.02 rad, ExplorationParams::step 0.02 rad and samples 4, stall_steps 15 —
//! are justified where they are declared; docs/servo_tuning.md has the measurements.
//! What no default can fix: a stage's tolerance must lie above the noise floor of its rows
//! (about σ√2 for point-to-point rows, whose two points are both observed).
struct ServoParams {
  //! Time step: each step commands one velocity held for dt [s], finite and > 0. When the
  //! robot is a vpRobotSimulator its sampling time must equal dt.
  double dt{0.04};
  //! Joint velocity (an arm with joint readout), camera twist (a free-flying camera such as
  //! vpSimulatorCamera; q is then the integral of the commanded twists) or admittance.
  CommandMode mode{CommandMode::JointVelocity};
  //! The law: gain, damping schedule, speed bound. The loop bounds the whole command it
  //! sends (law, feed-forward and admittance together), once, in vs::shape_command: by
  //! qdot_max when it is known (set here, or given by the robot), else by law.max_speed on
  //! every DOF, so that a default loop never commands an unbounded velocity.
  UvsParams law;
  //! Per-DOF velocity limits [rad/s or m/s], each > 0. When empty the loop takes the
  //! robot's: a tasks::JointLimitsProvider's qdot_max (JointVelocity), or the vpRobot's
  //! getMaxTranslationVelocity() and getMaxRotationVelocity() (twist modes); when set, and
  //! the robot gives limits too, the smaller of each pair holds. params() shows the result.
  vpColVector qdot_max;
  //! Joint limits [rad] (both empty, or both of size dof with q_min[i] < q_max[i]);
  //! JointVelocity only. When empty the loop takes a tasks::JointLimitsProvider robot's;
  //! when set, and the robot gives limits too, their intersection holds.
  vpColVector q_min, q_max;
  //! JointVelocity: run on a robot whose joint limits the loop does not know (neither set
  //! above nor given by the robot). False by default: the loop refuses to start, since it
  //! could drive such an arm into its limits unchecked; set it to say so explicitly.
  bool allow_no_joint_limits{false};
  //! Where the Jacobian comes from.
  JacobianSource source{JacobianSource::Broyden};
  //! Broyden's estimator (source Broyden).
  BroydenParams broyden;
  //! The windowed least-squares estimator (source WindowedLeastSquares).
  WindowedParams windowed;
  //! The exploratory motions that give the estimators their initial Ĵ.
  ExplorationParams exploration;
  //! The calibrated model: required by source Model (its image part for image terms, its
  //! frame part for Cartesian terms). With an estimator, a set `frames` part gives the
  //! Cartesian rows exactly; joint rows are always exact.
  ModelJacobian model;
  //! Moving targets: add the feed-forward −Ĵ⁺ ∂e/∂t to the command.
  bool feed_forward{true};
  //! Moving targets: update the estimators with Δe − ∫ ∂e/∂t dt, the change the joints
  //! caused (dynamic Broyden, Piepmeier, Lipkin & McMurray 2004), instead of Δe.
  bool dynamic_update{true};
  //! Re-explore when the error has not fallen below stall_ratio times its best value for
  //! this many steps of the same task; 0 never re-explores (estimators only). The error is
  //! measured in tolerances: the largest RMS-to-tolerance ratio over the units that judge
  //! convergence, so pixels and metres are never added. The default 15 steps (0.6 s at the
  //! default dt) recovers from a Ĵ that noise has bent out of true: at 0.3 px on the README's
  //! task a few runs in ten stall without it (docs/servo_tuning.md). Set 0 to track a
  //! moving target whose error settles instead of falling (a re-exploration there costs
  //! tracking).
  std::size_t stall_steps{15};
  //! Progress that resets the stall watch, in (0, 1].
  double stall_ratio{0.9};
  //! The admittance of CommandMode::Admittance and its wrench sensor (required there).
  AdmittanceParams admittance;
  WrenchSensor wrench;
  //! Record every step in trace().
  bool record_trace{true};

  //! The command limits of the loop: qdot_max and the joint limits, and law.max_speed on
  //! every DOF when qdot_max is empty.
  CommandLimits limits() const {
    return {qdot_max, q_min, q_max,
            qdot_max.size() != 0 ? std::numeric_limits<double>::infinity() : law.max_speed};
  }
  //! Throws vistask::Error naming the bad value.
  void validate() const;
};

//! The loop for terms on the commanded frame `frame` of an arm in CommandMode::Admittance,
//! every `dt` [s], with `wrench` its wrench sensor: the frame's twist Jacobian exact (the
//! identity, commanded_frame_jacobian), so nothing is estimated and a stall never
//! re-explores; the exploration step, unused, kept at 2 cm/s over dt to pass any arm's
//! twist limit. The stages bring their admittance; set the rest as needed.
ServoParams frame_admittance_params(WrenchSensor wrench, double dt, std::string frame = "c");

//! How a stage ended.
enum class StageExit {
  Converged,       //!< every unit within tolerance
  Failed,          //!< a terminal status (FeaturesLost, Singular, JointLimit, ...)
  IterationLimit,  //!< max_iterations used up
  TimeLimit,       //!< max_time used up
  Guard,           //!< a user guard held (exit_name is its name)
  Event,           //!< an external event ended it (exit_name is the event)
};

//! "Converged", "Failed", ...
const char* to_string(StageExit x);

//! Result of one stage.
struct StageResult {
  ServoStatus status{ServoStatus::Running};
  StageExit exit{StageExit::Failed};
  //! The guard or event that ended the stage (exit Guard or Event).
  std::string exit_name;
  //! Servo steps taken (exploratory motions not counted).
  std::size_t iterations{0};
  //! Steps that commanded a velocity (returned Running): the iteration count of a loop that
  //! stops on convergence before commanding, as ViSP's tutorials do.
  std::size_t commands{0};
  //! RMS of the pixel rows at the last evaluation [px] (0 when none), and of every unit.
  double rms_px{0.0};
  tasks::PerUnit<double> rms;
  //! The last evaluated error.
  vpColVector e;
  //! The exploration run during the stage, if one was needed (Ok otherwise).
  ExplorationStatus exploration{ExplorationStatus::Ok};
  //! The last evaluation (names the feature, camera and term when it failed).
  tasks::EvalResult eval;
  //! Why the stage stopped, as fields: the feature and camera lost, the joint on its limit
  //! with its value and the limit, the singular values, the guard or event, the callable
  //! that threw and its message, the limit used up (see StopCause). Status Running when
  //! the stage converged.
  StopCause cause;
  //! Why the stage stopped, in words: cause.describe() (empty when it converged).
  std::string reason;
  //! True for the exits that let a sequence go on: Converged and Guard.
  bool succeeded() const { return exit == StageExit::Converged || exit == StageExit::Guard; }
};

//! Result of a sequence: stage after stage until one does not succeed.
struct SequenceResult {
  //! Converged when every stage succeeded, else the status of the failing stage.
  ServoStatus status{ServoStatus::Running};
  //! The results of the stages run, in order.
  std::vector<StageResult> stages;
};

//! Sees every step and every stage change of a loop. Trace recording is one observer.
class Observer {
 public:
  virtual ~Observer() = default;
  virtual void on_step(const StepSummary&) {}
  virtual void on_stage_start(std::size_t /*index*/, const Stage&) {}
  virtual void on_stage_end(std::size_t /*index*/, const Stage&, const StageResult&) {}
};

//! Records every step into a Trace.
class TraceRecorder final : public Observer {
 public:
  void on_step(const StepSummary& s) override;
  const Trace& trace() const { return trace_; }
  void clear() { trace_.clear(); }

 private:
  Trace trace_;
};

//! A small stateful controller around a vpRobot. Per-step calls never throw.
//!
//! Joint limits (JointVelocity): the loop never commands beyond [q_min, q_max]. The whole
//! q̇ is scaled by the largest s in [0, 1] for which q + s·q̇·dt stays inside (direction
//! kept, as for velocity saturation). When s is 0 — a joint sits on its limit and the
//! command pushes outward — the loop commands zero and returns JointLimit, which is
//! terminal for a stage: the task as estimated cannot progress without leaving the limits.
class ServoLoop {
 public:
  //! Validates params and takes the robot's limits (see ServoParams::qdot_max, q_min);
  //! throws vistask::Error on bad params, an empty observe, a vpRobotSimulator whose
  //! sampling time differs from params.dt, limits of the robot that do not fit params, or,
  //! in JointVelocity, no joint limits known without ServoParams::allow_no_joint_limits.
  //! The robot must outlive the loop.
  ServoLoop(vpRobot& robot, Observe observe, ServoParams params);

  //! Explores around the current q to give the estimator its initial Ĵ for `task`.
  ExplorationStatus initialise(const tasks::Task& task);
  //! Sets Ĵ (task rows x dof) for a task of the given rank; throws vistask::Error when
  //! empty or non-finite.
  void set_jacobian(const vpMatrix& J, std::size_t rank = 0);
  //! Forgets the previous (q, e), so that the next step makes no estimator update.
  void reset_history() { state_.has_prev = false; }

  //! One servo step of a stage: towards its tolerances, within its settings. Explores
  //! first if Ĵ is uninitialised or does not fit the task (rows) or the robot (columns).
  //! Never throws, and never reports Converged without rows to judge: an empty task gives
  //! EmptyTask, an observation without cameras (for image rows) NoFeatures. An exception
  //! from a user callable (observation, target, primitive, model Jacobian, wrench sensor,
  //! observer) ends the step with zero velocity commanded and CallableThrew, the reason
  //! naming the callable and carrying the exception's message.
  ServoStatus step(const Stage& stage);
  //! One step of a task towards rms(pixel rows) < tolerance_px (tasks of pixel rows).
  ServoStatus step(const tasks::Task& task, double tolerance_px);
  //! Steps until the stage exits: converged, a terminal status, a guard, an event, or a
  //! limit (the robot is then stopped). Observers see the stage start and end. A guard that
  //! throws ends the stage as CallableThrew, the robot stopped.
  StageResult run(const Stage& stage);
  //! Runs the stages in order while each succeeds, keeping Ĵ across stages when its rows
  //! match: the same count, and each row of the same primitive type (and twist frame),
  //! camera, component and level. The features and targets may change (the hexagon's
  //! approach to p5_pre, then its grasp to p5, keeps Ĵ, which is the caller's to mean); a
  //! stage whose rows are of other kinds, of the same count, explores.
  SequenceResult run(const Sequence& sequence);

  //! Starts a stage to be stepped from outside (vs::StateMachine does): observers see it
  //! start; it ends as run() would end it. Throws vistask::Error when the stage is invalid.
  void start(const Stage& stage, std::size_t index = 0);
  //! One step of the started stage: nothing while it runs, its result when it has ended
  //! (the stage is then no longer active). Nothing either when no stage is active.
  std::optional<StageResult> advance();
  //! True while a started stage has not ended.
  bool active() const { return active_.has_value(); }
  //! One step of zero velocity: the robot holds still for dt and the loop's time goes on
  //! (a dialogue waiting for the user). False when the robot refused (never throws).
  bool hold();

  //! An external event (a gesture, a click). It is seen between steps: a running stage
  //! listing it in exit_events ends before its next step.
  void post(const std::string& event) { events_.push_back(event); }
  //! Adds an observer; it sees every following step and stage change.
  void add_observer(std::shared_ptr<Observer> observer);

  const Trace& trace() const;
  void clear_trace();
  //! The current estimate Ĵ (empty before initialisation; the last model Jacobian with
  //! source Model).
  const vpMatrix& jacobian() const;
  const ServoParams& params() const { return params_; }
  //! The per-cycle state (last q, e, Ĵ update, law figures, ...).
  const ServoState& state() const { return state_; }
  //! The last law evaluation and estimator update status (for diagnostics).
  const UvsResult& last_law() const { return state_.law; }
  UpdateStatus last_update() const { return state_.update; }
  //! Loop time [s] (the plant's clock).
  double time() const { return plant_.time(); }

 private:
  struct StageView;
  ServoStatus step_impl(const StageView& stage);
  ServoStatus estimate(const tasks::Task& task, JacobianEstimator& estimator, double progress);
  ServoStatus stop_with(ServoStatus s, std::string detail = {});
  ServoStatus stop_with(StopCause cause);
  ServoStatus eval_failed(const tasks::EvalResult& r);
  void notify(const char* what, const std::function<void(Observer&)>& f);
  void begin_stage(std::size_t index, const Stage& stage);
  StageResult end_stage(std::size_t index, const Stage& stage, StageResult r);
  StageResult run_stage(std::size_t index, const Stage& stage);
  std::optional<StageResult> advance_stage(const Stage& stage);
  JacobianEstimator* estimator_for(JacobianSource s);
  //! Ĵ fits the task: its size, and (unless same_task, the task of the previous step) the
  //! row layout it was explored for.
  bool fits(const JacobianEstimator& est, const tasks::Task& task, std::size_t camera_count,
            bool same_task) const;
  //! What each row of `task` measures, without its targets (see fits()).
  static std::vector<std::string> row_layout(const tasks::Task& task, std::size_t camera_count);

  ServoParams params_;
  Plant plant_;
  BroydenEstimator broyden_;
  WindowedEstimator windowed_;
  UvsLaw law_, unit_law_;
  PriorityLaw priority_;
  Admittance admittance_;
  //! True while admittance_ is a stage's own (StageSettings::admittance).
  bool stage_admittance_{false};
  ServoState state_;
  // The row layout each estimator's Ĵ was explored for (empty: set by set_jacobian, which
  // fits any task of its size).
  std::vector<std::string> broyden_layout_, windowed_layout_;
  std::deque<std::string> events_;
  std::vector<std::shared_ptr<Observer>> observers_;
  std::shared_ptr<TraceRecorder> recorder_;
  StepSummary last_summary_;
  // The stage started by start(), its index and its running result.
  std::optional<Stage> active_;
  std::size_t active_index_{0};
  StageResult active_result_;
  // An observer that threw outside a step: the running stage ends with it before its next
  // step.
  // (which observer callback threw, and its message).
  std::string observer_failure_, observer_message_;
  // Work storage of a step.
  vpMatrix J_, J_sel_;
  vpColVector e_sel_, de_sel_, wrench_;
};

}  // namespace vistask::vs
