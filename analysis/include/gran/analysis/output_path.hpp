#pragma once
// Checks an analysis's -o path before any work is done.

#include <filesystem>

namespace gran::analysis {

/// Throws std::invalid_argument naming -o unless `path` ends in .h5 or .csv (what
/// formats::write_results accepts).
void check_output_extension(const std::filesystem::path& path);

}  // namespace gran::analysis
