// gran-analyze collisions on the shared trajectory pass: per file, the collision log in time
// blocks through CollisionDistribution, with T over the same window from the observables.

#include "gran/analysis/collisions_run.hpp"

#include <algorithm>
#include <cstdio>
#include <functional>
#include <numeric>
#include <optional>
#include <ostream>
#include <span>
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

/// One file's collision log and the frame window over which its T is averaged.
struct CollisionWindow {
  std::size_t collisions = 0;
  double t_first = 0.0;  ///< time of the first logged collision
  double t_last = 0.0;   ///< ... of the last one
  FrameWindow frames;
  std::vector<double> energy;    ///< thermal energy integral / N of each interval in the window
  std::vector<double> duration;  ///< duration of each interval
};

CollisionWindow read_window(const TrajectoryInput& input) {
  const formats::TrajectoryReader& reader = input.reader();
  const std::string& file = input.file();
  if (!reader.has_collision_log()) {
    throw formats::FormatError(
        file, "/events/collisions",
        "expected a collision log, found none; record one by running gran-sim with "
        "--collision-log all (or K for every K-th collision, or auto for about 1e6 records)");
  }
  CollisionWindow w;
  w.collisions = input.info().collision_count;
  if (w.collisions == 0) {
    throw formats::FormatError(file, "/events/collisions",
                               "expected at least one logged collision, found 0");
  }
  input.require_frames(2, "T is averaged over frame intervals");
  w.t_first = reader.read_collisions(0, 1).front().time;
  w.t_last = reader.read_collisions(w.collisions - 1, w.collisions).front().time;
  w.frames = frame_window(reader.times(), w.t_first, w.t_last);

  // T over the window, time-weighted: integral of the thermal energy / (N * duration).
  const std::vector<double> integral =
      reader.observable(std::string(formats::observables::interval_thermal_energy_integral.name));
  const std::vector<double> duration =
      reader.observable(std::string(formats::observables::interval_duration.name));
  const auto np = static_cast<double>(input.info().particle_count);
  double sum_energy = 0.0;
  double sum_duration = 0.0;
  for (std::size_t k = w.frames.first; k <= w.frames.last; ++k) {
    w.energy.push_back(integral[k] / np);
    w.duration.push_back(duration[k]);
    sum_energy += w.energy.back();
    sum_duration += w.duration.back();
  }
  if (!(sum_duration > 0.0) || !(sum_energy > 0.0)) {
    throw formats::FormatError(
        file,
        "/observables/" + std::string(formats::observables::interval_thermal_energy_integral.name),
        "expected a positive thermal energy over the collision window, found " +
            std::to_string(sum_energy) + " over a duration " + std::to_string(sum_duration));
  }
  return w;
}

/// The log of `input` in `blocks` time blocks of consecutive collisions, on input.threads()
/// threads each binning a contiguous piece of the blocks (joined in order: the same bits for
/// any number of threads).
CollisionDistribution distribution_of(const CollisionsConfig& config, const TrajectoryInput& input,
                                      std::size_t collisions, double temperature) {
  const CollisionDistributionConfig params{temperature, config.bin_width, config.x_max};
  const std::size_t blocks = std::min(config.blocks, collisions);
  std::vector<std::optional<CollisionDistribution>> pieces(input.threads());
  const std::size_t used = for_each_piece(
      input, blocks, input.threads(), "collision", collisions,
      [&](std::size_t piece, std::size_t first, std::size_t last, FrameCache& cache,
          const std::function<void(std::size_t)>& tick) {
        CollisionDistribution dist(params);
        for (std::size_t b = first; b < last; ++b) {
          const auto records = cache.read([&](const formats::TrajectoryReader& reader) {
            return reader.read_collisions(b * collisions / blocks, (b + 1) * collisions / blocks);
          });
          try {
            dist.accumulate(records);
          } catch (const std::invalid_argument& e) {
            throw formats::FormatError(input.file(), "/events/collisions", e.what());
          }
          tick(records.size());
        }
        pieces[piece].emplace(std::move(dist));
      });
  CollisionDistribution all = std::move(*pieces.front());
  for (std::size_t p = 1; p < used; ++p) all.append(*pieces[p], Series::continued);
  return all;
}

