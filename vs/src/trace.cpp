#include <vistask/vs/trace.hpp>

#include <algorithm>
#include <fstream>
#include <map>
#include <utility>

#include <vistask/core/csv.hpp>
#include <vistask/core/error.hpp>

namespace vistask::vs {

void Trace::write_csv(const std::string& path) const {
  std::size_t nq = 0, nqdot = 0, ne = 0;
  std::map<std::pair<std::size_t, std::string>, std::size_t> features;  // (camera, name)
  for (const auto& r : rows_) {
    nq = std::max<std::size_t>(nq, r.q.size());
    nqdot = std::max<std::size_t>(nqdot, r.qdot.size());
    ne = std::max<std::size_t>(ne, r.e.size());
    for (std::size_t c = 0; c < r.views.camera_count(); ++c)
      for (const auto& kv : r.views[c].points()) features.emplace(std::make_pair(c, kv.first), 0);
  }
  std::size_t col = 0;
  for (auto& kv : features) kv.second = col++;

  std::ofstream out(path);
  if (!out) throw Error("Trace::write_csv: cannot open '" + path + "' for writing");
  out.precision(12);
  out << "iter,stage,status,norm_e,rms_px";
  for (std::size_t i = 0; i < nq; ++i) out << ",q" << i;
  for (std::size_t i = 0; i < nqdot; ++i) out << ",qdot" << i;
  for (std::size_t i = 0; i < ne; ++i) out << ",e" << i;
  for (const auto& kv : features) {
    const std::string base = "cam" + std::to_string(kv.first.first) + "." + kv.first.second;
    out << ',' << csv_cell(base + ".u") << ',' << csv_cell(base + ".v");
  }
  out << '\n';

  auto vec = [&out](const vpColVector& v, std::size_t width) {
    for (std::size_t i = 0; i < width; ++i) {
      out << ',';
      if (i < v.size()) out << v[static_cast<unsigned>(i)];
    }
  };
  std::vector<const vpImagePoint*> cells(features.size());
  for (const auto& r : rows_) {
    out << r.iteration << ',' << r.stage << ',' << to_string(r.status) << ',' << r.norm_e << ','
        << r.rms_px;
    vec(r.q, nq);
    vec(r.qdot, nqdot);
    vec(r.e, ne);
    std::fill(cells.begin(), cells.end(), nullptr);
    for (std::size_t c = 0; c < r.views.camera_count(); ++c)
      for (const auto& kv : r.views[c].points())
        cells[features.at(std::make_pair(c, kv.first))] = &kv.second;
    for (const vpImagePoint* p : cells) {
      if (p)
        out << ',' << p->get_u() << ',' << p->get_v();
      else
        out << ",,";
    }
    out << '\n';
  }
  out.flush();
  if (!out) throw Error("Trace::write_csv: writing '" + path + "' failed");
}

}  // namespace vistask::vs
