#include "gran/analysis/vortex_run.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <limits>
#include <optional>
#include <ostream>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>

#include "gran/analysis/centre_of_mass.hpp"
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

/// The flow fields of one file (or the seeds of one state), one per lag, over its origin
/// frames: a compute object (compute.hpp) whose sample is an origin frame with the frame of
/// each lag (none where the lag reaches past the file).
class LaggedFields {
 public:
  struct Sample {
    std::vector<std::optional<LaggedFrames>> lags;
  };

  LaggedFields(std::string file, double interval, CollisionCount count, std::vector<LagPlan> lags,
               const FlowFieldConfig& options)
      : file_(std::move(file)),
        interval_(interval),
        count_(count),
        lags_(std::move(lags)),
        fields_(lags_.size(), FlowField(options)) {}

  void accumulate(const Sample& sample) {
    for (std::size_t k = 0; k < lags_.size(); ++k) {
      if (sample.lags[k]) fields_[k].accumulate(*sample.lags[k]);
    }
    origins_.push_back(0.0);
    for (std::size_t k = 0; k < lags_.size(); ++k) {
      if (sample.lags[k]) origins_.back() += std::ldexp(1.0, static_cast<int>(k));
    }
    if (series_.empty()) series_.push_back(0);
    ++series_.back();
  }

  /// The seeds' lags must be the same numbers of frames; their collisions count towards the
  /// mean collision time (a later piece of the same file does not count them again).
  void append(const LaggedFields& other, Series how = Series::separate) {
    for (std::size_t k = 0; k < lags_.size(); ++k) {
      if (other.lags_[k].frames != lags_[k].frames) {
        throw std::invalid_argument(other.file_ + ": --lag " +
                                    detail::number_text(lags_[k].requested) + " is " +
                                    std::to_string(other.lags_[k].frames) + " frames, " +
                                    std::to_string(lags_[k].frames) + " in " + file_);
      }
      fields_[k].append(other.fields_[k], how);
    }
    origins_.insert(origins_.end(), other.origins_.begin(), other.origins_.end());
    join_series(series_, other.series_, how);
    if (how == Series::separate) {
      count_.collisions += other.count_.collisions;
      count_.duration += other.count_.duration;
    }
  }

  void reset() {
    for (auto& field : fields_) field.reset();
    origins_.clear();
    series_.clear();
  }

  /// Each lag's state arrays as "lag<k>.<name>", with a row for every origin frame (zero where
  /// the lag has none), and "lags_present": which lags each origin has, as bits.
  [[nodiscard]] ComputeState state() const {
    ComputeState s;
    s.series = series_;
    s.arrays.push_back({"lags_present", 1, origins_});
    for (std::size_t k = 0; k < lags_.size(); ++k) {
      const ComputeState lag = fields_[k].state();
      for (const StateArray& a : lag.arrays) {
        StateArray padded{"lag" + std::to_string(k) + "." + a.name, a.width, {}};
        std::size_t row = 0;
        for (double present : origins_) {
          const auto at = a.values.begin() + static_cast<std::ptrdiff_t>(row * a.width);
          if (has_lag(present, k)) {
            padded.values.insert(padded.values.end(), at,
                                 at + static_cast<std::ptrdiff_t>(a.width));
            ++row;
          } else {
            padded.values.insert(padded.values.end(), a.width, 0.0);
          }
        }
        s.arrays.push_back(std::move(padded));
      }
    }
    return s;
  }

  void restore(const ComputeState& state) {
    origins_ = state.array("lags_present", 1).values;
    series_ = state.series;
    for (std::size_t k = 0; k < lags_.size(); ++k) {
      const ComputeState empty = FlowField(fields_[k].options()).state();
      ComputeState lag;
      // Each series of the origins keeps those of its origins that have this lag.
      std::size_t origin = 0;
      for (std::size_t n : series_) {
        std::size_t kept = 0;
        for (std::size_t j = 0; j < n; ++j) kept += has_lag(origins_[origin + j], k) ? 1U : 0U;
        origin += n;
        if (kept > 0) lag.series.push_back(kept);
      }
      for (const StateArray& a : empty.arrays) {
        const std::string name = "lag" + std::to_string(k) + "." + a.name;
        const StateArray& padded = state.array(name, a.width);
        StateArray rows{a.name, a.width, {}};
        for (std::size_t j = 0; j < origins_.size(); ++j) {
          if (!has_lag(origins_[j], k)) continue;
          const auto at = padded.values.begin() + static_cast<std::ptrdiff_t>(j * a.width);
          rows.values.insert(rows.values.end(), at, at + static_cast<std::ptrdiff_t>(a.width));
        }
        lag.arrays.push_back(std::move(rows));
      }
      fields_[k].restore(lag);
    }
  }

