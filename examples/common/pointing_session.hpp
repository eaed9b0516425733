#pragma once
//! \file pointing_session.hpp
//! The library's side of the pointing programs (examples 08 and 09, the pointing study),
//! wired once: the tracker's skeleton through the One Euro filter (SkeletonFilter) to the
//! gesture machine, whose events drive the dialogue; the dialogue's select hook through the
//! selector on the world's cloud, and its gripper hooks to the world's hand. A report, when
//! attached, is given every selection and every cycle; its first error is kept (the run
//! stops after that cycle) instead of thrown through the dialogue.

#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include <visp3/core/vpTranslationVector.h>

#include <vistask/core/error.hpp>
#include <vistask/interfaces/pointing/gestures.hpp>
#include <vistask/interfaces/pointing/one_euro_filter.hpp>
#include <vistask/interfaces/pointing/pick_and_place.hpp>
#include <vistask/interfaces/pointing/selector.hpp>

#include "common/pointing_report.hpp"
#include "common/pointing_world.hpp"

namespace vistask::examples {

class PointingSession {
 public:
  //! The gestures' up direction is the world's up seen from the estimated sensor pose.
  explicit PointingSession(PointingWorld& world) : world_(world), gestures_(up_params(world)) {}
  PointingSession(const PointingSession&) = delete;
  PointingSession& operator=(const PointingSession&) = delete;

  const interfaces::pointing::GestureParams& gesture_params() const { return gestures_.params(); }
  interfaces::pointing::PointingSelector& selector() { return selector_; }
  //! The last filtered skeleton, in the sensor's frame k.
  const Skeleton& skeleton() const { return skeleton_; }
  void set_skeleton(const Skeleton& skeleton_k) { skeleton_ = skeleton_k; }

  //! Selections and cycles go to `report` from now on (it must outlive the session's use).
  void attach(PointingReport& report) { report_ = &report; }
  //! Called after each selection (e.g. to print it).
  std::function<void(interfaces::pointing::SelectPurpose, const interfaces::pointing::Selection&)>
      on_selection;

  //! The dialogue's hooks: select through the selector on the world's cloud (updated first,
  //! with the filtered skeleton so that the person's body is not an object), the gripper.
  interfaces::pointing::DialogueHooks hooks() {
    using namespace interfaces::pointing;
    DialogueHooks h;
    h.select = [this](const PointingRay& ray_k, SelectPurpose purpose) {
      selector_.update(world_.cloud(), world_.wMk_estimated, &skeleton_);
      const Selection s = selector_.select(ray_k, purpose);
      if (on_selection) on_selection(purpose, s);
      report([&] { report_->on_selection(ray_k, purpose, s, skeleton_); });
      return s;
    };
    h.close_gripper = [this] { return world_.close_gripper(); };
    h.open_gripper = [this] { world_.open_gripper(); };
    return h;
  }

  //! One cycle: the tracker's skeleton filtered, its gestures recognised and given to the
  //! dialogue's step, the report told. False once the report has failed.
  bool step(interfaces::pointing::PickAndPlaceDialogue& dialogue) {
    skeleton_ = filter_.filter(world_.skeleton());
    const std::vector<interfaces::pointing::GestureEvent> events = gestures_.update(skeleton_);
    dialogue.step(world_.loop, events);
    report([&] { report_->on_cycle(dialogue, skeleton_, events); });
    return report_error_.empty();
  }

  //! Prints the dialogue's transitions not printed yet, one a line with its cause.
  void print_transitions(const interfaces::pointing::PickAndPlaceDialogue& dialogue) {
    for (; printed_ < dialogue.history().size(); ++printed_) {
      const auto& h = dialogue.history()[printed_];
      std::printf("%7.2f s  %-12s --%s--> %s%s\n", h.time, h.from.c_str(), h.trigger.c_str(),
                  h.to.c_str(), h.reason.empty() ? "" : ("  (" + h.reason + ")").c_str());
    }
  }

  //! The report's first error, empty if none.
  const std::string& report_error() const { return report_error_; }

 private:
  static interfaces::pointing::GestureParams up_params(const PointingWorld& world) {
    interfaces::pointing::GestureParams gp;
    gp.up_k = world.wMk_estimated.getRotationMatrix().inverse() * vpTranslationVector(0, 0, 1);
    return gp;
  }
  template <class F>
  void report(F&& f) {
    if (!report_ || !report_error_.empty()) return;
    try {
      f();
    } catch (const Error& e) {  // an image not written: the run stops after this cycle
      report_error_ = e.what();
    }
  }

  PointingWorld& world_;
  interfaces::pointing::SkeletonFilter filter_;
  interfaces::pointing::GestureRecognizer gestures_;
  interfaces::pointing::PointingSelector selector_;
  Skeleton skeleton_;
  PointingReport* report_{nullptr};
  std::string report_error_;
  std::size_t printed_{0};
};

}  // namespace vistask::examples
