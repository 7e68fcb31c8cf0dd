#pragma once
// Test helpers for the corr and collisions file-level tests: temporary directories, synthetic
// trajectory files written with formats::TrajectoryWriter, and a reader for the CSV results.

#include <hdf5.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "../common/temp_dir.hpp"
#include "gran/formats/observables.hpp"
#include "gran/formats/trajectory_writer.hpp"

namespace gran::analysis::test {

using gran::test_support::TempDir;

/// A header declaring every observable gran-sim writes, optionally with a collision log.
inline formats::TrajectoryHeader header(std::size_t n, double box, bool collision_log) {
  formats::TrajectoryHeader h;
  h.particle_count = n;
  for (const auto& spec : formats::observables::all) {
    h.observables.push_back(
        {std::string(spec.name), std::string(spec.unit), std::string(spec.meaning)});
  }
  h.parameters = {{"particles", static_cast<std::int64_t>(n)}, {"box", box}};
  h.creator_version = "corr test";
  h.collision_log = collision_log;
  return h;
}

/// Observable values for a frame: thermal energy integral = N T dt and duration dt (the two
/// series the collisions analysis reads), the rest zero.
inline std::vector<double> observables(std::size_t n, double temperature, double dt) {
  std::vector<double> values(formats::observables::all.size(), 0.0);
  for (std::size_t k = 0; k < values.size(); ++k) {
    const auto name = formats::observables::all[k].name;
    if (name == formats::observables::interval_duration.name) values[k] = dt;
    if (name == formats::observables::interval_thermal_energy_integral.name) {
      values[k] = static_cast<double>(n) * temperature * dt;
    }
    if (name == formats::observables::temperature.name) values[k] = temperature;
  }
  return values;
}

/// Writes `frames` to `path` (frame k at time k, interval observables at temperature T).
inline void write_trajectory(const std::filesystem::path& path,
                             const std::vector<formats::Frame>& frames, double temperature = 1.0,
                             const std::vector<formats::CollisionRecord>& log = {},
                             bool collision_log = false) {
  const std::size_t n = frames.empty() ? 1 : frames.front().size();
  const double box = frames.empty() ? 10.0 : frames.front().box.x();
  auto writer = formats::TrajectoryWriter::create(path, header(n, box, collision_log));
  if (!log.empty()) writer.append_collisions(log);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    formats::Frame f = frames[k];
    f.step = static_cast<std::int64_t>(k);
    f.time = static_cast<double>(k);
    writer.write_frame(f, observables(n, temperature, k == 0 ? 0.0 : 1.0));
  }
  if (frames.empty()) {
    // The writer keeps no file without frames; a file cut back to 0 frames is what other
    // producers (or a resume from frame 0) can leave.
    writer.write_frame({0,
                        0.0,
                        Eigen::Vector2d(box, box),
                        std::vector<Eigen::Vector2d>(n, Eigen::Vector2d(1, 1)),
                        std::vector<Eigen::Vector2d>(n, Eigen::Vector2d::Zero()),
                        {}},
                       observables(n, temperature, 0.0));
    writer.close();
    writer = formats::TrajectoryWriter::reopen(path, 0);
  }
  writer.close();
}

/// Removes an HDF5 link (e.g. the velocity element) to make a malformed file.
inline void remove_link(const std::filesystem::path& path, const std::string& link) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  H5Ldelete(file, link.c_str(), H5P_DEFAULT);
  H5Fclose(file);
}

/// One table of a CSV result: its attributes (as text) and its columns.
struct CsvTable {
  std::map<std::string, std::string> attributes;
  std::map<std::string, std::vector<double>> columns;
};

/// Reads formats::write_results' CSV layout: the main file's '# file FILE table NAME' lines
/// name each table's file; in each, '# table NAME attribute KEY = VALUE' lines, a header row
/// of column names and the rows.
inline std::map<std::string, CsvTable> read_csv(const std::filesystem::path& path) {
  std::map<std::string, CsvTable> tables;
  std::vector<std::pair<std::string, std::filesystem::path>> files;
  {
    std::ifstream in(path);
    std::string line;
    while (std::getline(in, line) && line.rfind('#', 0) == 0) {
      const auto at = line.find(" table ");
      if (line.rfind("# file ", 0) == 0 && at != std::string::npos) {
        files.emplace_back(line.substr(at + 7), path.parent_path() / line.substr(7, at - 7));
      }
    }
  }
  for (const auto& [name, file] : files) {
    CsvTable& table = tables[name];
    std::ifstream in(file);
    std::string line;
    std::vector<std::string> header;
    const std::string attribute = "# table " + name + " attribute ";
    while (std::getline(in, line)) {
      if (line.rfind(attribute, 0) == 0) {
        const std::string kv = line.substr(attribute.size());
        const auto eq = kv.find(" = ");
        table.attributes[kv.substr(0, eq)] = kv.substr(eq + 3);
      }
      if (line.empty() || line[0] == '#') continue;
      std::vector<std::string> fields;
      std::stringstream ss(line);
      std::string field;
      while (std::getline(ss, field, ',')) fields.push_back(field);
      if (header.empty()) {
        header = fields;
        continue;
      }
      for (std::size_t c = 0; c < fields.size(); ++c) {
        table.columns[header[c]].push_back(std::stod(fields[c]));
      }
    }
  }
  return tables;
}

}  // namespace gran::analysis::test
