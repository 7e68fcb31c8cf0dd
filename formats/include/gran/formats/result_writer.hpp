#pragma once
// Writes analysis results (gran-analyze corr, collisions, pressure, vortex, ...) as HDF5 or
// CSV, chosen by the output file's extension. One layout for every analysis; data-schema/
// documents it and each analysis's tables.
//
// HDF5 (.h5): /gran_result with attrs kind, schema_version, creator; one group per table at
//   /<table name> (e.g. /run0/correlation) with attrs from `attributes`, and one float64 1-D
//   dataset per column with attrs `unit` and `description`.
// CSV (.csv): one table per file, each read by pandas.read_csv(file, comment="#"): the first
//   table (the analysis's main one) in OUT.csv, every other table T in OUT.<T, '/' as '.'>.csv;
//   '#'-comment lines carry kind, provenance and the list of table files (OUT.csv), the
//   table's attributes and column units; then one header row of column names and the rows.

#include <filesystem>
#include <string>
#include <vector>

#include "gran/formats/parameters.hpp"

namespace gran::formats {

struct ResultColumn {
  std::string name;
  std::string unit;     ///< reduced units, e.g. "v0^2", "sigma", "1"
  std::string meaning;  ///< one line
  std::vector<double> values;
};

struct ResultTable {
  std::string name;       ///< HDF5 group path relative to the root, e.g. "run0/correlation"
  Parameters attributes;  ///< scalars describing the table (source file, L, N, frames used, ...)
  std::vector<ResultColumn> columns;  ///< all of equal length
};

struct ResultSet {
  std::string kind;       ///< analysis name: "corr", "collisions", "pressure", "vortex", ...
  Parameters provenance;  ///< command line, inputs, software version
  std::vector<ResultTable> tables;
};

/// Writes `results` to `path`: `.h5` -> HDF5, `.csv` -> CSV files; any other extension throws
/// std::invalid_argument naming the path. Writes to temporary names and renames on success
/// (a CSV result's main file last), so a failed run never leaves a half-written result. CSV:
/// table files an earlier result at `path` named and this one does not are removed.
void write_results(const std::filesystem::path& path, const ResultSet& results);

}  // namespace gran::formats
