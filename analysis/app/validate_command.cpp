// gran-analyze validate FILE...: every problem of each file against data-schema/; exit 3 if any.

#include <iostream>
#include <string>
#include <vector>

#include "command.hpp"
#include "gran/formats/error.hpp"
#include "gran/formats/trajectory_reader.hpp"
#include "gran/formats/validation.hpp"

namespace gran::analysis::app {

void add_validate_command(CLI::App& app) {
  auto files = std::make_shared<std::vector<std::string>>();
  auto progress = std::make_shared<gran::formats::ProgressOptions>();
  CLI::App* sub = add_files_subcommand(
      app, "validate",
      "Check trajectory files against data-schema/trajectory.tsv and read every frame; list "
      "every problem as `file: /hdf5/path: expected X, found Y`. Exit 3 if any file has one.",
      *files);
  add_progress_options(*sub, *progress);
  sub->callback([files, progress] {
    std::size_t bad_files = 0;
    std::size_t total = 0;
    std::string first_bad;
    for (const std::string& file : *files) {
      const auto problems = gran::formats::validate_trajectory(file, *progress);
      if (problems.empty()) {
        const bool foreign = gran::formats::TrajectoryReader(file).info().schema_version.empty();
        std::cout << file
                  << (foreign ? ": ok (foreign H5MD without the gran module: read checks only)\n"
                              : ": ok\n");
        continue;
      }
      if (bad_files++ == 0) first_bad = file;
      total += problems.size();
      for (const auto& p : problems)
        std::cout << file << ": " << p.hdf5_path << ": " << p.message << '\n';
    }
    if (bad_files > 0) {
      throw gran::formats::FormatError(first_bad, "/",
                                       "expected files conforming to data-schema/, found " +
                                           std::to_string(total) + " problem(s) in " +
                                           std::to_string(bad_files) + " of " +
                                           std::to_string(files->size()) + " file(s)");
    }
  });
}

}  // namespace gran::analysis::app
