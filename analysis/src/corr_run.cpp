// gran-analyze corr driver: files, frame selection, error bars, output. No physics here beyond
// forming ratios; the sums come from VelocityCorrelation.

#include "gran/analysis/corr_run.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <ostream>
#include <stdexcept>

#include "gran/analysis/block_average.hpp"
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

/// Value = sum over all frames of numerator / sum of pairs; error = block_ratio's spread.
void ratio_columns(const std::vector<std::vector<double>>& numerator,
                   const std::vector<std::vector<double>>& pairs, std::size_t blocks,
                   std::vector<double>& value, std::vector<double>& error) {
  const std::size_t bins = pairs.size();
  value.assign(bins, nan);
  error.assign(bins, nan);
  for (std::size_t b = 0; b < bins; ++b) {
    double num = 0.0;
    double den = 0.0;
    for (std::size_t f = 0; f < pairs[b].size(); ++f) {
      num += numerator[b][f];
      den += pairs[b][f];
    }
    if (den > 0.0) value[b] = num / den;
    if (blocks >= 2 && den > 0.0) {
      const MeanError me = block_ratio(numerator[b], pairs[b], blocks);
      error[b] = me.error;
    }
  }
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

  const std::size_t bins = corr.bins();
  const std::size_t nframes = corr.frames();
  const std::size_t blocks = std::min(config.blocks, nframes);
  std::vector<std::vector<double>> pairs(bins, std::vector<double>(nframes));
  std::vector<std::vector<double>> par(bins, std::vector<double>(nframes));
  std::vector<std::vector<double>> perp(bins, std::vector<double>(nframes));
  std::vector<std::vector<double>> par_t(bins, std::vector<double>(nframes));
  std::vector<std::vector<double>> perp_t(bins, std::vector<double>(nframes));
  for (std::size_t f = 0; f < nframes; ++f) {
    const CorrelationSums& s = corr.per_frame()[f];
    const double t = corr.temperatures()[f];
    for (std::size_t b = 0; b < bins; ++b) {
      pairs[b][f] = s.pairs[b];
      par[b][f] = s.par[b];
      perp[b][f] = s.perp[b];
      par_t[b][f] = t > 0.0 ? s.par[b] / t : nan;
      perp_t[b][f] = t > 0.0 ? s.perp[b] / t : nan;
    }
  }
  std::vector<double> r(bins), r_lo(bins), r_hi(bins), mean_pairs(bins);
  for (std::size_t b = 0; b < bins; ++b) {
    r_lo[b] = corr.bin_lower(b);
    r_hi[b] = corr.bin_upper(b);
    r[b] = 0.5 * (r_lo[b] + r_hi[b]);
    double total = 0.0;
    for (double c : pairs[b]) total += c;
    mean_pairs[b] = total / static_cast<double>(nframes);
  }
  std::vector<double> par_v, par_e, perp_v, perp_e, par_tv, par_te, perp_tv, perp_te;
  ratio_columns(par, pairs, blocks, par_v, par_e);
  ratio_columns(perp, pairs, blocks, perp_v, perp_e);
  ratio_columns(par_t, pairs, blocks, par_tv, par_te);
  ratio_columns(perp_t, pairs, blocks, perp_tv, perp_te);
  const MeanError temperature = block_average(corr.temperatures(), blocks);
  double t_all = 0.0;
  for (double t : corr.temperatures()) t_all += t;
  t_all /= static_cast<double>(nframes);

  formats::ResultTable table;
  table.name = "run" + std::to_string(index) + "/correlation";
  const std::string v =
      config.lab_frame ? "lab-frame velocity" : "velocity relative to the frame mean";
  const std::string err = "standard error from " + std::to_string(blocks) +
                          " block(s) of consecutive frames (NaN below 2 blocks)";
  table.columns = {
      column("r", "sigma", "bin centre", r),
      column("r_lower", "sigma", "bin lower edge (inclusive)", r_lo),
      column("r_upper", "sigma", "bin upper edge (exclusive)", r_hi),
      column("pairs", "1",
             "mean number of pairs per frame in the bin (fft bins: pairs placed by grid offset)",
             mean_pairs),
      column("par", "v0^2", "<v1par v2par>: sum over pairs of (v1.k)(v2.k) / pairs, " + v, par_v),
      column("par_error", "v0^2", "error of par: " + err, par_e),
      column("perp", "v0^2", "<v1perp v2perp>: sum over pairs of (v1.p)(v2.p) / pairs, " + v,
             perp_v),
      column("perp_error", "v0^2", "error of perp: " + err, perp_e),
      column("par_over_T", "1", "par with each frame's products divided by that frame's T", par_tv),
      column("par_over_T_error", "1", "error of par_over_T: " + err, par_te),
      column("perp_over_T", "1", "perp with each frame's products divided by that frame's T",
             perp_tv),
      column("perp_over_T_error", "1", "error of perp_over_T: " + err, perp_te),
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
      {"temperature", t_all},
      {"temperature_error", temperature.error},
  };

  // Short summary: the first occupied bin and the bin nearest r = L/4.
  std::size_t first = 0;
  while (first < bins && !(mean_pairs[first] > 0.0)) ++first;
  const auto quarter = std::min(bins - 1, static_cast<std::size_t>(0.5 * r_max / config.dr));
  char line[512];
  std::snprintf(line, sizeof line,
                "%s: N = %zu, L = %.4g, %zu frame(s), method %s, T = %.4g; par/T = %.4g, "
                "perp/T = %.4g at r = %.3g; par/T = %.3g, perp/T = %.3g at r = %.3g\n",
                file.c_str(), info.particle_count, info.first_box.x(), nframes,
                corr.method_used().c_str(), t_all, first < bins ? par_tv[first] : nan,
                first < bins ? perp_tv[first] : nan, first < bins ? r[first] : nan, par_tv[quarter],
                perp_tv[quarter], r[quarter]);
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
