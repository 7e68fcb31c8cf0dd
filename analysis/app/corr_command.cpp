// gran-analyze corr: velocity correlation functions <v1par v2par>(r), <v1perp v2perp>(r).

#include <iostream>

#include "command.hpp"
#include "gran/analysis/corr_run.hpp"
#include "gran/analysis/trajectory_pass.hpp"

namespace gran::analysis::app {

void add_corr_command(CLI::App& app) {
  auto config = std::make_shared<CorrConfig>();
  auto method = std::make_shared<std::string>("auto");
  auto r_max = std::make_shared<double>(0.0);
  CLI::App* sub = app.add_subcommand(
      "corr",
      "Velocity correlation functions <v1par v2par>(r) and <v1perp v2perp>(r) (paper eqs. 2-3,\n"
      "Fig. 1) over all pairs, binned in r, averaged over the selected frames, with block-average\n"
      "error bars; also divided by T. One result table per FILE (run0, run1, ...).");
  add_inputs_and_output(*sub, config->inputs, config->output,
                        "trajectory files (H5MD), one result table each");
  sub->add_option("--dr", config->dr, "bin width [sigma]")->capture_default_str();
  sub->add_option("--rmax", *r_max,
                  "outer edge of the last bin [sigma]; default (and maximum) half the box, L/2");
  sub->add_option("--frames", config->frames,
                  "frames to use, Python slice start:stop:step (negative counts from the end)")
      ->capture_default_str();
  sub->add_option(
         "--method", *method,
         "exact: all pairs via cell lists; fft: grid correlations (FFTW), grid spacing\n"
         "min(dr/2, 0.25 sigma); auto: exact if rmax <= 10 sigma, else exact below 6 sigma\n"
         "and fft beyond")
      ->check(CLI::IsMember({"auto", "exact", "fft"}))
      ->capture_default_str();
  sub->add_flag("--lab-frame", config->lab_frame,
                "correlate lab-frame velocities (default: relative to each frame's mean velocity)");
  sub->add_option("--blocks", config->blocks,
                  "blocks of consecutive frames for the error bars (at most one per frame)")
      ->capture_default_str();
  add_progress_options(*sub, config->progress);
  add_pass_options(*sub, config->pass, true);
  sub->add_flag("--ensemble", config->ensemble, ensemble_help());
  sub->callback([config, method, r_max, sub]() {
    config->method = parse_correlation_method(*method);
    if (sub->count("--rmax") > 0) config->r_max = *r_max;
    record_command(*sub, *config);
    run_corr(*config, std::cout);
  });
}

}  // namespace gran::analysis::app
