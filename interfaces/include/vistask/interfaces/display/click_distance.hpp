#pragma once
//! \file display/click_distance.hpp
//! Click distance and two-click distance (thesis §5.4.1, Fig. 5.16): one click reports how
//! far the clicked physical point is (A: "useful to the end-user to know if a particular
//! object is inside the robot's workspace"), two clicks the distance between their points
//! (B: "a door with a width less than the require to pass with the power wheelchair").
//! Each click is lifted to 3D by lift_click (display/click_point.hpp), with its rule for a
//! pixel without depth: the nearest pixel with depth within a stated radius, else a status
//! that names the click.
//!
//! The thesis does not say what a single click's distance is measured from. Here it is the
//! sensor's optical centre by default (the origin of k, the only point the depth knows
//! without a calibration), or any reference point given in k: the arm's base origin, for
//! instance, kMw's translation from the calibration by clicks, for "is it in reach".

#include <visp3/core/vpImagePoint.h>
#include <visp3/core/vpTranslationVector.h>

#include <vistask/interfaces/display/click_point.hpp>
#include <vistask/perception/cloud.hpp>

namespace vistask::interfaces::display {

struct ClickDistanceParams {
  //! The lift of each click (the no-depth radius is stated there: 6 px).
  ClickLiftParams lift;
  //! What a single click's distance is measured from, in k [m]: the sensor's optical
  //! centre unless set.
  vpTranslationVector reference_k{0.0, 0.0, 0.0};

  //! Throws vistask::Error naming the bad value (the lift's, or a non-finite reference).
  void validate() const;
};

//! One click's distance.
struct ClickDistance {
  //! The lifted click: its status, its point in k and the pixel whose depth was used.
  ClickPoint point;
  //! |p_k − reference_k| [m] when ok(), NaN otherwise.
  double distance_m{0.0};

  bool ok() const { return point.ok(); }
};

//! The distance from params.reference_k to the point clicked at `click` (u = column,
//! v = row [px], vpImagePoint(v, u)) in the registered depth `cloud`. A click off the image
//! or with no depth within the radius gives its ClickStatus and no distance. Throws only
//! what lift_click throws on bad configuration (an unorganised cloud, a non-finite click)
//! and on invalid params.
ClickDistance click_distance(const perception::OrganisedCloud& cloud, const vpImagePoint& click,
                             const ClickDistanceParams& params = {});

enum class TwoClickStatus {
  Ok,
  FirstOutsideImage,   //!< the first click is off the image
  FirstNoDepth,        //!< the first click has no depth within the radius
  SecondOutsideImage,  //!< the second click is off the image
  SecondNoDepth,       //!< the second click has no depth within the radius
};
//! "ok", "first click: outside image", "first click: no depth", "second click: ...".
const char* to_string(TwoClickStatus status);

//! Two clicks' distance.
struct TwoClickDistance {
  //! The first failing click names the status (the first is judged first).
  TwoClickStatus status{TwoClickStatus::FirstNoDepth};
  ClickPoint first;
  ClickPoint second;
  //! |p_second − p_first| [m] when ok(), NaN otherwise.
  double distance_m{0.0};

  bool ok() const { return status == TwoClickStatus::Ok; }
};

//! The metric distance between the physical points of two clicks in the same registered
//! depth `cloud`. Throws as click_distance does (params.reference_k is not used).
TwoClickDistance two_click_distance(const perception::OrganisedCloud& cloud,
                                    const vpImagePoint& first, const vpImagePoint& second,
                                    const ClickDistanceParams& params = {});

}  // namespace vistask::interfaces::display
