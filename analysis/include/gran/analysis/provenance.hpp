#pragma once
// The /gran_result provenance every gran-analyze result file carries.

#include <filesystem>
#include <string>
#include <vector>

#include "gran/formats/parameters.hpp"

namespace gran::analysis {

/// command_line (the effective invocation, gran/formats/command_line.hpp), inputs
/// (space-separated), software_version and git_commit.
[[nodiscard]] formats::Parameters result_provenance(
    const std::string& command_line, const std::vector<std::filesystem::path>& inputs);

}  // namespace gran::analysis