  [[nodiscard]] std::size_t samples() const { return origins_.size(); }
  [[nodiscard]] const std::vector<std::size_t>& series() const { return series_; }
  [[nodiscard]] FlowFieldResult result(std::size_t blocks, std::size_t lag) const {
    return fields_[lag].result(blocks);
  }
  [[nodiscard]] FlowFieldResult result(std::size_t blocks) const { return result(blocks, 0); }

  [[nodiscard]] const std::vector<LagPlan>& lags() const { return lags_; }
  [[nodiscard]] const std::vector<FlowField>& fields() const { return fields_; }
  [[nodiscard]] double interval() const { return interval_; }
  [[nodiscard]] const CollisionCount& count() const { return count_; }

 private:
  static bool has_lag(double present, std::size_t k) {
    return (static_cast<std::uint64_t>(present) >> k) & 1U;
  }

  std::string file_;
  double interval_;
  CollisionCount count_;
  std::vector<LagPlan> lags_;
  std::vector<FlowField> fields_;
  std::vector<double> origins_;  ///< per origin frame: its lags, as bits
  std::vector<std::size_t> series_;
};

class VortexAnalysis final : public ComputeAnalysis<LaggedFields> {
 public:
  explicit VortexAnalysis(const VortexConfig& config)
      : ComputeAnalysis(config.frames ? *config.frames : std::string(":")),
        config_(config),
        options_{config.extent, config.bin, !config.lab_frame, 1} {
    if (!config.frames) frames_ = FrameSelection::spread(default_frames);
    if (config.error_blocks < 1) throw std::invalid_argument("vortex: error blocks must be >= 1");
    if (config.lags.size() > 52) {
      throw std::invalid_argument("--lag: expected at most 52 lags, found " +
                                  std::to_string(config.lags.size()));
    }
    FlowField check(options_);  // validates --extent and --bin
    for (double tau : config.lags) {
      if (!(tau >= 0.0) || !std::isfinite(tau)) {
        throw std::invalid_argument("--lag: expected lags >= 0 in sigma/v0, found " +
                                    detail::number_text(tau));
      }
    }
  }

 protected:
  void require(const TrajectoryInput& input) const override;
  LaggedFields start(const TrajectoryInput& input, std::size_t inner_threads) const override;
  void add(LaggedFields& fields, const TrajectoryInput& input, std::size_t origin,
           FrameCache& cache) const override {
    LaggedFields::Sample sample;
    const formats::Frame& at = cache.get(origin);
    std::optional<Eigen::Vector2d> centre;  // of `at`, once a lag needs it
    for (const LagPlan& lag : fields.lags()) {
      const std::size_t later = origin + lag.frames;
      if (later >= input.info().frame_count) {
        sample.lags.emplace_back();
        continue;
      }
      const formats::Frame& then = cache.get(later);
      LaggedFrames frames{at, then};
      if (lag.frames > 0 && options_.subtract_mean_velocity) {
        const std::string instead = "take a lab-frame lagged field (--lab-frame)";
        if (!centre) centre = file_centre_of_mass(at, "vortex --lag", instead);
        frames.displacement = file_centre_of_mass(then, "vortex --lag", instead) - *centre;
      }
      sample.lags.push_back(frames);
    }
    fields.accumulate(sample);
  }
  std::vector<formats::ResultTable> tables(const LaggedFields& fields, const TrajectoryInput& first,
                                           const formats::Parameters& attributes,
                                           std::ostream& summary) const override;

 private:
  bool need_lags() const {
    return std::any_of(config_.lags.begin(), config_.lags.end(),
                       [](double tau) { return tau > 0.0; });
  }

  const VortexConfig& config_;
  FlowFieldConfig options_;
};

