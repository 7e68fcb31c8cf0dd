// gran-analyze structure: longitudinal and transverse velocity structure factors S_par(k),
// S_perp(k).

#include <iostream>

#include "command.hpp"
#include "gran/analysis/structure_run.hpp"
#include "gran/analysis/trajectory_pass.hpp"

namespace gran::analysis::app {

void add_structure_command(CLI::App& app) {
  auto config = std::make_shared<StructureConfig>();
  auto method = std::make_shared<std::string>("auto");
  auto dk = std::make_shared<double>(0.0);
  CLI::App* sub = app.add_subcommand(
      "structure",
      "Velocity structure factors S_a(k) = (1/N) <|sum_j v_j^a exp(i k.r_j)|^2>, a = par (the\n"
      "component along k) or perp (across k), over the wave vectors k = 2 pi (nx/Lx, ny/Ly) of\n"
      "the box, binned in |k|, averaged over the selected frames, with block-average error bars;\n"
      "also divided by T. Elastic disks give S = T at every k. One result table per FILE\n"
      "(run0, run1, ...).");
  add_inputs_and_output(*sub, config->inputs, config->output,
                        "trajectory files (H5MD) with velocities, one result table each");
  sub->add_option("--dk", *dk, "bin width [1/sigma]; default 2 pi / min(Lx, Ly) per file");
  // No captured default: the provenance would carry 2 pi rounded to six digits.
  sub->add_option("--kmax", config->k_max,
                  "exclusive upper edge of the last bin [1/sigma]; default 2 pi");
  sub->add_option("--frames", config->frames,
                  "frames to use, Python slice start:stop:step (negative counts from the end)")
      ->capture_default_str();
  sub->add_option("--method", *method,
                  "direct: the sums over particles for every wave vector (exact); gridded:\n"
                  "momentum spread onto a grid with a deconvolved window, FFTW (1e-3 relative);\n"
                  "auto: direct while N x wave vectors <= 4e7, else gridded")
      ->check(CLI::IsMember({"auto", "direct", "gridded"}))
      ->capture_default_str();
  sub->add_flag("--lab-frame", config->lab_frame,
                "lab-frame velocities (default: relative to each frame's mean velocity)");
  sub->add_option("--blocks", config->blocks,
                  "blocks of consecutive frames for the error bars (at most one per frame)")
      ->capture_default_str();
  add_progress_options(*sub, config->progress);
  add_pass_options(*sub, config->pass, true);
  sub->add_flag("--ensemble", config->ensemble, ensemble_help());
  sub->callback([config, method, dk, sub]() {
    config->method = parse_structure_factor_method(*method);
    if (sub->count("--dk") > 0) config->dk = *dk;
    record_command(*sub, *config);
    run_structure(*config, std::cout);
  });
}

}  // namespace gran::analysis::app
