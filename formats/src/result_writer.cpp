// write_results: the one HDF5/CSV writer of analysis results (layout in result_writer.hpp and
// data-schema/README.md, "Result files").

#include "gran/formats/result_writer.hpp"

#include <set>
#include <stdexcept>

#include "csv_results.hpp"
#include "gran/formats/error.hpp"
#include "gran/formats/validation.hpp"
#include "hdf5_io.hpp"
#include "parameters_io.hpp"
#include "result_files.hpp"

namespace gran::formats {

using detail::Handle;

namespace {

void check_tables(const std::filesystem::path& path, const ResultSet& results) {
  std::set<std::string> names;
  for (const ResultTable& table : results.tables) {
    if (table.name.empty() || table.name.front() == '/' || table.name.back() == '/') {
      throw std::invalid_argument(path.string() + ": result table name '" + table.name +
                                  "' must be a non-empty relative path like run0/correlation");
    }
    if (!names.insert(table.name).second) {
      throw std::invalid_argument(path.string() + ": result table '" + table.name +
                                  "' appears twice");
    }
    std::set<std::string> columns;
    for (const ResultColumn& column : table.columns) {
      if (column.name.empty() || column.name.find_first_of("/,#\n\"") != std::string::npos) {
        throw std::invalid_argument(path.string() + ": /" + table.name + ": column name '" +
                                    column.name +
                                    "' must be non-empty without / , # \" or newline");
      }
      if (!columns.insert(column.name).second) {
        throw std::invalid_argument(path.string() + ": /" + table.name + ": column '" +
                                    column.name + "' appears twice");
      }
      if (column.values.size() != table.columns.front().values.size()) {
        throw std::invalid_argument(
            path.string() + ": /" + table.name + "/" + column.name + ": expected " +
            std::to_string(table.columns.front().values.size()) + " values (as column " +
            table.columns.front().name + "), found " + std::to_string(column.values.size()));
      }
    }
  }
}

void write_hdf5(const std::filesystem::path& temporary, const std::filesystem::path& shown,
                const ResultSet& results) {
  Handle file = detail::create_file_as(temporary, shown);
  Handle root = detail::create_group(file.get(), "/gran_result");
  detail::write_string_attribute(root.get(), "kind", results.kind);
  detail::write_string_attribute(root.get(), "schema_version", schema_version());
  detail::write_string_attribute(root.get(), "creator", detail::creator());
  Handle provenance = detail::create_group(root.get(), "provenance");
  detail::write_parameters(provenance.get(), results.provenance);
  for (const ResultTable& table : results.tables) {
    Handle group = detail::create_group(file.get(), "/" + table.name, true);
    detail::write_parameter_attributes(group.get(), table.attributes);
    for (const ResultColumn& column : table.columns) {
      const hsize_t n = column.values.size();
      Handle space = detail::space_handle(H5Screate_simple(1, &n, nullptr));
      Handle dcpl = detail::plist_handle(H5Pcreate(H5P_DATASET_CREATE));
      Handle dataset =
          detail::dataset_handle(H5Dcreate2(group.get(), column.name.c_str(), H5T_IEEE_F64LE,
                                            space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT));
      if (!dataset || (n > 0 && H5Dwrite(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL,
                                         H5P_DEFAULT, column.values.data()) < 0)) {
        throw FormatError(shown.string(), "/" + table.name + "/" + column.name,
                          "expected to write the column, found that HDF5 refused it");
      }
      detail::write_string_attribute(dataset.get(), "unit", column.unit);
      detail::write_string_attribute(dataset.get(), "description", column.meaning);
    }
  }
  if (!file.reset()) {
    throw FormatError(shown.string(), "/", "expected to close the file, found an HDF5 error");
  }
}

}  // namespace

void write_results(const std::filesystem::path& path, const ResultSet& results) {
  const std::string extension = path.extension().string();
  if (extension != ".h5" && extension != ".csv") {
    throw std::invalid_argument(path.string() +
                                ": expected an output file ending in .h5 or .csv, found '" +
                                extension + "'");
  }
  check_tables(path, results);
  if (extension == ".csv") {
    detail::write_csv_results(path, results, detail::creator());
    return;
  }
  detail::write_through_temporary(
      path, [&](const std::filesystem::path& temporary) { write_hdf5(temporary, path, results); });
}

}  // namespace gran::formats
