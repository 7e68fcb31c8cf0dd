// gran-analyze vortex: the co-moving flow field around a particle (paper eqs. 5-7, Figs. 4-5).

#include <iostream>
#include <memory>
#include <string>

#include "command.hpp"
#include "gran/analysis/trajectory_pass.hpp"
#include "gran/analysis/vortex_run.hpp"

namespace gran::analysis::app {

void add_vortex_command(CLI::App& app) {
  auto config = std::make_shared<VortexConfig>();
  auto inputs = std::make_shared<std::vector<std::string>>();
  auto output = std::make_shared<std::string>();
  auto frames = std::make_shared<std::string>();
  CLI::App* sub = app.add_subcommand(
      "vortex",
      "Average velocity field around a particle in its co-moving frame (velocity along +x), "
      "eq. 6 normalisation (sum / centres) and conditional means; Alder-Wainwright lags; "
      "vorticity, stream function and vortex centres. Summary on stdout: origin speed and the "
      "longest off-origin vector / origin ratio.");
  sub->add_option("FILE", *inputs, "trajectory files (one table set each)")
      ->required()
      ->check(formats::existing_input_file());
  sub->add_option("--extent", config->extent,
                  "grid half-width to the outermost bin centre, sigma (bins centred on k B, "
                  "|k| <= R / B)")
      ->capture_default_str();
  sub->add_option("--bin", config->bin, "bin side B, sigma")->capture_default_str();
  sub->add_option("--lag", config->lags,
                  "time lags TAU..., sigma/v0, each rounded to a whole number of frame "
                  "intervals (default: 0 only); rotation and origin from frame t, neighbours "
                  "from t + TAU");
  sub->add_option("--frames", *frames,
                  "origin frames start:stop:step (default: about 100 spread over the file)");
  sub->add_flag("--lab-frame", config->lab_frame,
                "keep lab-frame velocities (default: subtract each frame's mean velocity and, at a "
                "lag, the centre of mass's displacement from the separations)");
  add_progress_options(*sub, config->progress);
  add_pass_options(*sub, config->pass, true);
  sub->add_flag("--ensemble", config->ensemble,
                ensemble_help(std::to_string(config->error_blocks) + " blocks of origin frames"));
  sub->add_option("-o,--output", *output, "result file, .h5 or .csv")->required();
  sub->callback([config, inputs, output, frames, sub] {
    config->inputs.assign(inputs->begin(), inputs->end());
    config->output = *output;
    if (!frames->empty()) config->frames = *frames;
    record_command(*sub, *config);
    run_vortex(*config, std::cout);
  });
}

}  // namespace gran::analysis::app
