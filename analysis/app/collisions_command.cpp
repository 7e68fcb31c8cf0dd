// gran-analyze collisions: collision-velocity distributions from the collision log.

#include <iostream>

#include "command.hpp"
#include "gran/analysis/collisions_run.hpp"
#include "gran/analysis/trajectory_pass.hpp"

namespace gran::analysis::app {

void add_collisions_command(CLI::App& app) {
  auto config = std::make_shared<CollisionsConfig>();
  CLI::App* sub = app.add_subcommand(
      "collisions",
      "Distributions of the collision velocity v_c = |v1 - v2| and the normal approach speed u\n"
      "from the collision log (/events/collisions), scaled by sqrt(T) with T the time-weighted\n"
      "temperature of the same window (paper Fig. 3), with the elastic molecular-chaos curves,\n"
      "<v_c^2>/T (elastic 6), <u^2>/T (elastic 4) and the Hellinger distance from the elastic\n"
      "curve. One result table per FILE (run0, run1, ...).");
  add_inputs_and_output(*sub, config->inputs, config->output,
                        "trajectory files with a collision log");
  sub->add_option("--bin-width", config->bin_width, "histogram bin width in v / sqrt(T)")
      ->capture_default_str();
  sub->add_option("--xmax", config->x_max, "upper edge of the last bin in v / sqrt(T)")
      ->capture_default_str();
  sub->add_option("--blocks", config->blocks,
                  "time blocks of consecutive collisions for the error bars")
      ->capture_default_str();
  add_progress_options(*sub, config->progress);
  add_pass_options(*sub, config->pass, false);
  sub->add_flag("--ensemble", config->ensemble,
                ensemble_help() + "\n(T over every seed's window scales every seed's log)");
  sub->callback([config, sub]() {
    record_command(*sub, *config);
    run_collisions(*config, std::cout);
  });
}

}  // namespace gran::analysis::app
