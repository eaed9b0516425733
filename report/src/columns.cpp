#include <vistask/report/columns.hpp>

namespace vistask::report {

std::string Column::label() const {
  const std::string in_unit = unit.empty() ? "" : " [" + unit + "]";
  if (quantity == "e")
    return term + "|" + (camera.empty() ? "-" : camera) + "|" + component + in_unit;
  if (quantity == "feature") return camera + "|" + term + "|" + component + in_unit;
  if (quantity == "q" || quantity == "qdot") return quantity + component + in_unit;
  return quantity + in_unit;
}

bool operator==(const Column& a, const Column& b) {
  return a.quantity == b.quantity && a.term == b.term && a.camera == b.camera &&
         a.component == b.component && a.unit == b.unit;
}

std::vector<Column> error_columns(const tasks::Task& task,
                                  const std::vector<std::string>& cameras) {
  std::vector<Column> out;
  for (const tasks::RowInfo& row : task.row_info(cameras.size())) {
    Column c;
    c.quantity = "e";
    c.term = task.term_name(row);
    if (row.camera != tasks::RowInfo::kNoCamera) c.camera = cameras.at(row.camera);
    c.component = task.component_name(row);
    c.unit = tasks::to_string(row.unit);
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace vistask::report
