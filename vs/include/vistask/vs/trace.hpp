#pragma once
//! \file trace.hpp
//! A record of servo steps for reports, plots and tests.

#include <cstddef>
#include <string>
#include <vector>

#include <visp3/core/vpColVector.h>

#include <vistask/tasks/views.hpp>
#include <vistask/vs/servo_status.hpp>

namespace vistask::vs {

//! One servo step.
struct TraceRow {
  //! Step count of the loop (0-based, across stages).
  std::size_t iteration{0};
  //! Index of the stage in its sequence (0 for a lone stage).
  std::size_t stage{0};
  //! Loop time at the start of the step [s].
  double time{0.0};
  ServoStatus status{ServoStatus::Running};
  //! q read at the start of the step (empty when the readout failed).
  vpColVector q;
  //! The velocity commanded (zero when the step stopped the robot).
  vpColVector qdot;
  //! The task error (empty when it could not be evaluated).
  vpColVector e;
  //! ‖e‖₂ and the RMS of the pixel rows [px].
  double norm_e{0.0};
  double rms_px{0.0};
  //! The observations of the step.
  tasks::Views views;
};

//! The rows of a run, in order.
class Trace {
 public:
  void clear() { rows_.clear(); }
  void push_back(TraceRow row) { rows_.push_back(std::move(row)); }
  const std::vector<TraceRow>& rows() const { return rows_; }
  std::size_t size() const { return rows_.size(); }
  bool empty() const { return rows_.empty(); }
  const TraceRow& operator[](std::size_t i) const { return rows_.at(i); }

  //! Writes a CSV file: a header line
  //!   iter,stage,status,norm_e,rms_px,q0..q{n-1},qdot0..qdot{n-1},e0..e{m-1},
  //!   cam\<c\>.\<feature\>.u,cam\<c\>.\<feature\>.v (for every camera/feature seen in any row,
  //!   cameras ascending, features by name)
  //! then one line per row; cells a row does not have (shorter e, invisible feature) are
  //! empty. Throws vistask::Error naming the path when it cannot be written.
  void write_csv(const std::string& path) const;

 private:
  std::vector<TraceRow> rows_;
};

}  // namespace vistask::vs
