// gran-analyze pressure: options -> PressureConfig -> run_pressure
// (analysis/src/pressure_run.cpp).

#include <iostream>
#include <memory>
#include <string>

#include "command.hpp"
#include "gran/analysis/pressure_run.hpp"
#include "gran/analysis/trajectory_pass.hpp"

namespace gran::analysis::app {

void add_pressure_command(CLI::App& app) {
  auto options = std::make_shared<PressureConfig>();
  auto skip = std::make_shared<double>(0.0);
  auto l0_value = std::make_shared<double>(0.0);
  auto blocks = std::make_shared<std::string>("10");
  auto frames = std::make_shared<std::string>();
  auto* sub = app.add_subcommand(
      "pressure",
      "Virial pressure P, temperature T, Z = P/(nT), e_eff, G = (Z-1)/(1+e_eff) (paper eq. 4),\n"
      "collision frequency omega and G_omega from the per-interval observables of each FILE\n"
      "(one run per file, e.g. one per box size), with block-averaged error bars; optionally a\n"
      "weighted fit G = a + b log2(L/L0) over the runs (paper Fig. 2). Units: sigma, v0, m.");
  sub->add_option("FILE", options->inputs, "trajectory files (H5MD) written by gran-sim")
      ->required()
      ->check(formats::existing_input_file());
  auto* skip_option =
      sub->add_option(
             "--skip", *skip,
             "time to discard as transient: time (sigma/v0) counted from each file's first "
             "frame; default: automatic detection (first of 0, 1/20, ..., 10/20 of the "
             "run after which block means of T show no drift), reported in the output")
          ->check(CLI::NonNegativeNumber);
  auto* frames_option =
      sub->add_option(
             "--frames", *frames,
             "frames to use instead of the window after the transient: Python slice "
             "start:stop:step of frame indices (negative counts from the end), as in the other "
             "commands; the window runs from the first selected frame to the last, each sample "
             "is the time between two consecutive selected frames (step frame intervals), and "
             "no transient is detected or skipped (excludes --skip)")
          ->excludes(skip_option);
  sub->add_option("--blocks", *blocks,
                  "blocks per run (per seed with --ensemble) for the block-averaged error bars, "
                  "2 to 1000, or auto; each error is checked for convergence with the block "
                  "length, and a warning names those too small for the run's correlation time "
                  "(errors_converged, run<i>/blocking). auto: the most blocks whose errors all "
                  "pass that check (the optimal blocking level of Lee et al. 2011)")
      ->check(CLI::IsMember({"auto"}) | CLI::Range(2, 1000))
      ->type_name("B|auto")
      ->capture_default_str();
  add_progress_options(*sub, options->progress);
  sub->add_flag(
      "--ensemble", options->ensemble,
      ensemble_help() +
          "\n(each seed's own transient is discarded, or its --frames taken; --fit then uses "
          "the ensemble errors)");
  auto* fit = sub->add_flag("--fit", options->fit,
                            "fit G = a + b log2(L/L0) over the runs, weighted by 1/G_error^2");
  sub->add_option("--fit-range", options->fit_ranges,
                  "runs used by a fit (repeat for several fits; default all): all | LMIN:LMAX "
                  "(box edge in sigma, inclusive, either side may be empty, e.g. 100:) | "
                  "largest=K | smallest=K. The paper: --fit-range all --fit-range largest=3")
      ->allow_extra_args(false)  // one SPEC per --fit-range; the files stay positional
      ->type_name("SPEC")
      ->needs(fit);
  auto* l0 =
      sub->add_option("--l0", *l0_value, "reference box edge L0 (sigma); default: the smallest L")
          ->needs(fit)
          ->check(CLI::PositiveNumber);
  sub->add_option("-o,--output", options->output, "result file, .h5 (HDF5) or .csv")->required();
  sub->callback([options, skip, skip_option, frames, frames_option, l0_value, l0, blocks, sub] {
    options->blocks = *blocks == "auto" ? PressureEstimator::automatic_blocks
                                        : static_cast<std::size_t>(std::stoul(*blocks));
    options->skip = skip_option->count() > 0 ? std::optional<double>(*skip) : std::nullopt;
    options->frames =
        frames_option->count() > 0 ? std::optional<std::string>(*frames) : std::nullopt;
    options->l0 = l0->count() > 0 ? std::optional<double>(*l0_value) : std::nullopt;
    options->command_line = formats::effective_command_line(*sub);
    run_pressure(*options, std::cout);
  });
}

}  // namespace gran::analysis::app
