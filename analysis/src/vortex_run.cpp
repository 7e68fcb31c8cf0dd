#include "gran/analysis/vortex_run.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <limits>
#include <ostream>
#include <span>
#include <stdexcept>

#include "gran/analysis/flow_field.hpp"
#include "gran/analysis/frame_interval.hpp"
#include "gran/analysis/memory_budget.hpp"
#include "gran/analysis/trajectory_pass.hpp"
#include "gran/analysis/vortex_structure.hpp"
#include "gran/formats/error.hpp"
#include "gran/formats/observables.hpp"
#include "number_text.hpp"

namespace gran::analysis {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr std::size_t default_frames = 100;  ///< origin frames spread over a file without --frames

/// The frame interval, sigma/v0; lags need equally spaced frames (checked to 1e-6).
double frame_interval(const formats::TrajectoryReader& reader, bool need_lags) {
  if (need_lags) return equal_frame_interval(reader, "--lag");
  const std::vector<double>& t = reader.times();
  if (t.size() < 2) return nan;
  return (t.back() - t.front()) / static_cast<double>(t.size() - 1);
}

/// What the mean time between collisions of one particle comes from: C collisions in
/// intervals of total length D, N particles (NaN sums when a file lacks the simulator's
/// observables).
struct CollisionCount {
  double collisions = 0.0;
  double duration = 0.0;
  double particles = 0.0;

