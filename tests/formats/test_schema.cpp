// data-schema/trajectory.tsv, formats/include/gran/formats/observables.hpp and the writer's
// output must agree: docs and code cannot drift.

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>

#include "../common/temp_dir.hpp"
#include "gran/formats/observables.hpp"
#include "gran/formats/trajectory_reader.hpp"
#include "gran/formats/trajectory_writer.hpp"
#include "gran/formats/validation.hpp"
#include "sample_trajectory.hpp"

namespace gran::formats {
namespace {

struct Row {
  std::string type, dtype, shape, unit, required, meaning;
};

/// The TSV in the source tree, parsed independently of the library's compiled-in copy.
std::map<std::string, Row> read_tsv() {
  std::ifstream in(GRAN_SCHEMA_TSV);
  EXPECT_TRUE(in) << GRAN_SCHEMA_TSV;
  std::map<std::string, Row> rows;
  std::string line;
  bool header = false;
  while (std::getline(in, line)) {
    if (line.empty() || line.front() == '#') continue;
    if (!header) {
      EXPECT_EQ(line, "path\ttype\tdtype\tshape\tunit\trequired\tmeaning");
      header = true;
      continue;
    }
    std::vector<std::string> f;
    std::stringstream fields(line);
    for (std::string field; std::getline(fields, field, '\t');) f.push_back(field);
    EXPECT_EQ(f.size(), 7U) << line;
    if (f.size() != 7) continue;
    EXPECT_TRUE(rows.emplace(f[0], Row{f[1], f[2], f[3], f[4], f[5], f[6]}).second)
        << "duplicate row " << f[0];
  }
  return rows;
}

TEST(Schema, ObservablesMatchObservablesHeader) {
  const std::map<std::string, Row> rows = read_tsv();
  std::size_t documented = 0;
  for (const auto& [path, row] : rows) {
    if (path.rfind("/observables/", 0) == 0 && path.find('{') == std::string::npos &&
        path.size() > 6 && path.substr(path.size() - 6) == "/value") {
      ++documented;
    }
  }
  EXPECT_EQ(documented, observables::all.size());
  for (const observables::Spec& spec : observables::all) {
    const auto it = rows.find("/observables/" + std::string(spec.name) + "/value");
    ASSERT_NE(it, rows.end()) << spec.name << " is not in data-schema/trajectory.tsv";
    EXPECT_EQ(it->second.unit, spec.unit) << spec.name;
    EXPECT_EQ(it->second.meaning, spec.meaning) << spec.name;
    EXPECT_EQ(it->second.dtype, "float64");
    EXPECT_EQ(it->second.shape, "[F]");
  }
}

TEST(Schema, FreshFileMatchesTsvObjectForObject) {
  // validate_trajectory reports both a documented required object that is missing and an
  // object of the file that the TSV does not document, so an empty list means they agree.
  test_support::TempDir dir;
  const auto path = dir / "full.h5md";
  TrajectoryHeader header = testing::sample_header(4);
  header.observables.clear();
  for (const observables::Spec& spec : observables::all) {
    header.observables.push_back(
        {std::string(spec.name), std::string(spec.unit), std::string(spec.meaning)});
  }
  {
    TrajectoryWriter writer = TrajectoryWriter::create(path, header);
    const std::vector<double> values(observables::all.size(), 0.5);
    const std::uint64_t state[3] = {1, 2, 3};
    for (int k = 0; k < 3; ++k) {
      const CollisionRecord c{0.1 + k, 0, 1, 0.5, 0.7, 0.9, 0.475};
      writer.append_collisions(std::span(&c, 1));
      writer.write_frame(testing::sample_frame(4, 5.0, k, 1.0 + k, 3), values, state);
    }
  }
  const std::vector<ValidationProblem> problems = validate_trajectory(path);
  for (const ValidationProblem& p : problems) ADD_FAILURE() << p.hdf5_path << ": " << p.message;
  EXPECT_EQ(TrajectoryReader(path).info().schema_version, schema_version());
  EXPECT_EQ(schema_version(), "1.6");
}

TEST(Schema, ValidatorReportsUnreadableFileAtRoot) {
  test_support::TempDir dir;
  const auto problems = validate_trajectory(dir / "absent.h5md");
  ASSERT_EQ(problems.size(), 1U);
  EXPECT_EQ(problems[0].hdf5_path, "/");
  EXPECT_EQ(problems[0].message, "expected an existing file, found nothing");
}

}  // namespace
}  // namespace gran::formats
