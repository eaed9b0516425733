#pragma once
//! \file cameras/pixel_noise.hpp
//! Seeded Gaussian pixel noise for simulated observations.

#include <visp3/core/vpImagePoint.h>

#include <vistask/core/random.hpp>

namespace vistask::robots {

//! Isotropic Gaussian noise on pixel coordinates.
struct PixelNoise {
  //! Standard deviation on u and on v [px]; 0 disables the noise.
  double sigma_px{0.0};
  //! Seed of the random sequence.
  unsigned seed{1};

  //! Throws vistask::Error when sigma_px is negative or not finite.
  void validate() const;
};

//! The random state of a PixelNoise: the same seed gives the same sequence.
class NoiseSource {
 public:
  //! Validates the parameters.
  explicit NoiseSource(const PixelNoise& params);

  //! One draw from N(0, sigma_px^2) [px].
  double draw_px();
  //! p with independent noise added to u and v.
  vpImagePoint perturb(const vpImagePoint& p_px);
  //! The parameters.
  const PixelNoise& params() const { return params_; }

 private:
  PixelNoise params_;
  Rng rng_;
};

}  // namespace vistask::robots
