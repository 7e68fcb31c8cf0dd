// gran-analyze movie: the selected frames drawn as snapshot draws them, encoded by ffmpeg.

#include <iostream>
#include <memory>

#include "command.hpp"
#include "gran/analysis/movie_run.hpp"

namespace gran::analysis::app {

void add_movie_command(CLI::App& app) {
  auto config = std::make_shared<MovieConfig>();
  auto input = std::make_shared<std::string>();
  auto output = std::make_shared<std::string>();
  CLI::App* sub = app.add_subcommand(
      "movie",
      "Draw the selected frames exactly as snapshot does (the same --color and --width) and "
      "encode them with ffmpeg (on PATH) into an .mp4 (H.264) or a .gif. A colour map keeps "
      "one range over the movie: the 99th percentile of |value| in the first selected frame.");
  sub->add_option("FILE", *input, "trajectory file")
      ->required()
      ->check(formats::existing_input_file());
  sub->add_option("--frames", config->frames,
                  "frames to draw, start:stop:step (Python slice; negative counts from the end)")
      ->capture_default_str();
  add_drawing_options(*sub, config->color, config->width);
  sub->add_option("--fps", config->fps,
                  "movie frames per second of playback (a .gif rounds each frame's delay to "
                  "1/100 s)")
      ->capture_default_str();
  add_progress_options(*sub, config->progress);
  sub->add_option("-o,--output", *output,
                  "movie file, .mp4 or .gif; written under a temporary name and renamed when "
                  "ffmpeg has finished")
      ->required();
  sub->callback([config, input, output] {
    config->input = *input;
    config->output = *output;
    run_movie(*config, std::cout);
  });
}

}  // namespace gran::analysis::app
