#pragma once
// The one exception type of gran::sim for a simulation that cannot go on (an overlap, a
// checkpoint that does not fit the run). Bad user parameters are std::invalid_argument naming
// the option; file problems are gran::formats::FormatError.

#include <stdexcept>
#include <string>

namespace gran::sim {

class SimulationError : public std::runtime_error {
 public:
  explicit SimulationError(const std::string& what) : std::runtime_error("gran-sim: " + what) {}
};

}  // namespace gran::sim
