#pragma once
//! \file error.hpp
//! The one exception type of vistask, thrown for bad configuration (never per cycle).

#include <cstdio>
#include <stdexcept>
#include <string>

namespace vistask {

//! Thrown when a configuration value is invalid; the message names the bad value.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

//! A number as an error message shows it: `%g`, so that 1e-09, 2 and -0.01 read as they are
//! (std::to_string would print 0.000000, 2.000000 and -0.010000).
inline std::string format_value(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

}  // namespace vistask