  /// 1 / omega with omega = 2 C / (N D), sigma/v0; NaN when unknown.
  [[nodiscard]] double mean_collision_time() const {
    if (!(collisions > 0.0) || !(duration > 0.0) || !(particles > 0.0)) return nan;
    return particles * duration / (2.0 * collisions);
  }
};

/// The collisions and duration of the whole file.
CollisionCount collision_count(const formats::TrajectoryReader& reader) {
  namespace obs = formats::observables;
  const std::string collisions{obs::interval_collisions.name};
  const std::string duration{obs::interval_duration.name};
  CollisionCount count{nan, nan, static_cast<double>(reader.info().particle_count)};
  if (!reader.has_observable(collisions) || !reader.has_observable(duration)) return count;
  count.collisions = 0.0;
  count.duration = 0.0;
  for (double value : reader.observable(collisions)) count.collisions += value;
  for (double value : reader.observable(duration)) count.duration += value;
  return count;
}

std::vector<LagPlan> plan_lags(const VortexConfig& config, double interval,
                               const std::string& file) {
  std::vector<double> lags = config.lags.empty() ? std::vector<double>{0.0} : config.lags;
  std::vector<LagPlan> plans;
  for (double tau : lags) {
    if (!(tau >= 0.0) || !std::isfinite(tau)) {
      throw std::invalid_argument("--lag: expected lags >= 0 in sigma/v0, found " +
                                  detail::number_text(tau));
    }
    LagPlan plan{tau, 0, 0.0};
    if (tau > 0.0) {
      if (!std::isfinite(interval)) {
        throw std::invalid_argument(file + ": --lag " + detail::number_text(tau) +
                                    ": the file has a single frame");
      }
      plan.frames = static_cast<std::size_t>(std::llround(tau / interval));
      plan.time = static_cast<double>(plan.frames) * interval;
    }
    plans.push_back(plan);
  }
  return plans;
}

formats::ResultTable field_table(const std::string& name, const formats::Parameters& common,
                                 const FlowFieldResult& r, const VortexStructure& v) {
  formats::ResultTable table;
  table.name = name;
  table.attributes = common;
  const FlowGrid& grid = r.grid;
  std::vector<double> x(grid.bins());
  std::vector<double> y(grid.bins());
  for (int iy = 0; iy < grid.side(); ++iy) {
    for (int ix = 0; ix < grid.side(); ++ix) {
      x[static_cast<std::size_t>(iy * grid.side() + ix)] = grid.centre(ix);
      y[static_cast<std::size_t>(iy * grid.side() + ix)] = grid.centre(iy);
    }
  }
  table.columns = {
      {"x", "sigma", "bin centre along the centre particle's velocity", x},
      {"y", "sigma", "bin centre, perpendicular (left of the motion is +y)", y},
      {"count", "1", "neighbours binned, over all centres and origin frames", r.count},
      {"pair_distribution", "1", "g(x, y): count / (centres B^2 (N-1)/A)", r.pair_distribution},
      {"u_x", "v0", "eq. 6 field: sum of rotated neighbour velocities / centres, x", r.u_x},
      {"u_y", "v0", "eq. 6 field, y", r.u_y},
      {"u_x_error", "v0", "block-average standard error of u_x", r.u_x_error},
      {"u_y_error", "v0", "block-average standard error of u_y", r.u_y_error},
      {"mean_x", "v0", "conditional mean velocity of a neighbour in the bin, x (NaN: empty)",
       r.mean_x},
      {"mean_y", "v0", "conditional mean velocity of a neighbour in the bin, y", r.mean_y},
      {"mean_x_error", "v0", "block-average standard error of mean_x", r.mean_x_error},
      {"mean_y_error", "v0", "block-average standard error of mean_y", r.mean_y_error},
      {"vorticity", "v0/sigma", "d u_y/dx - d u_x/dy of the eq. 6 field", v.vorticity},
      {"stream_function", "v0 sigma", "psi with u = (dpsi/dy, -dpsi/dx), psi = 0 outside",
       v.stream_function},
  };
  return table;
}

struct SummaryRow {
  LagPlan lag;
  double lag_collision_times = nan;
  FlowFieldResult result;
  VortexStructure vortices;
};

formats::ResultTable summary_table(const std::string& name, const formats::Parameters& common,
                                   const std::vector<SummaryRow>& rows) {
  formats::ResultTable table;
  table.name = name;
  table.attributes = common;
  const auto series = [&rows](auto get) {
    std::vector<double> values;
    for (const SummaryRow& row : rows) values.push_back(get(row));
    return values;
  };
  const auto centre_x = [](const VortexCentre& c) { return c.found ? c.x : nan; };
  const auto centre_y = [](const VortexCentre& c) { return c.found ? c.y : nan; };
  table.columns = {
      {"lag_requested", "sigma/v0", "lag asked for with --lag",
       series([](const SummaryRow& r) { return r.lag.requested; })},
      {"lag_frames", "1", "lag in whole frame intervals (the requested lag, rounded)",
       series([](const SummaryRow& r) { return static_cast<double>(r.lag.frames); })},
      {"lag_time", "sigma/v0", "lag used: lag_frames * frame interval",
       series([](const SummaryRow& r) { return r.lag.time; })},
      {"lag_collision_times", "1", "lag_time / mean collision time (NaN: unknown)",
       series([](const SummaryRow& r) { return r.lag_collision_times; })},
      {"origins", "1", "origin frames averaged",
       series([](const SummaryRow& r) { return static_cast<double>(r.result.frames); })},
      {"origin_speed", "v0",
       "origin value: mean own rotated velocity at t', x (= <|v_i|> at lag 0)",
       series([](const SummaryRow& r) { return r.result.origin.mean; })},
      {"origin_speed_error", "v0", "block-average standard error of origin_speed",
       series([](const SummaryRow& r) { return r.result.origin.error; })},
      {"origin_perpendicular", "v0", "mean own rotated velocity at t', y (0 by symmetry)",
       series([](const SummaryRow& r) { return r.result.origin_perpendicular.mean; })},
      {"longest", "v0", "longest off-origin vector |u| of the eq. 6 field",
       series([](const SummaryRow& r) { return r.result.longest; })},
      {"longest_error", "v0", "standard error of longest",
       series([](const SummaryRow& r) { return r.result.longest_error; })},
      {"longest_x", "sigma", "bin centre of the longest vector, x", series([](const SummaryRow& r) {
         return r.result.grid.centre(static_cast<int>(r.result.longest_index) %
                                     r.result.grid.side());
       })},
      {"longest_y", "sigma", "bin centre of the longest vector, y", series([](const SummaryRow& r) {
         return r.result.grid.centre(static_cast<int>(r.result.longest_index) /
                                     r.result.grid.side());
       })},
      {"ratio", "1", "longest / origin_speed (paper: 0.2, 0.27, 0.008, 0.008)",
       series([](const SummaryRow& r) { return r.result.ratio; })},
      {"ratio_error", "1", "standard error of ratio",
       series([](const SummaryRow& r) { return r.result.ratio_error; })},
      {"upper_vortex_x", "sigma", "centre of the vortex at y > 0 (stream-function extremum)",
       series([&](const SummaryRow& r) { return centre_x(r.vortices.upper); })},
      {"upper_vortex_y", "sigma", "same, y",
       series([&](const SummaryRow& r) { return centre_y(r.vortices.upper); })},
      {"upper_vortex_stream_function", "v0 sigma", "psi there (> 0: counter-clockwise)",
       series([](const SummaryRow& r) { return r.vortices.upper.stream_function; })},
      {"upper_vortex_vorticity", "v0/sigma", "vorticity in that bin",
       series([](const SummaryRow& r) { return r.vortices.upper.vorticity; })},
      {"lower_vortex_x", "sigma", "centre of the vortex at y < 0",
       series([&](const SummaryRow& r) { return centre_x(r.vortices.lower); })},
      {"lower_vortex_y", "sigma", "same, y",
       series([&](const SummaryRow& r) { return centre_y(r.vortices.lower); })},
      {"lower_vortex_stream_function", "v0 sigma", "psi there (< 0: clockwise)",
       series([](const SummaryRow& r) { return r.vortices.lower.stream_function; })},
      {"lower_vortex_vorticity", "v0/sigma", "vorticity in that bin",
       series([](const SummaryRow& r) { return r.vortices.lower.vorticity; })},
  };
  return table;
}

void print_summary(std::ostream& out, const std::string& file, std::size_t seeds,
                   std::size_t particles, const Eigen::Vector2d& box,
                   const std::vector<SummaryRow>& rows) {
  out << "gran-analyze vortex: " << file << ": N = " << particles << ", L = " << box.x();
  if (box.y() != box.x()) out << " x " << box.y();
  out << " sigma";
  if (seeds > 1) out << ", " << seeds << " seeds";
  out << '\n';
  for (const SummaryRow& row : rows) {
    const FlowFieldResult& r = row.result;
    out << std::setprecision(4) << "  lag " << row.lag.time << " sigma/v0 (" << row.lag.frames
        << " frames";
    if (std::isfinite(row.lag_collision_times)) {
      out << ", " << row.lag_collision_times << " collision times";
    }
    out << "), " << r.frames << " origin frames: origin speed " << r.origin.mean << " +- "
        << r.origin.error << " v0, longest off-origin vector " << r.longest << " +- "
        << r.longest_error << " v0 at ("
        << r.grid.centre(static_cast<int>(r.longest_index) % r.grid.side()) << ", "
        << r.grid.centre(static_cast<int>(r.longest_index) / r.grid.side()) << "), ratio "
        << r.ratio << " +- " << r.ratio_error << '\n';
    const auto centre = [&out](const char* side, const VortexCentre& c) {
      out << side;
      if (c.found) {
        out << "(" << c.x << ", " << c.y << ") psi " << c.stream_function;
      } else {
        out << "none";
      }
    };
    centre("    vortex centres: upper ", row.vortices.upper);
    centre(", lower ", row.vortices.lower);
    out << '\n';
  }
}

class VortexAnalysis final : public FileAnalysis {
 public:
  explicit VortexAnalysis(const VortexConfig& config)
      : config_(config),
        frames_(config.frames ? FrameSelection(*config.frames)
                              : FrameSelection::spread(default_frames)),
        options_{config.extent, config.bin, !config.lab_frame, config.threads} {
    if (config.error_blocks < 1) throw std::invalid_argument("vortex: error blocks must be >= 1");
    if (config.threads < 1 || config.threads > 256) {
      throw std::invalid_argument("--threads: expected 1 to 256, found " +
                                  std::to_string(config.threads));
    }
    FlowField check(options_);  // validates --extent and --bin
    for (double tau : config.lags) {
      if (!(tau >= 0.0) || !std::isfinite(tau)) {
        throw std::invalid_argument("--lag: expected lags >= 0 in sigma/v0, found " +
                                    detail::number_text(tau));
      }
    }
  }

