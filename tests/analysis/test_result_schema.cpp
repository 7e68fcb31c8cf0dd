// data-schema/results/{corr,collisions,structure,currents}.tsv against the files gran-analyze
// writes: every required path in the TSV exists in a real result, and every dataset and attribute
// of a result table is listed in the TSV (so the documented layout cannot drift from the code).

#include <gtest/gtest.h>
#include <hdf5.h>

#include <fstream>
#include <set>
#include <sstream>

#include "analysis_files.hpp"
#include "collision_samples.hpp"
#include "corr_test_support.hpp"
#include "gran/analysis/collisions_run.hpp"
#include "gran/analysis/corr_run.hpp"
#include "gran/analysis/currents_run.hpp"
#include "gran/analysis/structure_run.hpp"

namespace gran::analysis {
namespace {

struct SchemaRow {
  std::string path, type, required;
};

std::vector<SchemaRow> read_tsv(const std::string& kind) {
  std::ifstream in(std::string(GRAN_SOURCE_DIR) + "/data-schema/results/" + kind + ".tsv");
  EXPECT_TRUE(in.good()) << kind << ".tsv";
  std::vector<SchemaRow> rows;
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string field;
    while (std::getline(ss, field, '\t')) f.push_back(field);
    EXPECT_EQ(f.size(), 7u) << line;
    if (header) {
      EXPECT_EQ(line, "path\ttype\tdtype\tshape\tunit\trequired\tmeaning");
      header = false;
      continue;
    }
    if (f.size() == 7) rows.push_back({f[0], f[1], f[5]});
  }
  return rows;
}

std::string replace_run(std::string path) {
  const auto at = path.find("{run}");
  if (at != std::string::npos) path.replace(at, 5, "run0");
  return path;
}

bool object_exists(hid_t file, const std::string& path) {
  std::string prefix;
  std::stringstream ss(path.substr(1));
  std::string part;
  while (std::getline(ss, part, '/')) {
    prefix += "/" + part;
    if (H5Lexists(file, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
  }
  return true;
}

herr_t collect_link(hid_t, const char* name, const H5L_info_t*, void* out) {
  static_cast<std::vector<std::string>*>(out)->push_back(name);
  return 0;
}

herr_t collect_attribute(hid_t, const char* name, const H5A_info_t*, void* out) {
  static_cast<std::vector<std::string>*>(out)->push_back(name);
  return 0;
}

void check(const std::filesystem::path& result, const std::string& kind, const std::string& table) {
  const auto rows = read_tsv(kind);
  ASSERT_GT(rows.size(), 10u);
  const hid_t file = H5Fopen(result.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  std::set<std::string> listed;
  for (const auto& row : rows) {
    const std::string path = replace_run(row.path);
    listed.insert(path);
    bool exists = false;
    if (row.type == "attribute") {
      const auto at = path.find('@');
      const std::string object = path.substr(0, at);
      exists =
          object_exists(file, object) &&
          H5Aexists_by_name(file, object.c_str(), path.substr(at + 1).c_str(), H5P_DEFAULT) > 0;
    } else {
      exists = object_exists(file, path);
    }
    if (row.required == "yes") {
      EXPECT_TRUE(exists) << kind << ".tsv: " << row.path;
    }
  }
  // The other way: every column and attribute of the table is documented.
  const std::string group = "/run0/" + table;
  std::vector<std::string> names;
  hsize_t index = 0;
  H5Literate_by_name(file, group.c_str(), H5_INDEX_NAME, H5_ITER_INC, &index, collect_link, &names,
                     H5P_DEFAULT);
  for (const auto& name : names) {
    EXPECT_TRUE(listed.count(group + "/" + name)) << group << "/" << name << " not in TSV";
    std::vector<std::string> attrs;
    hsize_t a = 0;
    const hid_t dataset = H5Oopen(file, (group + "/" + name).c_str(), H5P_DEFAULT);
    H5Aiterate2(dataset, H5_INDEX_NAME, H5_ITER_INC, &a, collect_attribute, &attrs);
    H5Oclose(dataset);
    for (const auto& attr : attrs) {
      EXPECT_TRUE(listed.count(group + "/" + name + "@" + attr)) << name << "@" << attr;
    }
  }
  std::vector<std::string> attrs;
  hsize_t a = 0;
  const hid_t g = H5Oopen(file, group.c_str(), H5P_DEFAULT);
  H5Aiterate2(g, H5_INDEX_NAME, H5_ITER_INC, &a, collect_attribute, &attrs);
  H5Oclose(g);
  EXPECT_GT(attrs.size(), 10u);
  for (const auto& attr : attrs) {
    EXPECT_TRUE(listed.count(group + "@" + attr)) << group << "@" << attr << " not in TSV";
  }
  H5Fclose(file);
}

TEST(ResultSchema, CorrCollisionsAndStructureFilesMatchTheirTsv) {
  test::TempDir dir;
  std::mt19937_64 rng(31);
  std::vector<formats::Frame> frames;
  for (int f = 0; f < 4; ++f) {
    formats::Frame frame = test::random_positions(400, 30.0, rng);
    std::normal_distribution<double> g(0.0, 1.0);
    for (auto& v : frame.velocity) v = {g(rng), g(rng)};
    frames.push_back(frame);
  }
  auto log = test::elastic_log(2000, 1.0, 3);
  for (std::size_t k = 0; k < log.size(); ++k) {
    log[k].time = 0.5 + 2.0 * static_cast<double>(k) / static_cast<double>(log.size());
    log[k].j = 1;
  }
  test::write_trajectory(dir / "run.h5", frames, 1.0, log, true);
  std::ostringstream summary;
  CorrConfig corr;
  corr.inputs = {dir / "run.h5"};
  corr.output = dir / "corr.h5";
  run_corr(corr, summary);
  check(corr.output, "corr", "correlation");
  CollisionsConfig collisions;
  collisions.inputs = {dir / "run.h5"};
  collisions.output = dir / "collisions.h5";
  run_collisions(collisions, summary);
  check(collisions.output, "collisions", "collisions");
  StructureConfig structure;
  structure.inputs = {dir / "run.h5"};
  structure.output = dir / "structure.h5";
  run_structure(structure, summary);
  check(structure.output, "structure", "structure");
}

// Both tables of a currents result (12 equally spaced frames, lags up to 3).
TEST(ResultSchema, CurrentsFileMatchesItsTsv) {
  test::TempDir dir;
  std::mt19937_64 rng(37);
  std::vector<formats::Frame> frames;
  for (int f = 0; f < 12; ++f) {
    formats::Frame frame = test::random_positions(200, 20.0, rng);
    std::normal_distribution<double> g(0.0, 1.0);
    for (auto& v : frame.velocity) v = {g(rng), g(rng)};
    frames.push_back(frame);
  }
  test::write_trajectory(dir / "run.h5", frames);
  std::ostringstream summary;
  CurrentsConfig currents;
  currents.inputs = {dir / "run.h5"};
  currents.output = dir / "currents.h5";
  currents.max_lag = 3.0;
  run_currents(currents, summary);
  check(currents.output, "currents", "currents");
  check(currents.output, "currents", "viscosity");
}

}  // namespace
}  // namespace gran::analysis
