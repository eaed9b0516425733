#pragma once
//! \file error.hpp
//! The one exception type of vistask, thrown for bad configuration (never per cycle).

#include <stdexcept>
#include <string>

namespace vistask {

//! Thrown when a configuration value is invalid; the message names the bad value.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace vistask
