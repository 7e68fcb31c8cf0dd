#pragma once
// The CSV form of write_results: one table per file (layout in result_writer.hpp and
// data-schema/README.md, "Result files").

#include <filesystem>
#include <string>

#include "gran/formats/result_writer.hpp"

namespace gran::formats::detail {

/// Writes every table of `results` as its own CSV file (the first table to `path`, the others
/// beside it) and renames them into place once all are written: the others first, `path`
/// last. `creator` is the "gran <version> (<commit>)" line of the header.
void write_csv_results(const std::filesystem::path& path, const ResultSet& results,
                       const std::string& creator);

}  // namespace gran::formats::detail
