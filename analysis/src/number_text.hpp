#pragma once
// Numbers in messages: shortest readable form ("26.3", "1e+09", "nan"), not std::to_string's
// fixed six decimals; the checks of positive parameters and of named choices that use them.

#include <cmath>
#include <cstdio>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

namespace gran::analysis::detail {

inline std::string number_text(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

/// Throws std::invalid_argument "option: expected a positive what, found value" unless value
/// is finite and > 0.
inline void require_positive(double value, const std::string& option, const std::string& what) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw std::invalid_argument(option + ": expected a positive " + what + ", found " +
                                number_text(value));
  }
}

/// The names of an enumeration's values, for an option that takes one of them.
template <class Enum>
using Names = std::span<const std::pair<Enum, std::string_view>>;

/// The value named `text`; throws std::invalid_argument "option: expected one of a, b, ...,
/// found 'text'" for any other text.
template <class Enum>
Enum parse_name(Names<Enum> names, const std::string& text, const std::string& option) {
  std::string list;
  for (const auto& [value, name] : names) {
    if (name == text) return value;
    list += (list.empty() ? "" : ", ") + std::string(name);
  }
  throw std::invalid_argument(option + ": expected one of " + list + ", found '" + text + "'");
}

template <class Enum>
std::string name_of(Names<Enum> names, Enum value) {
  for (const auto& [v, name] : names) {
    if (v == value) return std::string(name);
  }
  return {};
}

}  // namespace gran::analysis::detail
