// gran-analyze info FILE...: a human summary of each trajectory file (print_info).

#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "command.hpp"
#include "gran/analysis/info.hpp"

namespace gran::analysis::app {

void add_info_command(CLI::App& app) {
  auto files = std::make_shared<std::vector<std::string>>();
  CLI::App* sub = add_files_subcommand(
      app, "info",
      "Print a summary of trajectory files: format, producer, N, box, packing fraction, "
      "frames and time range, forcing, restitution, logged collisions.",
      *files);
  sub->callback([files] {
    for (const std::string& file : *files) print_info(file, std::cout);
  });
}

}  // namespace gran::analysis::app