void VortexAnalysis::require(const TrajectoryInput& input) const {
  input.require_velocities();
  input.require_frames(1);
  const std::vector<LagPlan> lags =
      plan_lags(config_, frame_interval(input.reader(), need_lags()), input.file());
  // Every origin frame keeps its sums per lag (3 doubles a bin) for the block errors, each
  // worker thread its own, and each lag's result its fields, vorticity, stream function and
  // table columns (about 32 doubles a bin): a grid too fine for memory is refused first.
  const FlowField field(options_);
  const auto bins = static_cast<double>(field.grid().bins());
  const std::size_t origins =
      input.parts().empty() ? frames_.indices(input).size() : merged_frames(input).size();
  const auto n_lags = static_cast<double>(lags.size());
  const auto threads = static_cast<double>(input.threads());
  require_memory(
      8.0 * bins * (3.0 * (static_cast<double>(origins) * n_lags + threads) + 32.0 * n_lags),
      "--extent / --bin",
      input.file() + ": a grid of " + detail::number_text(bins) + " bins for " +
          std::to_string(origins) + " origin frame(s) x " + std::to_string(lags.size()) + " lag(s)",
      "use a coarser --bin, a smaller --extent or fewer --frames");
  try {
    field.check_box(input.info().first_box);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(input.file() + ": " + e.what());
  }
}

LaggedFields VortexAnalysis::start(const TrajectoryInput& input, std::size_t inner_threads) const {
  const double interval = frame_interval(input.reader(), need_lags());
  FlowFieldConfig options = options_;
  options.threads = inner_threads;
  return LaggedFields(input.file(), interval, collision_count(input.reader()),
                      plan_lags(config_, interval, input.file()), options);
}

std::vector<formats::ResultTable> VortexAnalysis::tables(const LaggedFields& all,
                                                         const TrajectoryInput& input,
                                                         const formats::Parameters& attributes,
                                                         std::ostream& summary) const {
  const VortexConfig& config = config_;
  const formats::TrajectoryInfo& info = input.info();
  const std::vector<LagPlan>& lags = all.lags();
  const std::vector<FlowField>& fields = all.fields();
  for (std::size_t k = 0; k < lags.size(); ++k) {
    if (fields[k].frame_sums().empty()) {
      throw std::invalid_argument(
          input.file() + ": --lag " + detail::number_text(lags[k].requested) +
          ": no selected origin frame has a frame " + std::to_string(lags[k].frames) +
          " frames later (the file has " + std::to_string(info.frame_count) + " frames)");
    }
  }
  const double interval = all.interval();
  const double collision_time = all.count().mean_collision_time();
  const std::size_t seeds = all.series().size();

  formats::Parameters common;
  for (const char* key : {"source_file", "particles", "box_x", "box_y", "seeds"}) {
    if (const auto it = attributes.find(key); it != attributes.end()) common[key] = it->second;
  }
  common.merge(formats::Parameters{
      // --frames as given (a merge: the parts' frames as one selection)
      {"frame_selection", config.frames && input.parts().empty()
                              ? formats::ParameterValue(*config.frames)
                              : attributes.at("frame_selection")},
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
    formats::Parameters lag_attributes = common;
    lag_attributes["lag_requested"] = row.lag.requested;
    lag_attributes["lag_time"] = row.lag.time;
    lag_attributes["lag_frames"] = static_cast<std::int64_t>(row.lag.frames);
    lag_attributes["lag_collision_times"] = row.lag_collision_times;
    lag_attributes["frames_used"] = static_cast<std::int64_t>(row.result.frames);
    lag_attributes["centres"] = row.result.centres;
    lag_attributes["skipped"] = row.result.skipped;
    lag_attributes["origin_speed"] = row.result.origin.mean;
    lag_attributes["origin_speed_error"] = row.result.origin.error;
    lag_attributes["ratio"] = row.result.ratio;
    lag_attributes["ratio_error"] = row.result.ratio_error;
    tables.push_back(field_table(input.table_name("lag" + std::to_string(k)), lag_attributes,
                                 row.result, row.vortices));
    rows.push_back(std::move(row));
  }
  tables.push_back(summary_table(input.table_name("summary"), common, rows));
  print_summary(summary, input.file(), seeds, info.particle_count, info.first_box, rows);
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
