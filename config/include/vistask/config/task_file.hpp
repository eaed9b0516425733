#pragma once
//! \file task_file.hpp
//! Task sequences in YAML: a mapping with one key, `stages`, a list of stages run in order,
//! each a composed image task (thesis eq. 3.8: its terms stacked by tasks' `&&`):
//! \code{.yaml}
//! stages:
//!   - name: approach
//!     tolerance_px: 2.0           # RMS of the error at which the stage has converged [px]
//!     max_iterations: 300         # optional (300)
//!     task:
//!       - point_to_point: [p1, p5_pre]      # E_pp(a, b) = b - a (thesis eq. 3.6)
//!       - point_to_line: [p2, h1, h2]       # E_pl(p, line(a, b)) (thesis eq. 3.7)
//!       - point_to_target: {feature: p3, target_px: [320.0, 240.0]}   # [u, v] in px
//! \endcode
//! A malformed file throws vistask::Error naming the file, the line and the key.

#include <string>
#include <vector>

#include <vistask/vs/stage.hpp>

namespace vistask::config {

//! Reads a task file. With `features` not empty, each feature a term names must be one of
//! them. Throws vistask::Error naming the file, line and key.
vs::Sequence read_task_file(const std::string& path, const std::vector<std::string>& features = {});

}  // namespace vistask::config
