#pragma once
// The message of the vistask::Error that f throws, for tests of bad input that check the
// error names what is wrong: "(no vistask::Error)" when f throws none, which no expected
// message matches.

#include <functional>
#include <string>

#include <vistask/core/error.hpp>

namespace vistask::test {

inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const vistask::Error& e) {
    return e.what();
  }
  return "(no vistask::Error)";
}

}  // namespace vistask::test
