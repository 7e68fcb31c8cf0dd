// gran-analyze collisions on the shared trajectory pass: per file, the collision log in time
// blocks through CollisionDistribution, with T over the same window from the observables.

#include "gran/analysis/collisions_run.hpp"

#include <algorithm>
#include <cstdio>
#include <ostream>
#include <stdexcept>
#include <string>

#include "gran/analysis/block_average.hpp"
#include "gran/analysis/collision_distribution.hpp"
#include "gran/analysis/trajectory_pass.hpp"
#include "gran/formats/error.hpp"
#include "gran/formats/observables.hpp"
#include "gran/formats/parameter_keys.hpp"

namespace gran::analysis {
namespace {

class CollisionsAnalysis final : public FileAnalysis {
 public:
  explicit CollisionsAnalysis(const CollisionsConfig& config) : config_(config) {
    if (config.blocks < 1) throw std::invalid_argument("--blocks: expected at least 1, found 0");
    CollisionDistribution({1.0, config.bin_width, config.x_max});  // options fail before any file
  }

  std::vector<formats::ResultTable> analyze(const TrajectoryInput& input,
                                            std::ostream& summary) const override {
    return {analyze_collisions_file(config_, input, summary)};
  }

 private:
  const CollisionsConfig& config_;
};

}  // namespace

formats::ResultTable analyze_collisions_file(const CollisionsConfig& config,
                                             const TrajectoryInput& input, std::ostream& summary) {
  const formats::TrajectoryReader& reader = input.reader();
  const formats::TrajectoryInfo& info = input.info();
  const std::string& file = input.file();
  if (!reader.has_collision_log()) {
    throw formats::FormatError(
        file, "/events/collisions",
        "expected a collision log, found none; record one by running gran-sim with "
        "--collision-log all (or K for every K-th collision, or auto for about 1e6 records)");
  }
  const std::size_t n = info.collision_count;
  if (n == 0) {
    throw formats::FormatError(file, "/events/collisions",
                               "expected at least one logged collision, found 0");
  }
  input.require_frames(2, "T is averaged over frame intervals");
  const double t_first = reader.read_collisions(0, 1).front().time;
  const double t_last = reader.read_collisions(n - 1, n).front().time;
  const FrameWindow window = frame_window(reader.times(), t_first, t_last);

  // T over the window, time-weighted: integral of the thermal energy / (N * duration).
  const std::vector<double> integral =
      reader.observable(std::string(formats::observables::interval_thermal_energy_integral.name));
  const std::vector<double> duration =
      reader.observable(std::string(formats::observables::interval_duration.name));
  const auto np = static_cast<double>(info.particle_count);
  std::vector<double> num;
  std::vector<double> den;
  for (std::size_t k = window.first; k <= window.last; ++k) {
    num.push_back(integral[k] / np);
    den.push_back(duration[k]);
  }
  double sum_num = 0.0;
  double sum_den = 0.0;
  for (std::size_t k = 0; k < num.size(); ++k) {
    sum_num += num[k];
    sum_den += den[k];
  }
  if (!(sum_den > 0.0) || !(sum_num > 0.0)) {
    throw formats::FormatError(
        file,
        "/observables/" + std::string(formats::observables::interval_thermal_energy_integral.name),
        "expected a positive thermal energy over the collision window, found " +
            std::to_string(sum_num) + " over a duration " + std::to_string(sum_den));
  }
  const double temperature = sum_num / sum_den;
  const std::size_t t_blocks = std::min(config.blocks, num.size());
  const double temperature_error = block_ratio(num, den, t_blocks).error;

  CollisionDistribution dist({temperature, config.bin_width, config.x_max});
  const std::size_t blocks = std::min(config.blocks, n);
  for (std::size_t b = 0; b < blocks; ++b) {
    const std::size_t begin = b * n / blocks;
    const std::size_t end = (b + 1) * n / blocks;
    const auto records = reader.read_collisions(begin, end);
    try {
      dist.accumulate(records);
    } catch (const std::invalid_argument& e) {
      throw formats::FormatError(file, "/events/collisions", e.what());
    }
  }
  const auto vc = dist.relative_speed();
  const auto u = dist.approach_speed();
  const MeanError vc2 = dist.mean_square_relative_speed();
  const MeanError u2 = dist.mean_square_approach_speed();
  const MeanError vc1 = dist.mean_relative_speed();

  const std::size_t bins = dist.bins();
  std::vector<double> x(bins), x_lo(bins), x_hi(bins);
  for (std::size_t b = 0; b < bins; ++b) {
    x_lo[b] = dist.bin_lower(b);
    x_hi[b] = dist.bin_upper(b);
    x[b] = 0.5 * (x_lo[b] + x_hi[b]);
  }
  const std::string err = "standard error from " + std::to_string(blocks) +
                          " time blocks of consecutive logged collisions (NaN below 2)";
  formats::ResultTable table;
  table.name = input.table_name("collisions");
  table.columns = {
      {"x", "1", "bin centre in v / sqrt(T)", x},
      {"x_lower", "1", "bin lower edge (inclusive), v / sqrt(T)", x_lo},
      {"x_upper", "1", "bin upper edge (exclusive), v / sqrt(T)", x_hi},
      {"p_vc", "1", "probability density of v_c / sqrt(T), v_c = |v1 - v2| at collision",
       vc.density},
      {"p_vc_error", "1", "error of p_vc: " + err, vc.error},
      {"p_vc_elastic", "1",
       "elastic molecular chaos x^2 exp(-x^2/4) / (2 sqrt(pi)), averaged over the bin", vc.elastic},
      {"p_u", "1", "probability density of u / sqrt(T), u = (v1 - v2).k at collision", u.density},
      {"p_u_error", "1", "error of p_u: " + err, u.error},
      {"p_u_elastic", "1", "elastic molecular chaos (x/2) exp(-x^2/4), averaged over the bin",
       u.elastic},
  };
  table.attributes = input.source_attributes();
  table.attributes.merge(formats::Parameters{
      {"collisions_used", static_cast<std::int64_t>(n)},
      {"first_time", t_first},
      {"last_time", t_last},
      {"temperature", temperature},
      {"temperature_error", temperature_error},
      {"temperature_first_frame", static_cast<std::int64_t>(window.first)},
      {"temperature_last_frame", static_cast<std::int64_t>(window.last)},
      {"vc2_over_T", vc2.mean},
      {"vc2_over_T_error", vc2.error},
      {"u2_over_T", u2.mean},
      {"u2_over_T_error", u2.error},
      {"vc_over_sqrtT", vc1.mean},
      {"vc_over_sqrtT_error", vc1.error},
      {"hellinger_vc", vc.hellinger},
      {"hellinger_u", u.hellinger},
      {"overflow_vc", vc.overflow_fraction},
      {"overflow_u", u.overflow_fraction},
      {"bin_width", config.bin_width},
      {"x_max", config.x_max},
      {"blocks", static_cast<std::int64_t>(blocks)},
  });
  if (const auto every =
          reader.parameter(std::string(formats::parameter_keys::collision_log_every))) {
    table.attributes["collision_log_every"] = *every;
  }
  char line[512];
  std::snprintf(line, sizeof line,
                "%s: N = %zu, L = %.4g, %zu logged collisions, T = %.4g; <v_c^2>/T = %.4f +- "
                "%.4f (elastic 6), <u^2>/T = %.4f +- %.4f (elastic 4), Hellinger distance "
                "v_c %.4f, u %.4f\n",
                file.c_str(), info.particle_count, info.first_box.x(), n, temperature, vc2.mean,
                vc2.error, u2.mean, u2.error, vc.hellinger, u.hellinger);
  summary << line;
  return table;
}

FrameWindow frame_window(const std::vector<double>& times, double t_first, double t_last) {
  if (times.size() < 2) {
    throw std::invalid_argument("collisions: expected at least two frames, found " +
                                std::to_string(times.size()));
  }
  // Interval k is (t[k-1], t[k]]: the first one that ends at or after t_first, the first one
  // that ends at or after t_last (both clipped to the intervals the file has).
  auto ending_at_or_after = [&](double t) {
    const auto it = std::lower_bound(times.begin() + 1, times.end(), t);
    return std::min(times.size() - 1, static_cast<std::size_t>(it - times.begin()));
  };
  FrameWindow w;
  w.first = ending_at_or_after(t_first);
  w.last = std::max(w.first, ending_at_or_after(t_last));
  return w;
}

void run_collisions(const CollisionsConfig& config, std::ostream& summary) {
  const CollisionsAnalysis analysis(config);
  run_pass(analysis, {"collisions", config.inputs, config.output, config.command_line}, summary);
}

}  // namespace gran::analysis
