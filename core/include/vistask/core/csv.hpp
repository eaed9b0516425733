#pragma once
//! \file csv.hpp
//! CSV cells (RFC 4180): the traces' files quote a cell only when it holds a separator, a
//! quote or a line break, doubling its quotes.

#include <string>

namespace vistask {

inline std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

}  // namespace vistask
