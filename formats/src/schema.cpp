#include "schema.hpp"

#include <array>
#include <stdexcept>

namespace gran::formats::detail {

namespace {
std::vector<std::string> split(std::string_view line, char separator) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = line.find(separator, start);
    fields.emplace_back(line.substr(start, end == std::string_view::npos ? end : end - start));
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  return fields;
}

bool one_of(const std::string& value, std::initializer_list<std::string_view> allowed) {
  for (const std::string_view a : allowed) {
    if (value == a) return true;
  }
  return false;
}
}  // namespace

std::vector<SchemaRow> parse_schema(std::string_view tsv, const std::string& source) {
  static constexpr std::string_view header = "path\ttype\tdtype\tshape\tunit\trequired\tmeaning";
  std::vector<SchemaRow> rows;
  bool seen_header = false;
  std::size_t number = 0;
  for (std::string line : split(tsv, '\n')) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line.front() == '#') continue;
    const auto bad = [&](const std::string& what) {
      throw std::runtime_error(source + ":" + std::to_string(number) + ": " + what);
    };
    if (!seen_header) {
      if (line != header) bad("expected the header row '" + std::string(header) + "'");
      seen_header = true;
      continue;
    }
    const std::vector<std::string> f = split(line, '\t');
    if (f.size() != 7) bad("expected 7 tab-separated fields, found " + std::to_string(f.size()));
    SchemaRow row{f[0], f[1], f[2], f[3], f[4], f[5] == "yes", f[6]};
    if (!one_of(row.type, {"group", "dataset", "attribute"})) bad("bad type '" + row.type + "'");
    if (!one_of(row.dtype,
                {"float64", "float32", "int64", "int32", "uint64", "string", "any", "-"})) {
      bad("bad dtype '" + row.dtype + "'");
    }
    if (!one_of(f[5], {"yes", "no"})) bad("required must be yes or no, found '" + f[5] + "'");
    if ((row.type == "attribute") != (row.path.find('@') != std::string::npos)) {
      bad("attribute rows (and only they) have '@' in the path");
    }
    rows.push_back(std::move(row));
  }
  if (!seen_header) throw std::runtime_error(source + ": expected a header row, found none");
  return rows;
}

const std::vector<SchemaRow>& trajectory_schema() {
  static const std::vector<SchemaRow> rows =
      parse_schema(trajectory_schema_tsv(), "data-schema/trajectory.tsv");
  return rows;
}

}  // namespace gran::formats::detail
