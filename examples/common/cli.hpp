#pragma once
//! \file cli.hpp
//! The command-line conventions of every example, study and tool (CLI11):
//! - `--help` prints the usage with each option's default on stdout and exits 0;
//! - a usage error (unknown option, bad or missing value) prints one line on stderr, naming
//!   the option, and exits 2 (CLI11's own codes, 105-109, are not used);
//! - the program then exits 0 on success and 1 when its task fails.

#include <cstdio>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

namespace vistask::examples {

//! Exit status of a program whose task succeeded.
constexpr int kExitSuccess = 0;
//! Exit status of a program whose task failed (did not converge, bad input file, ...).
constexpr int kExitFailure = 1;
//! Exit status of a bad command line.
constexpr int kExitUsage = 2;

//! An App whose options all show their defaults in --help.
inline CLI::App& show_defaults(CLI::App& app) {
  app.option_defaults()->always_capture_default();
  return app;
}

//! One line on stderr, prefixed with the program's name; control characters (a newline in
//! a path or in a library's message) become '?'.
inline void print_error_line(const std::string& program, const std::string& message) {
  std::string line = message;
  for (char& c : line)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  std::fprintf(stderr, "%s: %s\n", program.c_str(), line.c_str());
}

//! Parses the command line: nullopt when the program should run, else the status to exit
//! with (kExitSuccess after --help, kExitUsage after a usage error, with its one line).
inline std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help
    return app.exit(e) == 0 ? kExitSuccess : kExitUsage;
  } catch (const CLI::ParseError& e) {
    std::string name = argc > 0 && argv[0] ? argv[0] : app.get_name();
    if (const auto slash = name.rfind('/'); slash != std::string::npos) name.erase(0, slash + 1);
    print_error_line(name, std::string(e.what()) + " (see --help)");
    return kExitUsage;
  }
  return std::nullopt;
}

}  // namespace vistask::examples
