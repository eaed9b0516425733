#pragma once
//! \file columns.hpp
//! The columns of a trace CSV, labelled from the task's row metadata (tasks::RowInfo): an
//! error row is named by its term, its camera, its component and its unit, never e0..e11.

#include <string>
#include <vector>

#include <vistask/tasks/task.hpp>

namespace vistask::report {

//! What one column of a trace CSV holds.
struct Column {
  //! "iter", "stage", "time", "status", "norm_e", "rms_px", "q", "qdot", "e" (an error
  //! row) or "feature" (a feature's pixel coordinate).
  std::string quantity;
  //! Error rows: the term's description ("point_to_point(p1, p5)"); features: the feature.
  std::string term;
  //! The camera's name (error rows of image terms, features); empty otherwise.
  std::string camera;
  //! Error rows: the row within its term ("u", "v", "distance", "x", "tux"); q, qdot: the
  //! joint index; features: "u" or "v".
  std::string component;
  //! "px", "m", "rad", "N", "s", or empty when the column has no unit.
  std::string unit;

  //! The header cell: "point_to_point(p1, p5)|left|u [px]" for an error row (camera "-"
  //! for Cartesian and joint rows), "left|p1|u [px]" for a feature, "q3" for a joint,
  //! "time [s]" for the others.
  std::string label() const;
  friend bool operator==(const Column& a, const Column& b);
};

//! The columns of the error rows of `task` seen by the cameras named `cameras` (the views'
//! camera order), one per row of task.row_info(cameras.size()), in the order of e.
std::vector<Column> error_columns(const tasks::Task& task, const std::vector<std::string>& cameras);

}  // namespace vistask::report
