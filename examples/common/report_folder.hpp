#pragma once
//! \file report_folder.hpp
//! The examples' report folders (vistask::report): made and checked before the run, so that
//! a folder that cannot be written stops the program at once, with one line on stderr and
//! exit status 1, instead of after the run.

#include <cstdio>
#include <optional>
#include <string>

#include <vistask/core/error.hpp>
#include <vistask/report/report.hpp>

namespace vistask::examples {

//! The report for `program` in `dir`, or nothing (the error said on stderr) when the folder
//! cannot be made or written.
inline std::optional<report::Report> open_report(const char* program, const std::string& dir,
                                                 const std::string& title) {
  try {
    return report::Report(dir, title);
  } catch (const Error& e) {
    std::fprintf(stderr, "%s: %s\n", program, e.what());
    return std::nullopt;
  }
}

//! Writes the page; says where on stdout, or the error on stderr. False on an error.
inline bool finish_report(const char* program, const report::Report& r) {
  try {
    std::printf("report: %s\n", r.write().c_str());
    return true;
  } catch (const Error& e) {
    std::fprintf(stderr, "%s: %s\n", program, e.what());
    return false;
  }
}

}  // namespace vistask::examples
