#pragma once
// A result set's tables and columns by name, for tests. Names are C strings: a std::string made
// from a literal would be a temporary beside the returned reference, which GCC 14's
// -Wdangling-reference takes for a reference into it.

#include <stdexcept>
#include <string>
#include <vector>

#include "gran/formats/result_writer.hpp"

namespace gran::test_support {

inline const formats::ResultTable& table(const formats::ResultSet& set, const char* name) {
  for (const auto& t : set.tables) {
    if (t.name == name) return t;
  }
  throw std::invalid_argument(std::string("no table ") + name);
}

inline const std::vector<double>& column(const formats::ResultTable& table, const char* name) {
  for (const auto& c : table.columns) {
    if (c.name == name) return c.values;
  }
  throw std::invalid_argument(std::string("no column ") + name + " in " + table.name);
}

}  // namespace gran::test_support
