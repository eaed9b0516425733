#pragma once
//! \file rgbd/rgbd_sensor.hpp
//! A simulated Kinect-class RGB-D sensor: ray-cast depth, colour and labels of an
//! RgbdScene, with a depth noise model that grows quadratically with depth, disparity
//! quantisation, and missing depth at discontinuities and grazing angles. Seeded.

#include <cstdint>
#include <memory>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpRGBa.h>
#include <visp3/core/vpTranslationVector.h>

#include <vistask/robots/rgbd/rgbd_frame.hpp>
#include <vistask/robots/rgbd/rgbd_scene.hpp>

namespace vistask::robots {

//! Depth noise and missing data. The defaults are those of a Kinect v1 (the sources are
//! cited in rgbd_sensor.cpp). Per pixel, in this order: missing where nothing is hit, at
//! grazing incidence or near a discontinuity (all judged on the noise-free depth); Gaussian
//! axial noise; disparity quantisation; missing outside the range (judged on the measured
//! depth).
struct DepthNoiseParams {
  //! Off: exact depth, no quantisation, no missing data except where nothing is hit.
  bool enabled{true};
  //! Axial noise sigma_z(z) = axial_a + axial_b (z - axial_z0)^2 [m] (axial_b in [1/m]).
  //! Measured for incidence angles below about 60-70 deg, used here up to the grazing limit.
  double axial_a{0.0012};
  double axial_b{0.0019};
  double axial_z0{0.4};
  //! Disparity quantisation: depth is rounded to the nearest multiple of disparity_step_px
  //! in disparity d = f b / z (0: no quantisation).
  double baseline_m{0.075};
  double disparity_step_px{0.125};
  //! Depth is missing where the angle between the viewing ray and the surface normal
  //! exceeds this [deg].
  double grazing_angle_deg{78.0};
  //! Depth is missing at pixels within this distance of a depth discontinuity larger than
  //! discontinuity_m [px]: a pixel is dropped when a pixel of the (2 discontinuity_px + 1)^2
  //! window around it has a noise-free depth differing by more than discontinuity_m, or
  //! sees nothing. 0 disables the test.
  int discontinuity_px{1};
  double discontinuity_m{0.03};
  //! Valid depth range [m]; outside it depth is missing.
  double min_range_m{0.4};
  double max_range_m{4.0};

  //! Throws vistask::Error naming the bad value.
  void validate() const;
};

struct RgbdSensorParams {
  unsigned width{640};
  unsigned height{480};
  //! Kinect-like: f = 525 px, principal point at the image centre.
  vpCameraParameters intrinsics{525.0, 525.0, 319.5, 239.5};
  DepthNoiseParams noise;
  //! Seed of the depth noise; frame n of a sensor draws from the sub-stream
  //! derive_seed(seed, n) (vistask/core/random.hpp): one normal variate per pixel, in
  //! raster order, whether the pixel has depth or not.
  std::uint64_t seed{1};
  //! Colour shading: Lambertian, from a directional light towards light_w (in w, need not
  //! be unit), plus an ambient fraction in [0, 1]: c = colour (ambient + (1 - ambient)
  //! max(0, n . l)).
  vpTranslationVector light_w{0.3, 0.2, 1.0};
  double ambient{0.35};
  //! Colour of pixels that see nothing.
  vpRGBa background{0, 0, 0, 255};

  //! Throws vistask::Error naming the bad value.
  void validate() const;
};

class RgbdSensor {
 public:
  //! Throws vistask::Error on invalid parameters.
  explicit RgbdSensor(const RgbdSensorParams& params = {});
  ~RgbdSensor();
  //! A copy continues from the same frame index (and so draws the same noise).
  RgbdSensor(const RgbdSensor& other);
  RgbdSensor& operator=(const RgbdSensor& other);
  RgbdSensor(RgbdSensor&&) noexcept;
  RgbdSensor& operator=(RgbdSensor&&) noexcept;

  //! Renders the scene seen from wMk (the pose of the sensor frame k in w). Deterministic:
  //! the n-th call of a sensor gives the same frame for the same seed, scene and pose. Throws
  //! vistask::Error if the scene is invalid (RgbdScene::validate).
  RgbdFrame render(const RgbdScene& scene, const vpHomogeneousMatrix& wMk);

  //! Renders into an existing frame, reusing its buffers (the per-cycle form).
  void render(const RgbdScene& scene, const vpHomogeneousMatrix& wMk, RgbdFrame& frame);

  const RgbdSensorParams& params() const { return params_; }
  //! The index of the next frame to render (the number of frames rendered so far).
  std::uint64_t frame_index() const { return frame_index_; }

 private:
  //! Per-pixel ray tables and per-frame scratch buffers, allocated once.
  struct Workspace;

  RgbdSensorParams params_;
  std::uint64_t frame_index_{0};
  std::unique_ptr<Workspace> ws_;
};

}  // namespace vistask::robots
