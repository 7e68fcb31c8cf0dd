#pragma once
// Numbers in messages: shortest readable form ("26.3", "1e+09", "nan"), not std::to_string's
// fixed six decimals.

#include <cstdio>
#include <string>

namespace gran::analysis::detail {

inline std::string number_text(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

}  // namespace gran::analysis::detail
