#include <vistask/report/report.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <visp3/io/vpImageIo.h>

#include <vistask/core/error.hpp>
#include <vistask/report/trace_csv.hpp>

namespace vistask::report {

namespace fs = std::filesystem;

namespace {

std::string figure(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", x);
  return b;
}

// A cell of a Markdown table: no '|' or line breaks inside.
std::string md_cell(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|')
      out += "\\|";
    else if (c == '\n')
      out += ' ';
    else
      out += c;
  }
  return out;
}

// A link target: spaces and parentheses would end a Markdown link.
std::string md_target(const std::string& name) {
  std::string out;
  for (char c : name) {
    if (c == ' ')
      out += "%20";
    else if (c == '(')
      out += "%28";
    else if (c == ')')
      out += "%29";
    else
      out += c;
  }
  return out;
}

}  // namespace

void prepare_folder(const std::string& dir) {
  if (dir.empty()) throw Error("cannot create the report folder '': the name is empty");
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw Error("cannot create the report folder '" + dir +
                "': " + (ec ? ec.message() : std::string("it is not a folder")));
  const fs::path probe = fs::path(dir) / ".vistask_write_check";
  {
    std::ofstream out(probe);
    out << "ok\n";
    out.flush();
    if (!out) throw Error("cannot write in the report folder '" + dir + "'");
  }
  fs::remove(probe, ec);
}

Report::Report(std::string dir, std::string title)
    : dir_(std::move(dir)), title_(std::move(title)) {
  prepare_folder(dir_);
}

std::string Report::path(const std::string& name) const {
  return (fs::path(dir_) / name).string();
}

void Report::result(const std::string& text) {
  result_ = text;
}

void Report::heading(const std::string& text) {
  blocks_.push_back("## " + text + "\n");
}

void Report::paragraph(const std::string& text) {
  blocks_.push_back(text + "\n");
}

void Report::table(const std::vector<std::string>& header,
                   const std::vector<std::vector<std::string>>& rows) {
  std::ostringstream s;
  s << '|';
  for (const auto& h : header) s << ' ' << md_cell(h) << " |";
  s << "\n|";
  for (std::size_t k = 0; k < header.size(); ++k) s << "---|";
  s << '\n';
  for (const auto& r : rows) {
    s << '|';
    for (std::size_t k = 0; k < header.size(); ++k)
      s << ' ' << (k < r.size() ? md_cell(r[k]) : std::string()) << " |";
    s << '\n';
  }
  blocks_.push_back(s.str());
}

void Report::stages(const StageLog& log) {
  std::vector<std::vector<std::string>> rows;
  for (const StageLog::Span& span : log.spans()) {
    std::vector<std::string> r{span.stage.name};
    if (!span.result) {
      r.insert(r.end(), {"(not ended)", std::to_string(log.steps() - span.first_step), "", ""});
      rows.push_back(r);
      continue;
    }
    const vs::StageResult& res = *span.result;
    r.push_back(vs::to_string(res.status) + " (" + vs::to_string(res.exit) +
                (res.exit_name.empty() ? "" : ": " + res.exit_name) + ")");
    r.push_back(std::to_string(span.end_step - span.first_step));
    std::string rms;
    for (tasks::Unit u : span.stage.task.units()) {
      const auto tol = span.stage.tolerance(u);
      rms += (rms.empty() ? "" : ", ") + figure(res.rms[u]) + " " + tasks::to_string(u) +
             (tol ? " (tolerance " + figure(*tol) + ")" : "");
    }
    r.push_back(rms);
    r.push_back(res.reason.empty() ? "-" : res.reason);
    rows.push_back(r);
  }
  table({"stage", "ended", "steps", "final RMS of the rows", "why it stopped"}, rows);
}

