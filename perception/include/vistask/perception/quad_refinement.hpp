#pragma once
//! \file quad_refinement.hpp
//! Sub-pixel refinement of the corners of a dark square on a bright surround (an AprilTag's
//! black square) from its four edges: each edge is located across its length by the
//! area of a grey-level profile, a line is fitted to each edge, and the corners are the
//! intersections of adjacent lines.
//!
//! Why: libapriltag's quad fit leaves corner errors of 0.1-0.2 px on sharp synthetic views
//! that depend on where the edges fall on the pixel grid; the pose of a small tag inherits
//! them (about 0.4 deg and 3 mm for a 10 cm tag at 0.35 m). The edge profile is measured
//! by its area, (the moment-preserving edge position: for a step between levels lo and hi
//! the integral of (f - lo) / (hi - lo) across a window is the length of the window on
//! the bright side), which is unbiased for pixels that integrate light over their area
//! and under any symmetric blur. Edges must be straight: undistorted images.
//!
//! Pixel convention: vistask's (the top-left pixel centre is (0, 0)).

#include <array>
#include <string>
#include <vector>

#include <visp3/core/vpImage.h>
#include <visp3/core/vpImagePoint.h>

namespace vistask::perception {

struct QuadRefinementParams {
  //! Number of cells across the dark square (8 for the 36h11, 25h9 and 16h5 black
  //! squares: a one-cell black border around the data); the profile window stays inside
  //! the border cell and the white margin cell: half-width min(max_half_width_px,
  //! cell/2 - 0.5) px.
  double cells_across{8.0};
  double max_half_width_px{4.0};
  //! Squares whose cells are smaller than this are left as they are [px].
  double min_cell_px{4.0};
  //! Profiles closer than this share of the edge length to a corner are not used.
  double end_margin{0.12};
  //! At most this many profiles per edge (one per pixel of length below it).
  int max_profiles{80};
  //! Profiles with hi - lo below this are dropped [grey levels].
  double min_contrast{20.0};
  //! A refined corner farther than this from its start is refused [px].
  double max_shift_px{1.5};

  //! Throws vistask::Error naming the bad value.
  void validate() const;
};

enum class QuadRefinement {
  Refined,         //!< the four corners were replaced by the refined ones
  TooSmall,        //!< cells below min_cell_px: corners unchanged
  TooFewProfiles,  //!< an edge had fewer than 4 usable profiles: corners unchanged
  Rejected,        //!< a refined corner moved more than max_shift_px: corners unchanged
};
std::string to_string(QuadRefinement r);

//! Scratch buffers of refine_quad_corners(), kept between calls so that a refinement
//! allocates nothing once they have grown to the largest edge seen.
struct QuadRefinementWorkspace {
  std::vector<double> ts, es, profile, residuals, sorted;
  std::vector<char> use;
};

//! Refines `corners` (in order around the square, either direction) in place when it can;
//! otherwise leaves them unchanged and says why. Never throws on data.
QuadRefinement refine_quad_corners(const vpImage<unsigned char>& I,
                                   std::array<vpImagePoint, 4>& corners,
                                   const QuadRefinementParams& params = {});
//! The same, with the caller's scratch buffers (no allocation in steady state).
QuadRefinement refine_quad_corners(const vpImage<unsigned char>& I,
                                   std::array<vpImagePoint, 4>& corners,
                                   const QuadRefinementParams& params,
                                   QuadRefinementWorkspace& workspace);

}  // namespace vistask::perception
