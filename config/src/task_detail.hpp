#pragma once
// The `stages` list of task and scene files (task_file.hpp).

#include <string>
#include <vector>

#include <vistask/vs/stage.hpp>

#include "yaml_reader.hpp"

namespace vistask::config::detail {

//! The stages of a `stages` list; with `features` not empty, each named feature must be one.
vs::Sequence stages(const Node& list, const std::vector<std::string>& features);

}  // namespace vistask::config::detail
