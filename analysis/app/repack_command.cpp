// gran-analyze repack FILE -o OUT [-- H5REPACK_OPTIONS]: h5repack that keeps the view virtual.

#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "command.hpp"
#include "gran/formats/repack.hpp"

namespace gran::analysis::app {

namespace {
std::string megabytes(std::uintmax_t bytes) {
  std::ostringstream text;
  text << std::fixed << std::setprecision(2) << static_cast<double>(bytes) / 1e6 << " MB";
  return text.str();
}
}  // namespace

void add_repack_command(CLI::App& app) {
  auto request = std::make_shared<formats::RepackRequest>();
  CLI::App* sub = app.add_subcommand(
      "repack",
      "Compress, decompress or rechunk a gran trajectory with h5repack's options, given after\n"
      "`--` (e.g. `-- -f SHUF -f GZIP=9`, `-- -f NONE`, `-- -l PATH:CHUNK=1x4096x2`, `-- -L`).\n"
      "Unlike h5repack alone, the MDAnalysis view (/particles/trajectory) stays virtual, so it\n"
      "grows with a later `gran-sim --resume`, and recipes that crash h5repack on files with\n"
      "virtual datasets work. The output is validated before it appears under its name.");
  sub->add_option("FILE", request->input, "gran trajectory (H5MD)")
      ->required()
      ->check(formats::existing_input_file());
  sub->add_option("-o,--output", request->output, "the repacked trajectory (a new file)")
      ->required();
  sub->add_flag("--overwrite", request->overwrite, "replace an existing output file");
  add_progress_options(*sub, request->progress);
  sub->add_option("H5REPACK_OPTIONS", request->h5repack_options,
                  "after `--`: h5repack's options (h5repack --help), without file names; "
                  "none copies the file as it is");
  sub->callback([request] {
    const formats::RepackSummary summary = formats::repack_trajectory(*request);
    std::cout << request->output.string() << ": " << summary.frames << " frames, "
              << megabytes(summary.output_bytes) << " (input " << megabytes(summary.input_bytes)
              << ")\n";
    for (const std::string& series : summary.unextendible_series) {
      std::cout << request->output.string() << ": note: " << series
                << " is not extendible (contiguous or fixed size); gran-sim --resume cannot "
                   "append to it\n";
    }
  });
}

}  // namespace gran::analysis::app