/// The table of the seeds `inputs` of one state (one file without --ensemble): T over every
/// seed's window, the distributions of v_c / sqrt(T) and u / sqrt(T) of every seed's log, the
/// errors from the time blocks within each seed.
formats::ResultTable collisions_table(const CollisionsConfig& config,
                                      std::span<const TrajectoryInput> inputs, bool ensemble,
                                      std::ostream& summary) {
  std::vector<CollisionWindow> windows;
  for (const auto& input : inputs) windows.push_back(read_window(input));
  std::vector<double> energy;
  std::vector<double> duration;
  std::vector<std::size_t> series;
  std::size_t n = 0;
  for (const auto& w : windows) {
    energy.insert(energy.end(), w.energy.begin(), w.energy.end());
    duration.insert(duration.end(), w.duration.begin(), w.duration.end());
    series.push_back(w.energy.size());
    n += w.collisions;
  }
  const std::size_t t_blocks =
      std::min(config.blocks, *std::min_element(series.begin(), series.end()));
  const double temperature = std::accumulate(energy.begin(), energy.end(), 0.0) /
                             std::accumulate(duration.begin(), duration.end(), 0.0);
  const double temperature_error =
      block_ratio(energy, duration, blocks_within(series, t_blocks)).error;

  CollisionDistribution dist =
      distribution_of(config, inputs.front(), windows.front().collisions, temperature);
  for (std::size_t k = 1; k < inputs.size(); ++k) {
    dist.append(distribution_of(config, inputs[k], windows[k].collisions, temperature));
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
  const std::size_t blocks = std::min(config.blocks, windows.front().collisions);
  const std::string err = "standard error from " + std::to_string(blocks) +
                          " time blocks of consecutive logged collisions" +
                          (inputs.size() > 1 ? " per seed" : "") + " (NaN below 2)";
  const TrajectoryInput& first = inputs.front();
  formats::ResultTable table;
  table.name = first.table_name("collisions");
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
  table.attributes = ensemble ? seeds_attributes(inputs) : first.source_attributes();
  table.attributes.merge(formats::Parameters{
      {"collisions_used", static_cast<std::int64_t>(n)},
      {"first_time", windows.front().t_first},
      {"last_time", windows.front().t_last},
      {"temperature", temperature},
      {"temperature_error", temperature_error},
      {"temperature_first_frame", static_cast<std::int64_t>(windows.front().frames.first)},
      {"temperature_last_frame", static_cast<std::int64_t>(windows.front().frames.last)},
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
          first.reader().parameter(std::string(formats::parameter_keys::collision_log_every))) {
    table.attributes["collision_log_every"] = *every;
  }
  char line[512];
  std::snprintf(line, sizeof line,
                "%s: N = %zu, L = %.4g, %zu seed(s), %zu logged collisions, T = %.4g; <v_c^2>/T "
                "= %.4f +- %.4f (elastic 6), <u^2>/T = %.4f +- %.4f (elastic 4), Hellinger "
                "distance v_c %.4f, u %.4f\n",
                first.file().c_str(), first.info().particle_count, first.info().first_box.x(),
                inputs.size(), n, temperature, vc2.mean, vc2.error, u2.mean, u2.error, vc.hellinger,
                u.hellinger);
  summary << line;
  return table;
}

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

  std::vector<formats::ResultTable> analyze_ensemble(const std::vector<TrajectoryInput>& inputs,
                                                     std::ostream& summary) const override {
    return {collisions_table(config_, inputs, true, summary)};
  }

 private:
  const CollisionsConfig& config_;
};

}  // namespace

formats::ResultTable analyze_collisions_file(const CollisionsConfig& config,
                                             const TrajectoryInput& input, std::ostream& summary) {
  return collisions_table(config, {&input, 1}, false, summary);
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

formats::ResultSet collisions_results(const CollisionsConfig& config, std::ostream& summary) {
  return analyze_files(CollisionsAnalysis(config), pass_of("collisions", config), summary);
}

void run_collisions(const CollisionsConfig& config, std::ostream& summary) {
  run_pass(CollisionsAnalysis(config), pass_of("collisions", config), summary);
}

}  // namespace gran::analysis
