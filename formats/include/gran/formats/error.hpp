#pragma once
// The one exception type of gran::formats: a file does not hold what we need.

#include <stdexcept>
#include <string>

namespace gran::formats {

/// Thrown for every data problem in a file being read or written. The message always has the
/// form `file: /hdf5/path: expected X, found Y` (or `file: /hdf5/path: <what went wrong>`), so a
/// user can find the offending object with h5dump.
class FormatError : public std::runtime_error {
 public:
  FormatError(const std::string& file, const std::string& hdf5_path, const std::string& what)
      : std::runtime_error(file + ": " + hdf5_path + ": " + what) {}
};

}  // namespace gran::formats
