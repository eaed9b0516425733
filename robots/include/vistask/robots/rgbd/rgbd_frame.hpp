#pragma once
//! \file rgbd/rgbd_frame.hpp
//! One frame of an RGB-D sensor: registered depth, colour and ground-truth label images
//! on the same pixel grid, with the intrinsics and the sensor pose. Frame k is the sensor
//! (camera) frame: z along the optical axis, x right, y down, as for any ViSP camera.

#include <array>
#include <cstdint>
#include <optional>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpRGBa.h>
#include <visp3/core/vpTranslationVector.h>

namespace vistask::robots {

struct RgbdFrame {
  //! Depth along z_k [m] per pixel; NaN where the sensor gives no depth.
  vpImage<float> depth;
  vpImage<vpRGBa> colour;
  //! Ground-truth id of the solid seen at each pixel (SceneSolid::id), 0 for none. Labels
  //! are noise-free: a pixel with missing depth keeps its label.
  vpImage<std::uint16_t> label;
  //! Pinhole intrinsics without distortion; pixel (u, v) = (column, row), the top-left
  //! pixel's centre is (0, 0).
  vpCameraParameters intrinsics;
  vpHomogeneousMatrix wMk;

  unsigned width() const { return depth.getWidth(); }
  unsigned height() const { return depth.getHeight(); }
};

//! The 3D point seen at integer pixel (u, v), in k: depth(v, u) * (x, y, 1) with (x, y) the
//! normalised coordinates of the pixel. nullopt outside the image or where depth is NaN.
std::optional<vpTranslationVector> point_at(const RgbdFrame& frame, int u, int v);

//! The pixel (u, v) where the point p_k (in k, z > 0) projects; nullopt behind the sensor.
std::optional<std::array<double, 2>> pixel_of(const RgbdFrame& frame,
                                              const vpTranslationVector& p_k);

}  // namespace vistask::robots
