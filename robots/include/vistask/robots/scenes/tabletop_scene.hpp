#pragma once
//! \file scenes/tabletop_scene.hpp
//! Seeded random tabletop scenes: a table (a finite horizontal plane) on a floor, with
//! objects (boxes, cylinders, spheres) standing on it, and an RGB-D sensor pose looking
//! down at the table.

#include <cstdint>
#include <vector>

#include <visp3/core/vpHomogeneousMatrix.h>

#include <vistask/robots/rgbd/rgbd_scene.hpp>

namespace vistask::robots {

struct TabletopSceneParams {
  int min_objects{3};
  int max_objects{8};
  //! Object size range: every edge, diameter and height is drawn in it [m].
  double min_object_size{0.04};
  double max_object_size{0.20};
  //! Table top: a rectangle at table_height above the floor [m].
  double table_length{1.2};
  double table_width{0.8};
  double table_height{0.75};
  //! Sensor: distance from the table centre [m], and the angle of the optical axis below
  //! the horizontal [deg].
  double min_distance{0.6};
  double max_distance{1.5};
  double min_tilt_deg{30.0};
  double max_tilt_deg{60.0};
  //! Every object's nearest point is at least this far from the sensor's centre [m, >= 0]:
  //! the default keeps the whole scene beyond a Kinect's 0.4 m minimum depth anywhere in
  //! its view (0.4 m / cos 36.9 deg, the half diagonal of its 57 x 43 deg field), so that
  //! no object is cut in pieces by the sensor's blind zone. The sensor pose is drawn again
  //! until it holds. 0 disables the test.
  double min_object_range{0.5};

  void validate() const;
};

struct TabletopScene {
  RgbdScene scene;
  //! The sensor pose the scene was made for.
  vpHomogeneousMatrix wMk;
  std::uint16_t table_id{0};
  std::uint16_t floor_id{0};
  //! The ids of the objects on the table.
  std::vector<std::uint16_t> object_ids;
};

//! A random scene: objects do not overlap each other, stand on the table (a face or a cap
//! on it, rotated about the vertical) and lie inside it; the world frame's z is up, the
//! floor is z = 0. Deterministic in seed.
//!
//! The floor (id 1) is a 12 m square plane at z = 0, the table top (id 2) a plane centred
//! on (0, 0, table_height) with its length along x_w. Objects get ids 3, 4, ... and distinct
//! colours; their footprints keep 2 cm from each other and from the table's edges. The
//! sensor's optical axis passes within 5 cm of the table centre, and no object comes within
//! min_object_range of it. Throws vistask::Error on invalid parameters, when min_objects do
//! not fit on the table, or when no sensor pose drawn keeps min_object_range.
TabletopScene random_tabletop(std::uint64_t seed, const TabletopSceneParams& params = {});

}  // namespace vistask::robots
