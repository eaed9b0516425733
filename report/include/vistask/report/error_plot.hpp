#pragma once
//! \file error_plot.hpp
//! A gnuplot plot of a servo run's error: the RMS of the error rows of each unit per step
//! (log scale), a dashed vertical line labelled with the stage's name at each stage change,
//! and each stage's tolerances as horizontal lines over its steps. The script is
//! relocatable: it names its data and its image without a folder, so that
//! `cd DIR && gnuplot error.gp` remakes the image wherever the folder was moved.

#include <string>

#include <vistask/report/stage_log.hpp>
#include <vistask/vs/trace.hpp>

namespace vistask::report {

//! What write_error_plot wrote.
struct ErrorPlot {
  //! The file names in the folder: data, script, and image (empty when it was not made).
  std::string data, script, image;
  //! Why there is no image (gnuplot not installed or it failed), empty otherwise.
  std::string why_not;
};

//! Writes dir/stem.dat (step, time, the RMS per unit: px, m, rad, N, '?' where a step has
//! no such row), dir/stem.gp, and runs gnuplot in dir for dir/stem.png. The steps'
//! units come from the task of the stage in `log` that holds them. Throws vistask::Error
//! naming the file when the data or the script cannot be written; a missing or failing
//! gnuplot is not an error (ErrorPlot::why_not says it).
ErrorPlot write_error_plot(const vs::Trace& trace, const StageLog& log, const std::string& dir,
                           const std::string& title, const std::string& stem = "error");

//! Runs `gnuplot script` in the folder `dir`, its stderr to /dev/null, spawned directly (no
//! shell); when `image` is given it must exist in `dir` afterwards. Empty on success, else why
//! not: "gnuplot is not installed", "gnuplot failed on SCRIPT", "gnuplot could not be started".
std::string run_gnuplot(const std::string& dir, const std::string& script,
                        const std::string& image = "");

}  // namespace vistask::report
