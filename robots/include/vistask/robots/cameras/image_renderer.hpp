#pragma once
//! \file cameras/image_renderer.hpp
//! Grey (and grey-as-colour) images of what a simulated camera sees: a background plane,
//! dot markers and AprilTags, with seeded Gaussian pixel noise and optional blur.

#include <map>
#include <optional>
#include <utility>
#include <vector>

#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpMatrix.h>
#include <visp3/core/vpRGBa.h>

#include <vistask/core/random.hpp>
#include <vistask/robots/cameras/camera.hpp>
#include <vistask/robots/cameras/render_scene.hpp>

namespace vistask::robots {

//! How tags are rasterised. Both sample the tag's bitmap at the nearest cell (one texel per
//! cell, white border included) on the same supersampling grid.
enum class TagRaster {
  //! Each sample's ray back-projected onto the tag plane through the image-to-plane
  //! homography (K [r1 r2 t])^-1: the fast path.
  Homography,
  //! ViSP's vpImageSimulator on a supersampled region: the library reference.
  ImageSimulator,
};

//! Rendering parameters.
struct RenderParams {
  //! Standard deviation of the Gaussian noise added to each pixel [grey levels]; 0: none.
  double noise_sigma{0.0};
  //! Seed of the noise sequence.
  unsigned seed{1};
  //! Standard deviation of the Gaussian blur, applied before the noise [px]; 0: none.
  double blur_sigma_px{0.0};
  //! Grey level where nothing is drawn.
  unsigned char background_grey{200};
  //! Samples per pixel along each axis for dots and tags (anti-aliasing), in [1, 16].
  int supersampling{4};
  //! Smallest depth of a drawn point in the camera frame [m], > 0.
  double z_min{0.01};
  //! Tag rasteriser.
  TagRaster tag_raster{TagRaster::Homography};
  //! With TagRaster::Homography: supersample only the pixels whose footprint meets more
  //! than one texel value or the tag's outline; a pixel inside one texel value takes it
  //! directly. The frame is bit-identical to supersampling every pixel (the footprint's
  //! image on the tag is the convex quadrilateral of its corners' images, inside the
  //! cells its corners fall in); false samples every pixel, the reference.
  bool adaptive_supersampling{true};

  //! Throws vistask::Error naming the bad value.
  void validate() const;
};

//! What a render call drew.
struct RenderResult {
  //! Dots drawn (in front of the camera and overlapping the image).
  unsigned dots_drawn{0};
  //! Tags drawn (front face towards the camera, in front of it, overlapping the image).
  unsigned tags_drawn{0};
  //! Whether the background plane overlapped the image.
  bool background_drawn{false};
};

//! Renders scenes into images of a Camera's size. Layers: the background grey, the
//! background plane, then dots and tags from the farthest to the nearest centre (painter's
//! order), then blur, then noise, then rounding and clamping to [0, 255]. Integer pixel
//! coordinates are pixel centres, as in ViSP's camera model; a pixel's value is the mean
//! over its square footprint (supersampling^2 samples for dots and tags; one sample at the
//! centre for the background plane).
//!
//! Dots and tags with a point closer than z_min (or behind the camera) are skipped whole;
//! so are scene items whose validate() would throw. The noise sequence is owned: two
//! renderers built with the same parameters give bit-identical frame sequences.
class ImageRenderer {
 public:
  //! Validates the parameters (vistask::Error).
  explicit ImageRenderer(const RenderParams& params = {});

  //! Renders the scene seen by `camera` with the end-effector at wMe into I (resized to
  //! the camera's image). Never throws.
  RenderResult render(const Camera& camera, const vpHomogeneousMatrix& wMe,
                      const std::vector<DotMarker>& dots, const std::vector<TagMarker>& tags,
                      const std::optional<BackgroundPlane>& background, vpImage<unsigned char>& I);
  //! The same grey image in a colour one (R = G = B, A = 255). Never throws.
  RenderResult render(const Camera& camera, const vpHomogeneousMatrix& wMe,
                      const std::vector<DotMarker>& dots, const std::vector<TagMarker>& tags,
                      const std::optional<BackgroundPlane>& background, vpImage<vpRGBa>& I);

  //! The parameters.
  const RenderParams& params() const { return params_; }

 private:
  void compose(const Camera& camera, const vpHomogeneousMatrix& wMe,
               const std::vector<DotMarker>& dots, const std::vector<TagMarker>& tags,
               const std::optional<BackgroundPlane>& background, RenderResult& result);
  bool draw_background(const Camera& camera, const vpHomogeneousMatrix& cMw,
                       const BackgroundPlane& plane);
  bool draw_dot(const Camera& camera, const vpHomogeneousMatrix& cMx, const DotMarker& dot);
  bool draw_tag(const Camera& camera, const vpHomogeneousMatrix& cMt, const TagMarker& tag);
  bool draw_tag_homography(const Camera& camera, const vpHomogeneousMatrix& cMt,
                           const TagMarker& tag, double half, int i0, int i1, int j0, int j1);
  void blur();
  void add_noise();
  const vpImage<unsigned char>& texture(TagFamily family, int id);

  RenderParams params_;
  Rng rng_;
  std::vector<float> normal_table_;  // quantiles of N(0, 1), indexed by 16 random bits
  unsigned width_{0}, height_{0};
  std::vector<float> frame_;    // the image being composed [grey levels], row-major
  std::vector<float> scratch_;  // blur pass
  std::vector<float> noise_texture_;
  std::vector<float> plane_a_, plane_b_, plane_t_;  // one row of background hits
  std::vector<int> corner_cells_[2];                // texel cells of two rows of pixel corners
  std::map<std::pair<int, int>, vpImage<unsigned char>> textures_;
  vpImage<unsigned char> tag_samples_;  // supersampled tag region
  vpMatrix tag_depth_;                  // its depths (-1: not covered)
  vpImage<unsigned char> grey_;         // for the colour overload
};

}  // namespace vistask::robots
