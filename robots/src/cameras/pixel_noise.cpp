#include <vistask/robots/cameras/pixel_noise.hpp>

#include <cmath>
#include <string>

#include <vistask/core/error.hpp>

namespace vistask::robots {

void PixelNoise::validate() const {
  if (!(sigma_px >= 0.0) || !std::isfinite(sigma_px)) {
    throw Error("PixelNoise: sigma_px = " + std::to_string(sigma_px) +
                " is not a non-negative number");
  }
}

NoiseSource::NoiseSource(const PixelNoise& params) : params_(params), rng_(params.seed) {
  params_.validate();
}

double NoiseSource::draw_px() {
  if (params_.sigma_px == 0.0) return 0.0;
  return params_.sigma_px * rng_.normal();
}

vpImagePoint NoiseSource::perturb(const vpImagePoint& p_px) {
  const double du = draw_px();
  const double dv = draw_px();
  return vpImagePoint(p_px.get_i() + dv, p_px.get_j() + du);
}

}  // namespace vistask::robots
