// gran-analyze snapshot: a picture of one frame (paper Fig. 6).

#include <iostream>
#include <memory>

#include "command.hpp"
#include "gran/analysis/snapshot_run.hpp"

namespace gran::analysis::app {

void add_snapshot_command(CLI::App& app) {
  auto config = std::make_shared<SnapshotConfig>();
  auto input = std::make_shared<std::string>();
  auto output = std::make_shared<std::string>();
  CLI::App* sub = app.add_subcommand(
      "snapshot",
      "Draw one frame: disks to scale in the periodic box, black for v_x > 0 and white for "
      "v_x <= 0 (velocities relative to the frame mean), or a colour map with a colour bar; "
      "below the box the time stamp, a scale bar and the colour legend.");
  sub->add_option("FILE", *input, "trajectory file")
      ->required()
      ->check(formats::existing_input_file());
  sub->add_option("--frame", config->frame, "frame index K; negative counts from the end")
      ->capture_default_str();
  add_drawing_options(*sub, config->color, config->width);
  sub->add_option("-o,--output", *output,
                  "image file, .png, .svg or .pdf (vector: one pixel is one point)")
      ->required();
  sub->callback([config, input, output] {
    config->input = *input;
    config->output = *output;
    run_snapshot(*config, std::cout);
  });
}

}  // namespace gran::analysis::app
