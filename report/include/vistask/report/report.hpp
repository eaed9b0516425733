#pragma once
//! \file report.hpp
//! A report folder and its page, report.md: a title, the result, the tables, the images, the
//! plot and the data files, each named relative to the folder so that the folder can be
//! moved or served as it is.
//!
//! The folder is checked when the Report is made (created, then a file written and removed
//! in it), so that a program can refuse to start a long run whose report it could not keep.
//! Everything the report writes throws vistask::Error naming the file when it fails: an
//! image that cannot be written is an error, never a silent success.

#include <string>
#include <vector>

#include <visp3/core/vpImage.h>
#include <visp3/core/vpRGBa.h>

#include <vistask/report/columns.hpp>
#include <vistask/report/error_plot.hpp>
#include <vistask/report/stage_log.hpp>
#include <vistask/vs/trace.hpp>

namespace vistask::report {

//! Creates `dir` (and its parents) when missing and checks that a file can be written in
//! it. Throws vistask::Error "cannot create the report folder 'DIR': ..." or "cannot write
//! in the report folder 'DIR': ...".
void prepare_folder(const std::string& dir);

//! Writes an image to `path` (PNG, or the format its extension names) and checks that the
//! file is there: ViSP's writers do not always throw when it cannot be made. Throws
//! vistask::Error naming the file.
void write_image(const vpImage<vpRGBa>& I, const std::string& path);

class Report {
 public:
  //! Prepares the folder (prepare_folder; throws vistask::Error) for a page titled `title`.
  Report(std::string dir, std::string title);

  //! The folder, and a file's path in it.
  const std::string& dir() const { return dir_; }
  std::string path(const std::string& name) const;

  //! The result, shown under the title ("Converged in 212 steps, ...").
  void result(const std::string& text);
  //! A section heading.
  void heading(const std::string& text);
  //! A paragraph of text (Markdown).
  void paragraph(const std::string& text);
  //! A table: a header row and rows of cells.
  void table(const std::vector<std::string>& header,
             const std::vector<std::vector<std::string>>& rows);
  //! The table of the stages a loop ran: name, how it ended, steps, final RMS per unit
  //! against its tolerance, and the reason it stopped.
  void stages(const StageLog& log);
  //! Writes the trace (write_trace_csv) as `name` and links it and its column table.
  std::vector<Column> trace(const vs::Trace& trace, const StageLog& log,
                            const std::vector<std::string>& cameras,
                            const std::string& name = "trace.csv");
  //! Writes the error plot (write_error_plot) as `stem`.{dat,gp,png}; shows the image, links
  //! the script and the data, and says why when there is no image.
  ErrorPlot error_plot(const vs::Trace& trace, const StageLog& log, const std::string& title,
                       const std::string& stem = "error");
  //! Writes a PNG image `name` (a path relative to the folder; subfolders are made) and
  //! shows it with its caption. Throws vistask::Error naming the file when it cannot.
  void image(const std::string& name, const vpImage<vpRGBa>& I, const std::string& caption);
  //! Links a file the caller wrote in the folder, with what it holds; throws vistask::Error
  //! when it is not there.
  void file(const std::string& name, const std::string& description);

  //! Writes report.md; returns its path. Throws vistask::Error when it cannot.
  std::string write() const;
  //! The page as written by write().
  std::string markdown() const;

 private:
  std::string dir_, title_, result_;
  std::vector<std::string> blocks_;
};

}  // namespace vistask::report
