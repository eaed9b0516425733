#include <vistask/report/trace_csv.hpp>

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>
#include <utility>

#include <vistask/core/csv.hpp>
#include <vistask/core/error.hpp>

namespace vistask::report {

namespace {

std::string camera_name(const std::vector<std::string>& cameras, std::size_t c) {
  return c < cameras.size() ? cameras[c] : "camera" + std::to_string(c);
}

// The error columns of a step: the columns of its stage's task for the step's cameras, or
// none when no stage holds it or the rows do not match.
std::vector<Column> step_error_columns(const vs::TraceRow& row, const StageLog::Span* span,
                                       const std::vector<std::string>& cameras) {
  if (!span || row.e.size() == 0) return {};
  std::vector<std::string> names;
  for (std::size_t c = 0; c < row.views.camera_count(); ++c)
    names.push_back(camera_name(cameras, c));
  std::vector<Column> cols = error_columns(span->stage.task, names);
  if (cols.size() != row.e.size()) return {};
  return cols;
}

struct Layout {
  std::vector<Column> columns;
  std::size_t nq{0}, nqdot{0};
  std::size_t first_error{0}, first_feature{0};
  // (camera, feature) -> index of its u column.
  std::map<std::pair<std::size_t, std::string>, std::size_t> features;
};

Layout layout(const vs::Trace& trace, const StageLog& log,
              const std::vector<std::string>& cameras) {
  Layout L;
  for (const char* q : {"iter", "stage", "time", "status", "norm_e", "rms_px"}) {
    Column c;
    c.quantity = q;
    if (c.quantity == "time") c.unit = "s";
    if (c.quantity == "rms_px") c.unit = "px";
    L.columns.push_back(c);
  }
  for (const auto& r : trace.rows()) {
    L.nq = std::max<std::size_t>(L.nq, r.q.size());
    L.nqdot = std::max<std::size_t>(L.nqdot, r.qdot.size());
  }
  for (std::size_t i = 0; i < L.nq; ++i) L.columns.push_back({"q", "", "", std::to_string(i), ""});
  for (std::size_t i = 0; i < L.nqdot; ++i)
    L.columns.push_back({"qdot", "", "", std::to_string(i), ""});
  L.first_error = L.columns.size();
  for (std::size_t i = 0; i < trace.size(); ++i)
    for (Column& c : step_error_columns(trace[i], log.span_of(i), cameras))
      if (std::find(L.columns.begin() + static_cast<std::ptrdiff_t>(L.first_error), L.columns.end(),
                    c) == L.columns.end())
        L.columns.push_back(std::move(c));
  L.first_feature = L.columns.size();
  for (const auto& r : trace.rows())
    for (std::size_t c = 0; c < r.views.camera_count(); ++c)
      for (const auto& kv : r.views[c].points()) L.features.emplace(std::make_pair(c, kv.first), 0);
  for (auto& [key, index] : L.features) {
    index = L.columns.size();
    for (const char* uv : {"u", "v"})
      L.columns.push_back({"feature", key.second, camera_name(cameras, key.first), uv, "px"});
  }
  return L;
}

std::string columns_path(const std::string& path) {
  const std::string stem = path.size() > 4 && path.compare(path.size() - 4, 4, ".csv") == 0
                               ? path.substr(0, path.size() - 4)
                               : path;
  return stem + "_columns.csv";
}

}  // namespace

std::vector<Column> trace_columns(const vs::Trace& trace, const StageLog& log,
                                  const std::vector<std::string>& cameras) {
  return layout(trace, log, cameras).columns;
}

std::vector<Column> write_trace_csv(const vs::Trace& trace, const StageLog& log,
                                    const std::vector<std::string>& cameras,
                                    const std::string& path) {
  const Layout L = layout(trace, log, cameras);
  std::ofstream out(path);
  if (!out) throw Error("cannot write the trace '" + path + "'");
  out.precision(12);
  for (std::size_t k = 0; k < L.columns.size(); ++k)
    out << (k ? "," : "") << csv_cell(L.columns[k].label());
  out << '\n';
  std::vector<std::string> cells;
  for (std::size_t i = 0; i < trace.size(); ++i) {
    const vs::TraceRow& r = trace[i];
    const StageLog::Span* span = log.span_of(i);
    cells.assign(L.columns.size(), std::string());
    auto num = [](double x) {
      std::ostringstream s;
      s.precision(12);
      s << x;
      return s.str();
    };
    cells[0] = std::to_string(r.iteration);
    cells[1] = span ? span->stage.name : "";
    cells[2] = num(r.time);
    cells[3] = vs::to_string(r.status);
    if (r.e.size() > 0) {
      cells[4] = num(r.norm_e);
      cells[5] = num(r.rms_px);
    }
    for (unsigned k = 0; k < r.q.size(); ++k) cells[6 + k] = num(r.q[k]);
    for (unsigned k = 0; k < r.qdot.size(); ++k) cells[6 + L.nq + k] = num(r.qdot[k]);
    const std::vector<Column> errors = step_error_columns(r, span, cameras);
    for (std::size_t k = 0; k < errors.size(); ++k) {
      const auto it =
          std::find(L.columns.begin() + static_cast<std::ptrdiff_t>(L.first_error),
                    L.columns.begin() + static_cast<std::ptrdiff_t>(L.first_feature), errors[k]);
      cells[static_cast<std::size_t>(it - L.columns.begin())] = num(r.e[static_cast<unsigned>(k)]);
    }
    for (std::size_t c = 0; c < r.views.camera_count(); ++c)
      for (const auto& [name, p] : r.views[c].points()) {
        const std::size_t at = L.features.at(std::make_pair(c, name));
        cells[at] = num(p.get_u());
        cells[at + 1] = num(p.get_v());
      }
    for (std::size_t k = 0; k < cells.size(); ++k) out << (k ? "," : "") << cells[k];
    out << '\n';
  }
  out.flush();
  if (!out) throw Error("writing the trace '" + path + "' failed");

  const std::string table = columns_path(path);
  std::ofstream t(table);
  if (!t) throw Error("cannot write the column table '" + table + "'");
  t << "index,label,quantity,term,camera,component,unit\n";
  for (std::size_t k = 0; k < L.columns.size(); ++k) {
    const Column& c = L.columns[k];
    t << k << ',' << csv_cell(c.label()) << ',' << c.quantity << ',' << csv_cell(c.term) << ','
      << csv_cell(c.camera) << ',' << c.component << ',' << c.unit << '\n';
  }
  t.flush();
  if (!t) throw Error("writing the column table '" + table + "' failed");
  return L.columns;
}

}  // namespace vistask::report
