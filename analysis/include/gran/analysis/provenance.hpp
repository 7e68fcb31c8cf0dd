#pragma once
// The /gran_result provenance every gran-analyze result file carries, and the result file of
// an analysis that makes one table per input file.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "gran/formats/parameters.hpp"
#include "gran/formats/result_writer.hpp"

namespace gran::analysis {

/// command_line, inputs (space-separated), software_version and git_commit.
[[nodiscard]] formats::Parameters result_provenance(
    const std::string& command_line, const std::vector<std::filesystem::path>& inputs);

/// Writes `output`: a result file of `kind` with the provenance and table(inputs[k], k) for
/// every input in order, then says so on `summary` (the tables are named run<k>/`table`).
void write_per_input_results(
    const std::string& kind, const std::string& command_line,
    const std::vector<std::filesystem::path>& inputs, const std::filesystem::path& output,
    const std::string& table,
    const std::function<formats::ResultTable(const std::filesystem::path&, std::size_t)>& make,
    std::ostream& summary);

}  // namespace gran::analysis
