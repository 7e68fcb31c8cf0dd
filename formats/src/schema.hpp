#pragma once
// Private to gran::formats: the machine-readable schema data-schema/trajectory.tsv, compiled in.

#include <string>
#include <string_view>
#include <vector>

namespace gran::formats::detail {

/// One row of a schema TSV (header: path type dtype shape unit required meaning).
struct SchemaRow {
  std::string path;   ///< absolute HDF5 path, `{name}` for a varying component, `@attr` suffix
  std::string type;   ///< group | dataset | attribute
  std::string dtype;  ///< float64 | float32 | int64 | int32 | uint64 | string | any | -
  std::string shape;  ///< scalar, -, or like [F][N][2]
  std::string unit;
  bool required = false;
  std::string meaning;
};

/// The text of data-schema/trajectory.tsv as it was at build time.
std::string_view trajectory_schema_tsv();

/// Parses a schema TSV; throws std::runtime_error naming `source` and the line on a bad row.
std::vector<SchemaRow> parse_schema(std::string_view tsv, const std::string& source);

/// The parsed trajectory schema (parsed once).
const std::vector<SchemaRow>& trajectory_schema();

}  // namespace gran::formats::detail
