#pragma once
// Helpers of the config tests: the data files, and the message of a reader's error.

#include <functional>
#include <string>

#include <gtest/gtest.h>

#include <vistask/core/error.hpp>

namespace vistask::config::testing {

inline std::string data(const std::string& name) {
  return std::string(VISTASK_TEST_DATA_DIR) + "/config/" + name;
}

//! The message of the vistask::Error that `read` throws ("" and a failure when none).
inline std::string error_of(const std::function<void()>& read) {
  try {
    read();
  } catch (const vistask::Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no vistask::Error";
  return "";
}

}  // namespace vistask::config::testing
