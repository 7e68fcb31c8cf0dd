// write_csv_results: each result table as one CSV file that pandas.read_csv(path, comment="#"),
// numpy and spreadsheets read as a table (layout in data-schema/README.md, "Result files").

#include "csv_results.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <stdexcept>
#include <system_error>
#include <vector>

#include "gran/formats/error.hpp"
#include "gran/formats/validation.hpp"

namespace gran::formats::detail {

namespace {

std::string one_line(std::string text) {
  for (char& c : text) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return text;
}

/// 17 significant digits (round trip); NaN and infinities as nan, inf, -inf, which pandas,
/// numpy and Python's float() read.
std::string number_text(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

std::string value_text(const ParameterValue& value) {
  if (const auto* i = std::get_if<std::int64_t>(&value)) return std::to_string(*i);
  if (const auto* d = std::get_if<double>(&value)) return number_text(*d);
  return one_line(std::get<std::string>(value));
}

/// OUT.csv for the first table, OUT.<table name with '/' as '.'>.csv for the others.
std::vector<std::filesystem::path> table_files(const std::filesystem::path& path,
                                               const ResultSet& results) {
  std::vector<std::filesystem::path> files;
  std::set<std::filesystem::path> seen;
  for (const ResultTable& table : results.tables) {
    if (table.name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                     "0123456789_-./") != std::string::npos) {
      throw std::invalid_argument(path.string() + ": result table name '" + table.name +
                                  "' must use only letters, digits and _ - . / in a CSV result "
                                  "(it names a file)");
    }
    if (table.columns.empty()) {
      throw std::invalid_argument(path.string() + ": result table '" + table.name +
                                  "' has no columns, which a CSV file cannot hold");
    }
    std::string part = table.name;
    for (char& c : part) {
      if (c == '/') c = '.';
    }
    std::filesystem::path file = path;
    if (!files.empty()) file.replace_extension("." + part + ".csv");
    if (!seen.insert(file).second) {
      throw std::invalid_argument(path.string() + ": result table '" + table.name +
                                  "' would be written to " + file.string() +
                                  " as another table is");
    }
    files.push_back(file);
  }
  return files;
}

void write_table(std::ostream& out, const ResultTable& table) {
  for (const auto& [key, value] : table.attributes) {
    out << "# table " << table.name << " attribute " << key << " = " << value_text(value) << '\n';
  }
  for (const ResultColumn& column : table.columns) {
    out << "# table " << table.name << " column " << column.name << " unit=" << column.unit << " : "
        << one_line(column.meaning) << '\n';
  }
  for (std::size_t c = 0; c < table.columns.size(); ++c) {
    out << (c == 0 ? "" : ",") << table.columns[c].name;
  }
  out << '\n';
  const std::size_t rows = table.columns.empty() ? 0 : table.columns.front().values.size();
  for (std::size_t k = 0; k < rows; ++k) {
    for (std::size_t c = 0; c < table.columns.size(); ++c) {
      out << (c == 0 ? "" : ",") << number_text(table.columns[c].values[k]);
    }
    out << '\n';
  }
}

void write_file(const std::filesystem::path& temporary, const std::filesystem::path& shown,
                const std::string& header, const ResultTable& table) {
  std::ofstream out(temporary);
  if (!out) {
    throw FormatError(shown.string(), "/", "expected a writable location, found none");
  }
  out << header;
  write_table(out, table);
  out.close();
  if (!out) throw FormatError(shown.string(), "/", "expected to write the file, found an error");
}

/// The other table files a CSV result at `path` names ("# file F table T" lines with F an
/// OUT.<part>.csv beside `path`).
std::set<std::filesystem::path> named_table_files(const std::filesystem::path& path) {
  const std::string prefix = path.stem().string() + ".";
  std::set<std::filesystem::path> files;
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line) || line.rfind("# gran_result ", 0) != 0) return files;
  while (std::getline(in, line) && line.rfind("# ", 0) == 0) {
    if (line.rfind("# file ", 0) != 0) continue;
    const std::string name = line.substr(7, line.find(' ', 7) - 7);
    if (name.rfind(prefix, 0) == 0 && name.size() > prefix.size() + 4 && name.ends_with(".csv") &&
        name.find('/') == std::string::npos) {
      files.insert(path.parent_path() / name);
    }
  }
  return files;
}

}  // namespace

void write_csv_results(const std::filesystem::path& path, const ResultSet& results,
                       const std::string& creator) {
  if (results.tables.empty()) {
    throw std::invalid_argument(path.string() + ": a CSV result needs at least one table");
  }
  const std::vector<std::filesystem::path> files = table_files(path, results);
  const std::string identity = "# gran_result kind=" + one_line(results.kind) +
                               " schema_version=" + schema_version() + " creator=" + creator + '\n';
  std::string main_header = identity;
  for (const auto& [key, value] : results.provenance) {
    main_header += "# provenance " + key + " = " + value_text(value) + '\n';
  }
  for (std::size_t t = 0; t < files.size(); ++t) {
    main_header +=
        "# file " + files[t].filename().string() + " table " + results.tables[t].name + '\n';
  }
  const std::set<std::filesystem::path> earlier = named_table_files(path);

  std::vector<std::filesystem::path> temporaries;
  const auto remove_temporaries = [&temporaries] {
    std::error_code ignored;
    for (const auto& temporary : temporaries) std::filesystem::remove(temporary, ignored);
  };
  try {
    for (std::size_t t = 0; t < files.size(); ++t) {
      temporaries.push_back(files[t]);
      temporaries.back() += ".tmp-" + std::to_string(::getpid());
      const std::string header =
          t == 0 ? main_header : identity + "# main " + path.filename().string() + '\n';
      write_file(temporaries.back(), files[t], header, results.tables[t]);
    }
    // The main file last: once it is in place, every file it names is complete.
    for (std::size_t t = files.size(); t-- > 0;) {
      std::error_code ec;
      std::filesystem::rename(temporaries[t], files[t], ec);
      if (ec) {
        throw FormatError(files[t].string(), "/",
                          "expected to rename the finished file into place, found " + ec.message());
      }
    }
  } catch (...) {
    remove_temporaries();
    throw;
  }
  // Tables an earlier result under this name had and this one has not.
  for (const auto& file : earlier) {
    if (std::find(files.begin(), files.end(), file) == files.end()) {
      std::error_code ignored;
      std::filesystem::remove(file, ignored);
    }
  }
}

}  // namespace gran::formats::detail
