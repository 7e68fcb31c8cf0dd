#pragma once
// The free-form /parameters tree: everything needed to reproduce a run.

#include <cstdint>
#include <map>
#include <string>
#include <variant>

namespace gran::formats {

/// A scalar run parameter. Strings are written as variable-length UTF-8.
using ParameterValue = std::variant<std::int64_t, double, std::string>;

/// Keys are paths relative to /parameters; a '/' in a key makes subgroups
/// (e.g. "restitution/epsilon" -> /parameters/restitution/epsilon).
using Parameters = std::map<std::string, ParameterValue>;

}  // namespace gran::formats