  std::vector<formats::ResultTable> analyze(const TrajectoryInput& input,
                                            std::ostream& summary) const override {
    return tables({&input, 1}, false, summary);
  }

  std::vector<formats::ResultTable> analyze_ensemble(const std::vector<TrajectoryInput>& inputs,
                                                     std::ostream& summary) const override {
    return tables(inputs, true, summary);
  }

 private:
  /// One file's fields, one per lag, over its selected origin frames.
  struct Fields {
    double interval = nan;  ///< frame interval, sigma/v0
    CollisionCount count;
    std::vector<LagPlan> lags;
    std::vector<FlowField> fields;
  };
  [[nodiscard]] Fields fields_of(const TrajectoryInput& input) const;
  /// The tables of the seeds `inputs` of one state (one file without --ensemble): each lag's
  /// field over every seed's origins, errors from the blocks within each seed.
  [[nodiscard]] std::vector<formats::ResultTable> tables(std::span<const TrajectoryInput> inputs,
                                                         bool ensemble,
                                                         std::ostream& summary) const;

  const VortexConfig& config_;
  FrameSelection frames_;
  FlowFieldConfig options_;
};

VortexAnalysis::Fields VortexAnalysis::fields_of(const TrajectoryInput& input) const {
  const formats::TrajectoryReader& reader = input.reader();
  input.require_velocities();
  input.require_frames(1);
  const bool need_lags =
      std::any_of(config_.lags.begin(), config_.lags.end(), [](double tau) { return tau > 0.0; });
  Fields f;
  f.interval = frame_interval(reader, need_lags);
  f.count = collision_count(reader);
  f.lags = plan_lags(config_, f.interval, input.file());
  const std::vector<std::size_t> origins = frames_.indices(input);
  f.fields.assign(f.lags.size(), FlowField(options_));
  // Every origin frame keeps its sums per lag (3 doubles a bin) for the block errors, each
  // worker thread its own, and each lag's result its fields, vorticity, stream function and
  // table columns (about 32 doubles a bin): a grid too fine for memory is refused first.
  const auto bins = static_cast<double>(f.fields.front().grid().bins());
  const auto lags = static_cast<double>(f.lags.size());
  const auto threads = static_cast<double>(std::max<std::size_t>(1, options_.threads));
  require_memory(
      8.0 * bins * (3.0 * (static_cast<double>(origins.size()) * lags + threads) + 32.0 * lags),
      "--extent / --bin",
      input.file() + ": a grid of " + detail::number_text(bins) + " bins for " +
          std::to_string(origins.size()) + " origin frame(s) x " + std::to_string(f.lags.size()) +
          " lag(s)",
      "use a coarser --bin, a smaller --extent or fewer --frames");
  try {
    f.fields.front().check_box(input.info().first_box);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(input.file() + ": " + e.what());
  }
  for_each_frame(input, origins, [&](std::size_t origin, FrameCache& cache) {
    for (std::size_t k = 0; k < f.lags.size(); ++k) {
      const std::size_t later = origin + f.lags[k].frames;
      if (later < reader.frame_count()) f.fields[k].accumulate(cache.get(origin), cache.get(later));
    }
  });
  for (std::size_t k = 0; k < f.lags.size(); ++k) {
    if (f.fields[k].frame_sums().empty()) {
      throw std::invalid_argument(
          input.file() + ": --lag " + detail::number_text(f.lags[k].requested) +
          ": no selected origin frame has a frame " + std::to_string(f.lags[k].frames) +
          " frames later (the file has " + std::to_string(reader.frame_count()) + " frames)");
    }
  }
  return f;
}

std::vector<formats::ResultTable> VortexAnalysis::tables(std::span<const TrajectoryInput> inputs,
                                                         bool ensemble,
                                                         std::ostream& summary) const {
  const VortexConfig& config = config_;
  const TrajectoryInput& input = inputs.front();
  const formats::TrajectoryInfo& info = input.info();
  Fields all = fields_of(input);
  for (std::size_t s = 1; s < inputs.size(); ++s) {
    const Fields seed = fields_of(inputs[s]);
    for (std::size_t k = 0; k < all.lags.size(); ++k) {
      if (seed.lags[k].frames != all.lags[k].frames) {
        throw std::invalid_argument(inputs[s].file() + ": --lag " +
                                    detail::number_text(all.lags[k].requested) + " is " +
                                    std::to_string(seed.lags[k].frames) + " frames, " +
                                    std::to_string(all.lags[k].frames) + " in " + input.file());
      }
      all.fields[k].append(seed.fields[k]);
    }
    all.count.collisions += seed.count.collisions;
    all.count.duration += seed.count.duration;
  }
  const std::vector<LagPlan>& lags = all.lags;
  const std::vector<FlowField>& fields = all.fields;
  const double interval = all.interval;
  const double collision_time = all.count.mean_collision_time();

  formats::Parameters common = ensemble ? seeds_attributes(inputs) : input.source_attributes();
  common.merge(formats::Parameters{
      {"frame_selection", config.frames ? *config.frames : frames_.text(input)},
      {"frame_interval", interval},
      {"mean_collision_time", collision_time},
      {"extent", config.extent},
      {"bin", config.bin},
      {"grid_side", static_cast<std::int64_t>(fields.front().grid().side())},
      {"grid_half_width", fields.front().grid().half_width()},
      {"lab_frame", static_cast<std::int64_t>(config.lab_frame ? 1 : 0)},
      {"blocks", static_cast<std::int64_t>(config.error_blocks)},
  });

  std::vector<formats::ResultTable> tables;
  std::vector<SummaryRow> rows;
  for (std::size_t k = 0; k < lags.size(); ++k) {
    SummaryRow row;
    row.lag = lags[k];
    row.lag_collision_times = lags[k].time / collision_time;
    row.result = fields[k].result(config.error_blocks);
    row.vortices = vortex_structure(row.result.grid, row.result.u_x, row.result.u_y);
    formats::Parameters attributes = common;
    attributes["lag_requested"] = row.lag.requested;
    attributes["lag_time"] = row.lag.time;
    attributes["lag_frames"] = static_cast<std::int64_t>(row.lag.frames);
    attributes["lag_collision_times"] = row.lag_collision_times;
    attributes["frames_used"] = static_cast<std::int64_t>(row.result.frames);
    attributes["centres"] = row.result.centres;
    attributes["skipped"] = row.result.skipped;
    attributes["origin_speed"] = row.result.origin.mean;
    attributes["origin_speed_error"] = row.result.origin.error;
    attributes["ratio"] = row.result.ratio;
    attributes["ratio_error"] = row.result.ratio_error;
    tables.push_back(field_table(input.table_name("lag" + std::to_string(k)), attributes,
                                 row.result, row.vortices));
    rows.push_back(std::move(row));
  }
  tables.push_back(summary_table(input.table_name("summary"), common, rows));
  print_summary(summary, input.file(), inputs.size(), info.particle_count, info.first_box, rows);
  return tables;
}

}  // namespace

LagPlan plan_lag(const formats::TrajectoryReader& reader, double tau) {
  VortexConfig config;
  config.lags = {tau};
  const double interval = frame_interval(reader, tau > 0.0);
  return plan_lags(config, interval, reader.info().path.string()).front();
}

formats::ResultSet compute_vortex(const VortexConfig& config, std::ostream& summary) {
  const VortexAnalysis analysis(config);
  return analyze_files(analysis, pass_of("vortex", config), summary);
}

void run_vortex(const VortexConfig& config, std::ostream& summary) {
  const VortexAnalysis analysis(config);
  run_pass(analysis, pass_of("vortex", config), summary);
}

}  // namespace gran::analysis
