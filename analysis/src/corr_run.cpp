// gran-analyze corr driver: files, frame selection, error bars, output. No physics here beyond
// forming ratios; the sums come from VelocityCorrelation.

#include "gran/analysis/corr_run.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <ostream>
#include <stdexcept>

#include "gran/analysis/frame_range.hpp"
#include "gran/analysis/output_path.hpp"
#include "gran/analysis/provenance.hpp"
#include "gran/formats/error.hpp"
#include "gran/formats/result_writer.hpp"
#include "gran/formats/trajectory_reader.hpp"
#include "number_text.hpp"

namespace gran::analysis {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

formats::ResultColumn column(std::string name, std::string unit, std::string meaning,
                             std::vector<double> values) {
  return {std::move(name), std::move(unit), std::move(meaning), std::move(values)};
}

formats::ResultTable analyse_file(const CorrConfig& config, const std::filesystem::path& path,
                                  std::size_t index, std::ostream& summary) {
  const formats::TrajectoryReader reader(path);
  const formats::TrajectoryInfo& info = reader.info();
  const std::string file = path.string();
  if (info.frame_count == 0) {
    throw formats::FormatError(file, info.particles_group + "/position",
                               "expected at least one frame, found 0");
  }
  if (!info.has_velocity) {
    throw formats::FormatError(file, info.particles_group + "/velocity",
                               "expected velocities (corr correlates them), found none");
  }
  std::vector<std::size_t> frames;
  try {
    frames = FrameRange::parse(config.frames).indices(info.frame_count);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(file + ": " + e.what());
  }
  const double half_box = 0.5 * std::min(info.first_box.x(), info.first_box.y());
  const double r_max = config.r_max.value_or(half_box);
  if (r_max > half_box * (1.0 + 1e-12)) {
    throw std::invalid_argument("--rmax: expected at most half the box of " + file + ", " +
                                detail::number_text(half_box) + " sigma, found " +
                                detail::number_text(r_max));
  }

  VelocityCorrelationParams params;
  params.dr = config.dr;
  params.r_max = r_max;
  params.method = config.method;
  params.lab_frame = config.lab_frame;
  VelocityCorrelation corr(params);
  for (std::size_t f : frames) {
    const formats::Frame frame = reader.read_frame(f);
    try {
      corr.accumulate(frame);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(file + ": frame " + std::to_string(f) + ": " + e.what());
    }
  }

  const CorrelationResult res = corr.result(config.blocks);
  const std::size_t bins = corr.bins();
  const std::size_t nframes = res.frames;
  const std::size_t blocks = res.blocks;

  formats::ResultTable table;
  table.name = "run" + std::to_string(index) + "/correlation";
  const std::string v =
      config.lab_frame ? "lab-frame velocity" : "velocity relative to the frame mean";
  const std::string err = "standard error from " + std::to_string(blocks) +
                          " block(s) of consecutive frames (NaN below 2 blocks)";
  table.columns = {
      column("r", "sigma", "bin centre", res.r),
      column("r_lower", "sigma", "bin lower edge (inclusive)", res.r_lower),
      column("r_upper", "sigma", "bin upper edge (exclusive)", res.r_upper),
      column("pairs", "1",
             "mean number of pairs per frame in the bin (fft bins: pairs placed by grid offset)",
             res.pairs),
      column("par", "v0^2", "<v1par v2par>: sum over pairs of (v1.k)(v2.k) / pairs, " + v, res.par),
      column("par_error", "v0^2", "error of par: " + err, res.par_error),
      column("perp", "v0^2", "<v1perp v2perp>: sum over pairs of (v1.p)(v2.p) / pairs, " + v,
             res.perp),
      column("perp_error", "v0^2", "error of perp: " + err, res.perp_error),
      column("par_over_T", "1", "par with each frame's products divided by that frame's T",
             res.par_over_t),
      column("par_over_T_error", "1", "error of par_over_T: " + err, res.par_over_t_error),
      column("perp_over_T", "1", "perp with each frame's products divided by that frame's T",
             res.perp_over_t),
      column("perp_over_T_error", "1", "error of perp_over_T: " + err, res.perp_over_t_error),
  };
  table.attributes = {
      {"source_file", file},
      {"particles", static_cast<std::int64_t>(info.particle_count)},
      {"box_x", info.first_box.x()},
      {"box_y", info.first_box.y()},
      {"frames_used", static_cast<std::int64_t>(nframes)},
      {"frame_selection", FrameRange::parse(config.frames).to_string()},
      {"first_frame", static_cast<std::int64_t>(frames.front())},
      {"last_frame", static_cast<std::int64_t>(frames.back())},
      {"first_time", reader.times()[frames.front()]},
      {"last_time", reader.times()[frames.back()]},
      {"dr", config.dr},
      {"r_max", r_max},
      {"method", corr.method_used()},
      {"method_requested", to_string(config.method)},
      {"grid_spacing", corr.grid_spacing_used()},
      {"exact_below", params.exact_below},
      {"exact_up_to", params.exact_up_to},
      {"lab_frame", static_cast<std::int64_t>(config.lab_frame ? 1 : 0)},
      {"blocks", static_cast<std::int64_t>(blocks)},
      {"temperature", res.temperature},
      {"temperature_error", res.temperature_error},
  };

  // Short summary: the first occupied bin and the bin nearest r = L/4.
  std::size_t first = 0;
  while (first < bins && !(res.pairs[first] > 0.0)) ++first;
  const auto quarter = std::min(bins - 1, static_cast<std::size_t>(0.5 * r_max / config.dr));
  char line[512];
  std::snprintf(line, sizeof line,
                "%s: N = %zu, L = %.4g, %zu frame(s), method %s, T = %.4g; par/T = %.4g, "
                "perp/T = %.4g at r = %.3g; par/T = %.3g, perp/T = %.3g at r = %.3g\n",
                file.c_str(), info.particle_count, info.first_box.x(), nframes,
                corr.method_used().c_str(), res.temperature,
                first < bins ? res.par_over_t[first] : nan,
                first < bins ? res.perp_over_t[first] : nan, first < bins ? res.r[first] : nan,
                res.par_over_t[quarter], res.perp_over_t[quarter], res.r[quarter]);
  summary << line;
  return table;
}

}  // namespace

void run_corr(const CorrConfig& config, std::ostream& summary) {
  if (config.inputs.empty()) throw std::invalid_argument("corr: expected at least one FILE");
  if (config.blocks < 1) throw std::invalid_argument("--blocks: expected at least 1, found 0");
  FrameRange::parse(config.frames);  // a malformed --frames fails before any file is read
  check_output_path(config.output);
  write_per_input_results(
      "corr", config.command_line, config.inputs, config.output, "correlation",
      [&](const std::filesystem::path& path, std::size_t k) {
        return analyse_file(config, path, k, summary);
      },
      summary);
}

}  // namespace gran::analysis
