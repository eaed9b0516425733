#pragma once
//! \file feature_broyden.hpp
//! Broyden's estimate of the features' image motion in place of the task rows' Jacobian.
//!
//! JacobianSource::Broyden estimates d e / d q, the rows themselves (thesis eq. 3.5). For a
//! row whose dependence on the pixels turns as the feature moves — the distance of a tip
//! from a clicked curve, whose gradient turns with the curve — that estimate must be
//! relearnt at every bend, from secants the bend itself spoils. FeatureBroyden estimates
//! instead each feature's motion d(u, v) / d q (2 rows per feature and camera), which for a
//! fixed camera watching a tool changes slowly, and gives it to the loop as its model's
//! FeatureMotion: the loop (source Model) chains it with each primitive's analytic
//! error_gradient (task_jacobian), so the rows' turning part is exact and only the smooth
//! part is learnt. Nothing in it reads a calibration: the features' motion is measured by
//! exploratory moves, then updated by Broyden's rule on the pixels, Δs = Ĵ_s Δq.
//!
//! Use: initialise(loop) explores (the loop's own exploratory moves, on a task of the
//! features' pixels), then the loop is run with ServoParams::source = Model,
//! model.features = motion(), and the estimate added as an observer (it updates after each
//! step from the step's q and pixels, with the secant kept until the joints have moved
//! BroydenParams::min_step, as the loop does).

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpMatrix.h>

#include <vistask/tasks/task.hpp>
#include <vistask/vs/broyden.hpp>
#include <vistask/vs/exploration.hpp>
#include <vistask/vs/interaction.hpp>
#include <vistask/vs/servo_loop.hpp>

namespace vistask::vs {

class FeatureBroyden final : public Observer, public std::enable_shared_from_this<FeatureBroyden> {
 public:
  //! The estimate of `features` (points of one rigid body, or of the scene for a moving
  //! camera) in `cameras` cameras. Throws vistask::Error naming an empty or repeated
  //! feature name, no feature, no camera, or bad params.
  static std::shared_ptr<FeatureBroyden> make(std::vector<std::string> features,
                                              std::size_t cameras, BroydenParams params = {});

  //! The task whose rows are the features' pixels, feature after feature and camera after
  //! camera (u, v each): its Jacobian is the estimate.
  const tasks::Task& pixel_task() const { return pixels_; }
  //! The rank of the features' motion: a rigid body's 6 degrees of freedom as points fix
  //! them (3 for one, 5 for two: the spin about their line moves neither), at most the rows
  //! and the degrees of freedom.
  std::size_t rank(std::size_t dof) const;

  //! Explores with `loop`'s exploratory moves (ServoLoop::initialise on pixel_task()) and
  //! starts the estimate from what they measured; the secant restarts.
  ExplorationStatus initialise(ServoLoop& loop);
  //! Starts from a given estimate (rows: 2 per feature and camera, in pixel_task()'s order);
  //! throws vistask::Error on a wrong row count or a non-finite entry.
  void reset(const vpMatrix& J);
  bool initialised() const { return estimator_.initialised(); }
  //! The estimate (2 x features x cameras rows, dof columns); empty before initialisation.
  const vpMatrix& jacobian() const { return estimator_.jacobian(); }
  //! Feature `feature`'s rows in `camera` (2 x dof) into J; false for a feature it does
  //! not estimate, a camera out of range, or before initialisation.
  bool feature_motion(std::size_t camera, const std::string& feature, vpMatrix& J) const;
  //! The loop's FeatureMotion: feature_motion() of this estimate, which it keeps alive.
  FeatureMotion motion() const;

  //! The update from the step's joints and pixels (Observer); a step without them (a
  //! feature out of view, no joint readout) restarts the secant. Never throws.
  void on_step(const StepSummary& s) override;
  //! What the last on_step did.
  UpdateStatus last_update() const { return last_; }

 private:
  FeatureBroyden(std::vector<std::string> features, std::size_t cameras, BroydenParams params);
  bool read(const tasks::Views& views, vpColVector& s) const;

  std::vector<std::string> features_;
  std::size_t cameras_{0};
  tasks::Task pixels_;
  BroydenEstimator estimator_;
  bool has_prev_{false};
  vpColVector q_prev_, s_prev_, s_, dq_, ds_;
  UpdateStatus last_{UpdateStatus::SkippedInvalidInput};
};

}  // namespace vistask::vs
