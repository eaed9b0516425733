#pragma once
//! \file report.hpp
//! Report folders for the examples: the trace as CSV, a gnuplot plot of the error per
//! iteration, and each camera's last image with targets, lines and feature trajectories.

#include <string>
#include <utility>
#include <vector>

#include <vistask/robots/cameras/camera.hpp>
#include <vistask/vs/trace.hpp>

namespace vistask::examples {

//! What to draw in a camera image.
struct Overlay {
  //! Target features: drawn as green crosses.
  std::vector<std::string> targets;
  //! Lines through two features: drawn in blue across the image.
  std::vector<std::pair<std::string, std::string>> lines;
  //! Features whose trajectories over the trace are drawn in red.
  std::vector<std::string> tracked;
};

//! Creates `dir` (and parents) when missing; throws vistask::Error when it cannot.
void make_directory(const std::string& dir);

//! Writes dir/error.dat and, when gnuplot is installed, dir/error.png (rms(e) and ‖e‖ per
//! iteration, log scale). Returns false when no plot could be made.
bool write_error_plot(const vs::Trace& trace, const std::string& dir, const std::string& title);

//! Draws the last observations of camera `index` of the trace with the overlay and writes
//! a PNG image of the camera's size to `path`.
void write_camera_image(const vs::Trace& trace, std::size_t index, const robots::Camera& camera,
                        const Overlay& overlay, const std::string& path);

}  // namespace vistask::examples
