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
      "v_x < 0 (velocities relative to the frame mean), or a colour map with a colour bar.");
  sub->add_option("FILE", *input, "trajectory file")
      ->required()
      ->check(formats::existing_input_file());
  sub->add_option("--frame", config->frame, "frame index K; negative counts from the end")
      ->capture_default_str();
  sub->add_option("--color", config->color, "sign-vx, vx, vy or speed")->capture_default_str();
  sub->add_option("--width", config->width, "box width in pixels (points for SVG/PDF)")
      ->capture_default_str();
  sub->add_option("-o,--output", *output, "image file, .png, .svg or .pdf")->required();
  sub->callback([config, input, output] {
    config->input = *input;
    config->output = *output;
    run_snapshot(*config, std::cout);
  });
}

}  // namespace gran::analysis::app
