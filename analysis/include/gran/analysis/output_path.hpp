#pragma once
// Checks an analysis's -o path before any work is done.

#include <filesystem>

namespace gran::analysis {

/// Throws std::invalid_argument naming -o unless `path` ends in .h5 or .csv (what
/// formats::write_results accepts) and its directory exists, so that a bad -o fails before
/// any work rather than after it.
void check_output_path(const std::filesystem::path& path);

/// Throws std::invalid_argument naming -o unless the directory of `path` exists.
void check_output_directory(const std::filesystem::path& path);

}  // namespace gran::analysis
