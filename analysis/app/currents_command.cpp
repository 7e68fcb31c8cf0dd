// gran-analyze currents: transverse and longitudinal current correlations C_perp(k, t),
// C_par(k, t) and the shear viscosity from the decay of C_perp.

#include <iostream>

#include "command.hpp"
#include "gran/analysis/currents_run.hpp"
#include "gran/analysis/trajectory_pass.hpp"

namespace gran::analysis::app {

void add_currents_command(CLI::App& app) {
  auto config = std::make_shared<CurrentsConfig>();
  auto k_max = std::make_shared<double>(0.0);
  auto max_lag = std::make_shared<double>(0.0);
  auto fit_until = std::make_shared<double>(0.0);
  CLI::App* sub = app.add_subcommand(
      "currents",
      "Current correlations C_a(k, t) = <Re j_a(k, t0 + t) conj(j_a(k, t0))> / N of the momentum\n"
      "density j(k) = sum_i v_i exp(i k.r_i) (v_i relative to the frame's mean velocity unless\n"
      "--lab-frame), a = perp (j across k) or par (along k), for the smallest wave vectors\n"
      "k = 2 pi (nx/Lx, ny/Ly) of the box, averaged over time origins and\n"
      "over the wave vectors of each shell of equal |k|, with block-average error bars; and per\n"
      "shell the fit C_perp(k, t) / C_perp(k, 0) = exp(-nu k^2 t), giving the kinematic shear\n"
      "viscosity nu(k) [sigma v0] and eta = rho nu [m v0 / sigma], rho = m N / (Lx Ly). Frames\n"
      "must be equally spaced in time. Two result tables per FILE: run<k>/currents (per shell\n"
      "and lag) and run<k>/viscosity (per shell).");
  add_inputs_and_output(*sub, config->inputs, config->output,
                        "trajectory files (H5MD) with velocities, one pair of tables each");
  CLI::Option* count =
      sub->add_option("--wave-vectors", config->wave_vectors,
                      "the shells of this many smallest wave vectors (k and -k counted once),\n"
                      "the last shell completed; 1 to 5000")
          ->capture_default_str();
  sub->add_option("--kmax", *k_max,
                  "instead of --wave-vectors: every wave vector with |k| <= KMAX [1/sigma]")
      ->excludes(count);
  sub->add_option("--max-lag", *max_lag,
                  "largest lag [sigma/v0], rounded to whole frame intervals; default a quarter\n"
                  "of the selected frames' span");
  sub->add_option("--fit-until", *fit_until,
                  "fit the lags with t <= TIME [sigma/v0]; default: the lags before the\n"
                  "normalised C_perp first falls below e^-2 or below twice its error");
  sub->add_option("--frames", config->frames,
                  "frames to use, Python slice start:stop:step (negative counts from the end)")
      ->capture_default_str();
  sub->add_flag(
      "--lab-frame", config->lab_frame,
      "lab-frame velocities and phases (default: velocities relative to each frame's mean "
      "and phases relative to its centre of mass, from the image counters)");
  sub->add_option("--blocks", config->blocks,
                  "blocks of consecutive time origins for the error bars")
      ->capture_default_str();
  add_progress_options(*sub, config->progress);
  add_pass_options(*sub, config->pass, true);
  sub->add_flag("--ensemble", config->ensemble, ensemble_help("--blocks blocks of time origins"));
  sub->callback([config, k_max, max_lag, fit_until, sub]() {
    if (sub->count("--kmax") > 0) config->k_max = *k_max;
    if (sub->count("--max-lag") > 0) config->max_lag = *max_lag;
    if (sub->count("--fit-until") > 0) config->fit_until = *fit_until;
    record_command(*sub, *config);
    run_currents(*config, std::cout);
  });
}

}  // namespace gran::analysis::app
