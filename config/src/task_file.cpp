#include <vistask/config/task_file.hpp>

#include <algorithm>

#include <vistask/core/error.hpp>
#include <vistask/tasks/task.hpp>

#include "task_detail.hpp"

namespace vistask::config {

namespace detail {

namespace {

std::string feature(const Node& n, const std::vector<std::string>& features) {
  const std::string name = n.string();
  if (!features.empty() && std::find(features.begin(), features.end(), name) == features.end()) {
    std::string list;
    for (const std::string& f : features) list += (list.empty() ? "" : ", ") + f;
    n.fail("'" + name + "' is not one of the features (" + list + ")");
  }
  return name;
}

// One term: a mapping of one key, the primitive's name.
tasks::Task term(const Node& n, const std::vector<std::string>& features) {
  n.expect_map({"point_to_point", "point_to_line", "point_to_target"});
  if (n.size() != 1) n.fail("holds " + std::to_string(n.size()) + " primitives, a term is one");
  if (const auto pp = n.find("point_to_point")) {
    pp->expect_sequence(2);
    return tasks::point_to_point(feature((*pp)[0], features), feature((*pp)[1], features));
  }
  if (const auto pl = n.find("point_to_line")) {
    pl->expect_sequence(3);
    return tasks::point_to_line(feature((*pl)[0], features), feature((*pl)[1], features),
                                feature((*pl)[2], features));
  }
  const Node pt = n.at("point_to_target");
  pt.expect_map({"feature", "target_px"});
  const std::vector<double> uv = pt.at("target_px").numbers(2);
  return tasks::point_to_target(feature(pt.at("feature"), features),
                                tasks::Target::fixed(vpImagePoint(uv[1], uv[0])));
}

}  // namespace

vs::Sequence stages(const Node& list, const std::vector<std::string>& features) {
  list.expect_sequence();
  if (list.size() == 0) list.fail("holds no stage");
  vs::Sequence sequence;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const Node s = list[i];
    s.expect_map({"name", "tolerance_px", "max_iterations", "task"});
    vs::Stage stage;
    stage.name = s.at("name").string();
    stage.tolerance_px = s.at("tolerance_px").positive();
    if (const auto m = s.find("max_iterations"))
      stage.max_iterations = static_cast<std::size_t>(m->integer(1, 100000000));
    const Node terms = s.at("task");
    terms.expect_sequence();
    if (terms.size() == 0) terms.fail("holds no term");
    stage.task = term(terms[0], features);
    for (std::size_t k = 1; k < terms.size(); ++k)
      stage.task = stage.task && term(terms[k], features);
    try {
      sequence.then(stage);
    } catch (const Error& e) {
      s.fail(e.what());
    }
  }
  return sequence;
}

}  // namespace detail

vs::Sequence read_task_file(const std::string& path, const std::vector<std::string>& features) {
  const detail::Node root = detail::root(path);
  root.expect_map({"stages"});
  return detail::stages(root.at("stages"), features);
}

}  // namespace vistask::config
