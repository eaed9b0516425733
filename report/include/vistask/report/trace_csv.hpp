#pragma once
//! \file trace_csv.hpp
//! A servo trace as CSV with labelled columns, and its column table.

#include <string>
#include <vector>

#include <vistask/report/columns.hpp>
#include <vistask/report/stage_log.hpp>
#include <vistask/vs/trace.hpp>

namespace vistask::report {

//! The columns of a trace's CSV: iter, stage, time [s], status, norm_e, rms_px [px], the
//! joints q0.., qdot0.., the error rows of every stage's task (a row of the same term,
//! camera, component and unit in two stages shares its column), then each camera's
//! features ("left|p1|u [px]"). `cameras` names the views' cameras in order.
std::vector<Column> trace_columns(const vs::Trace& trace, const StageLog& log,
                                  const std::vector<std::string>& cameras);

//! Writes the trace to `path`: a header of Column::label() cells (CSV-quoted where they hold
//! a comma), then one line per step; a cell a step does not have (another stage's row, an
//! invisible feature, an error that could not be evaluated) is empty. Beside it,
//! <path without .csv>_columns.csv lists each column: index, label, quantity, term, camera,
//! component, unit. A step's error rows are those of the task of the stage (in `log`) that
//! holds the step. Returns the columns; throws vistask::Error naming the file when it cannot
//! be written.
std::vector<Column> write_trace_csv(const vs::Trace& trace, const StageLog& log,
                                    const std::vector<std::string>& cameras,
                                    const std::string& path);

}  // namespace vistask::report
