#pragma once
// Checks a file against the machine-readable schema in data-schema/ (compiled in).

#include <filesystem>
#include <string>
#include <vector>

#include "gran/formats/progress.hpp"

namespace gran::formats {

struct ValidationProblem {
  std::string hdf5_path;
  std::string message;  ///< "expected X, found Y"
};

/// Every problem found in `path` (empty: the file conforms). Never throws for bad content;
/// an unreadable file is reported as a problem at "/". Reports its reading of the frames and
/// collision rows as `progress` asks ("file: frame 40 of 100, ...").
std::vector<ValidationProblem> validate_trajectory(const std::filesystem::path& path,
                                                   const ProgressOptions& progress = {});

/// Schema version written by this build (e.g. "1.0").
std::string schema_version();

}  // namespace gran::formats
