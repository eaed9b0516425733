#pragma once
//! \file pointing_report.hpp
//! The report folder of the pointing examples (--report DIR), a vistask::report page:
//!   report.md               the result, the transitions, the images and the files below;
//!   timeline.txt            the dialogue's transitions (time, from, trigger, to, reason),
//!                           the gestures recognised and the images written, in time order;
//!   trace.csv               one row per cycle: t, the dialogue's state after the step, the
//!                           gestures of the cycle, whether the skeleton is tracked, the
//!                           filtered dominant hand in k (empty when unusable), the arm's
//!                           joints q0..qN, the fingertip in w (ground truth) and the held
//!                           object's id (0: none);
//!   sel_NN_object.png,      the sensor's colour image at each selection (each run of the
//!   sel_NN_container.png    dialogue's select hook) and on each entry into "ask" (the robot
//!   ask_NN.png              points at its candidate), with the filtered skeleton, the
//!                           pointing ray and its hit (in an ask image, those of the
//!                           selection offered), the snapped or offered candidate's top (a
//!                           large ring), the other ranked candidates (small rings numbered by
//!                           rank), the robot's fingertip and the dialogue's state, with a
//!                           legend; NN counts the images in order.
//!
//! Points in k are drawn with the sensor's intrinsics. The selection's points (in w through
//! the estimated sensor pose) are taken back to k through that same estimate, so they are
//! drawn where the sensor saw them; the fingertip (ground truth in w) goes through the true
//! pose, so a calibration error shows as the finger off the object it points at.

#include <cstddef>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <visp3/core/vpHomogeneousMatrix.h>

#include <vistask/core/skeleton.hpp>
#include <vistask/interfaces/pointing/gestures.hpp>
#include <vistask/interfaces/pointing/pick_and_place.hpp>
#include <vistask/interfaces/pointing/pointing_ray.hpp>
#include <vistask/interfaces/pointing/selection.hpp>
#include <vistask/report/report.hpp>

#include "common/pointing_world.hpp"

namespace vistask::examples {

class PointingReport {
 public:
  //! Creates `dir` (and parents), checks it (report::Report) and opens its trace. Throws
  //! vistask::Error naming the folder when it cannot, so that a bad folder is known before
  //! the run starts. `title` heads the page; `user` gives the dominant hand traced.
  PointingReport(const std::string& dir, const std::string& title, const PointingWorld& world,
                 const interfaces::pointing::PointingUser& user = {});
  PointingReport(const PointingReport&) = delete;
  PointingReport& operator=(const PointingReport&) = delete;

  //! One cycle, after the dialogue's step with `gestures` (recognised on `skeleton_k`, the
  //! filtered skeleton in k): a row of the trace, the gestures for the timeline, and an
  //! image when the dialogue has entered "ask". Throws vistask::Error when an image cannot
  //! be written.
  void on_cycle(const interfaces::pointing::PickAndPlaceDialogue& dialogue,
                const Skeleton& skeleton_k,
                const std::vector<interfaces::pointing::GestureEvent>& gestures);
  //! A selection of the select hook: the ray (in k) it was given, for what, what it found,
  //! and the filtered skeleton (in k). Writes an image; throws vistask::Error when it
  //! cannot.
  void on_selection(const interfaces::pointing::PointingRay& ray_k,
                    interfaces::pointing::SelectPurpose purpose,
                    const interfaces::pointing::Selection& selection, const Skeleton& skeleton_k);
  //! Writes timeline.txt with the dialogue's history, closes the trace and writes report.md
  //! with `result`; returns the page's path. Throws vistask::Error when a file cannot be
  //! written.
  std::string write(const interfaces::pointing::PickAndPlaceDialogue& dialogue,
                    const std::string& result);

  const std::string& dir() const { return dir_; }
  std::size_t images() const { return images_; }

 private:
  //! One line of the timeline besides the transitions.
  struct Event {
    double time;
    //! Of events at one time, gestures come first, then transitions, then images.
    enum Order { Gesture, Transition, Image } order;
    std::string text;
  };
  //! What an image shows of a selection.
  struct SceneOverlay {
    const Skeleton* skeleton_k{nullptr};
    const interfaces::pointing::PointingRay* ray_k{nullptr};
    const interfaces::pointing::Selection* selection{nullptr};
    //! The rank (in selection->ranked) of the snapped or offered candidate.
    std::optional<std::size_t> snapped;
    //! The time shown [s] and what the image is of (the dialogue's state).
    double time{0.0};
    std::string label;
  };
  void write_image(const std::string& name, const SceneOverlay& overlay);

  std::string dir_;
  report::Report page_;
  const PointingWorld& world_;
  interfaces::pointing::PointingUser user_;
  std::ofstream trace_;
  std::vector<Event> events_;
  std::size_t images_{0};
  std::size_t seen_history_{0};
  //! The ray of the last object selection (what an "ask" offers an object of).
  std::optional<interfaces::pointing::PointingRay> object_ray_k_;
  double object_ray_time_{0.0};
};

}  // namespace vistask::examples
