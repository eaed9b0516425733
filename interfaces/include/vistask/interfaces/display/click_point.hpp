#pragma once
//! \file display/click_point.hpp
//! A click on the scene image lifted to 3D through the registered depth (thesis §5.2.1.2:
//! "the 2D pixel coordinates ... and depth from the Kinect give a 3D point"). The thesis
//! says nothing of a click on a pixel without depth (a dark or shiny object, its border, a
//! thin straw); here the nearest pixel with depth within a stated radius stands in for it,
//! and a click with none gets a status, never a made-up point.

#include <vistask/perception/cloud.hpp>

#include <visp3/core/vpImagePoint.h>
#include <visp3/core/vpTranslationVector.h>

namespace vistask::interfaces::display {

enum class ClickStatus {
  Ok,            //!< the clicked pixel, or one within the radius, has depth
  OutsideImage,  //!< the click is not on the depth image
  NoDepth,       //!< no pixel within the radius has depth
};

//! "ok", "outside image", "no depth".
const char* to_string(ClickStatus status);

struct ClickLiftParams {
  //! How far [px] from the clicked pixel a pixel with depth may stand in for it: 6 px is
  //! a fingertip's error on a touch pad at 640 x 480, and the width of the Kinect's
  //! depth-shadow band at an object's edge at 1 m (about 1 cm).
  double search_radius_px{6.0};

  //! Throws vistask::Error naming a negative or non-finite radius.
  void validate() const;
};

struct ClickPoint {
  ClickStatus status{ClickStatus::NoDepth};
  //! The 3D point in the sensor frame k [m] (valid when status is Ok).
  vpTranslationVector p_k;
  //! The pixel whose depth was used, and its distance from the click [px].
  int u{-1};
  int v{-1};
  double offset_px{0.0};

  bool ok() const { return status == ClickStatus::Ok; }
};

//! Lifts the click (u, v) [px] (column, row; the top-left pixel's centre is (0, 0)) through
//! `cloud`, an organised cloud of the registered depth. The clicked pixel is the nearest
//! integer pixel; when it has no depth, the pixel with depth nearest to the click within
//! params.search_radius_px is used (the first in row-major order among equally near ones).
//! Throws vistask::Error on an unorganised or empty cloud or a non-finite click.
ClickPoint lift_click(const perception::OrganisedCloud& cloud, const vpImagePoint& click,
                      const ClickLiftParams& params = {});

}  // namespace vistask::interfaces::display