std::vector<Column> Report::trace(const vs::Trace& trace, const StageLog& log,
                                  const std::vector<std::string>& cameras,
                                  const std::string& name) {
  const fs::path p = fs::path(dir_) / name;
  if (p.has_parent_path()) fs::create_directories(p.parent_path());
  std::vector<Column> cols = write_trace_csv(trace, log, cameras, p.string());
  const std::string stem = name.size() > 4 ? name.substr(0, name.size() - 4) : name;
  blocks_.push_back("- [" + name + "](" + md_target(name) + "): one row per step, " +
                    std::to_string(cols.size()) +
                    " columns labelled term|camera|component [unit]; [" + stem + "_columns.csv](" +
                    md_target(stem + "_columns.csv") + ") describes each column.\n");
  return cols;
}

ErrorPlot Report::error_plot(const vs::Trace& trace, const StageLog& log, const std::string& title,
                             const std::string& stem) {
  const fs::path p = fs::path(dir_) / stem;
  if (p.has_parent_path()) fs::create_directories(p.parent_path());
  const std::string sub = p.has_parent_path() ? p.parent_path().string() : dir_;
  const std::string leaf = p.filename().string();
  ErrorPlot plot = write_error_plot(trace, log, sub, title, leaf);
  const std::string prefix = fs::path(stem).has_parent_path()
                                 ? fs::path(stem).parent_path().string() + "/"
                                 : std::string();
  std::string block;
  if (!plot.image.empty())
    block += "![" + title + "](" + md_target(prefix + plot.image) + ")\n\n";
  else
    block += "(No plot image: " + plot.why_not + ".)\n\n";
  block +=
      "The RMS of the error rows per unit and step, with the stage changes (dashed) and "
      "each stage's tolerances (dotted). [" +
      prefix + plot.script + "](" + md_target(prefix + plot.script) +
      ") remakes it from its folder (`gnuplot " + plot.script + "`) on [" + prefix + plot.data +
      "](" + md_target(prefix + plot.data) + ").\n";
  blocks_.push_back(block);
  if (!plot.image.empty()) plot.image = prefix + plot.image;
  plot.data = prefix + plot.data;
  plot.script = prefix + plot.script;
  return plot;
}

void write_image(const vpImage<vpRGBa>& I, const std::string& path) {
  const fs::path p(path);
  std::error_code ec;
  // An older file is removed first, so that it cannot pass for the new one.
  if (fs::is_regular_file(p, ec)) fs::remove(p, ec);
  try {
    vpImageIo::write(I, path);
  } catch (const std::exception& e) {
    throw Error("cannot write the image '" + path + "': " + e.what());
  }
  if (!fs::is_regular_file(p, ec) || fs::file_size(p, ec) == 0)
    throw Error("cannot write the image '" + path + "'");
}

void Report::image(const std::string& name, const vpImage<vpRGBa>& I, const std::string& caption) {
  const fs::path p = fs::path(dir_) / name;
  std::error_code ec;
  if (p.has_parent_path()) fs::create_directories(p.parent_path(), ec);
  write_image(I, p.string());
  blocks_.push_back("![" + caption + "](" + md_target(name) + ")\n\n*" + caption + "*\n");
}

void Report::file(const std::string& name, const std::string& description) {
  if (!fs::exists(fs::path(dir_) / name))
    throw Error("the report names '" + path(name) + "', which is not there");
  blocks_.push_back("- [" + name + "](" + md_target(name) + "): " + description + "\n");
}

std::string Report::markdown() const {
  std::ostringstream s;
  s << "# " << title_ << "\n\n";
  if (!result_.empty()) s << "**Result:** " << result_ << "\n\n";
  for (const auto& b : blocks_) s << b << '\n';
  return s.str();
}

std::string Report::write() const {
  const std::string p = path("report.md");
  std::ofstream out(p);
  if (!out) throw Error("cannot write the report page '" + p + "'");
  out << markdown();
  out.flush();
  if (!out) throw Error("writing the report page '" + p + "' failed");
  return p;
}

}  // namespace vistask::report
