// gran-analyze corr on the shared trajectory pass: per file, VelocityCorrelation over the
// selected frames, its result as one table.

#include "gran/analysis/corr_run.hpp"

#include <algorithm>
#include <cstdio>
#include <limits>
#include <ostream>
#include <stdexcept>

#include "gran/analysis/block_average.hpp"
#include "gran/analysis/trajectory_pass.hpp"
#include "number_text.hpp"

namespace gran::analysis {
namespace {

class CorrAnalysis final : public ComputeAnalysis<VelocityCorrelation> {
 public:
  explicit CorrAnalysis(const CorrConfig& config)
      : ComputeAnalysis(config.frames), config_(config) {
    if (config.blocks < 1) throw std::invalid_argument("--blocks: expected at least 1, found 0");
  }

 protected:
  void require(const TrajectoryInput& input) const override {
    input.require_frames(1);
    input.require_velocities("(corr correlates them)");
  }

  VelocityCorrelation start(const TrajectoryInput& input,
                            std::size_t /*inner_threads*/) const override {
    return VelocityCorrelation(parameters(input));
  }

  void add(VelocityCorrelation& corr, const TrajectoryInput& /*input*/, std::size_t frame,
           FrameCache& cache) const override {
    corr.accumulate(cache.get(frame));
  }

  std::vector<formats::ResultTable> tables(const VelocityCorrelation& corr,
                                           const TrajectoryInput& first,
                                           const formats::Parameters& attributes,
                                           std::ostream& summary) const override {
    const VelocityCorrelationConfig params = parameters(first);
    const CorrelationResult r = corr.result(config_.blocks);
    formats::ResultTable table;
    table.name = first.table_name("correlation");
    table.columns = columns(r);
    table.attributes = attributes;
    table.attributes.merge(formats::Parameters{
        {"dr", config_.dr},
        {"r_max", params.r_max},
        {"method", corr.method_used()},
        {"method_requested", to_string(config_.method)},
        {"grid_spacing", corr.grid_spacing_used()},
        {"exact_below", params.exact_below},
        {"exact_up_to", params.exact_up_to},
        {"lab_frame", static_cast<std::int64_t>(config_.lab_frame ? 1 : 0)},
        {"blocks", static_cast<std::int64_t>(r.blocks)},
        {"temperature", r.temperature},
        {"temperature_error", r.temperature_error},
    });
    print_summary(first, r, corr, params.r_max, summary);
    return {std::move(table)};
  }

 private:
  /// The kernel's parameters for `input`'s box (--rmax checked against half of it).
  VelocityCorrelationConfig parameters(const TrajectoryInput& input) const {
    const Eigen::Vector2d box = input.info().first_box;
    const double half_box = 0.5 * std::min(box.x(), box.y());
    const double r_max = config_.r_max.value_or(half_box);
    if (r_max > half_box * (1.0 + 1e-12)) {
      throw std::invalid_argument("--rmax: expected at most half the box of " + input.file() +
                                  ", " + detail::number_text(half_box) + " sigma, found " +
                                  detail::number_text(r_max));
    }
    VelocityCorrelationConfig params;
    params.dr = config_.dr;
    params.r_max = r_max;
    params.method = config_.method;
    params.lab_frame = config_.lab_frame;
    return params;
  }

  std::vector<formats::ResultColumn> columns(const CorrelationResult& r) const {
    const std::string v =
        config_.lab_frame ? "lab-frame velocity" : "velocity relative to the frame mean";
    const std::string err = "standard error from " + std::to_string(r.blocks) +
                            " block(s) of consecutive frames (NaN below 2 blocks)";
    return {
        {"r", "sigma", "bin centre", r.r},
        {"r_lower", "sigma", "bin lower edge (inclusive)", r.r_lower},
        {"r_upper", "sigma", "bin upper edge (exclusive)", r.r_upper},
        {"pairs", "1",
         "mean number of pairs per frame in the bin (fft bins: pairs placed by grid offset)",
         r.pairs},
        {"par", "v0^2", "<v1par v2par>: sum over pairs of (v1.k)(v2.k) / pairs, " + v, r.par},
        {"par_error", "v0^2", "error of par: " + err, r.par_error},
        {"perp", "v0^2", "<v1perp v2perp>: sum over pairs of (v1.p)(v2.p) / pairs, " + v, r.perp},
        {"perp_error", "v0^2", "error of perp: " + err, r.perp_error},
        {"par_over_T", "1", "par with each frame's products divided by that frame's T",
         r.par_over_t},
        {"par_over_T_error", "1", "error of par_over_T: " + err, r.par_over_t_error},
        {"perp_over_T", "1", "perp with each frame's products divided by that frame's T",
         r.perp_over_t},
        {"perp_over_T_error", "1", "error of perp_over_T: " + err, r.perp_over_t_error},
    };
  }

  /// The first occupied bin and the bin nearest r = L/4.
  void print_summary(const TrajectoryInput& input, const CorrelationResult& r,
                     const VelocityCorrelation& corr, double r_max, std::ostream& summary) const {
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    const std::size_t bins = r.r.size();
    std::size_t first = 0;
    while (first < bins && !(r.pairs[first] > 0.0)) ++first;
    const auto quarter = std::min(bins - 1, static_cast<std::size_t>(0.5 * r_max / config_.dr));
    char line[512];
    std::snprintf(line, sizeof line,
                  "%s: N = %zu, L = %.4g, %zu seed(s), %zu frame(s), method %s, T = %.4g; "
                  "par/T = %.4g, "
                  "perp/T = %.4g at r = %.3g; par/T = %.3g, perp/T = %.3g at r = %.3g\n",
                  input.file().c_str(), input.info().particle_count, input.info().first_box.x(),
                  corr.series().size(), r.frames, corr.method_used().c_str(), r.temperature,
                  first < bins ? r.par_over_t[first] : nan,
                  first < bins ? r.perp_over_t[first] : nan, first < bins ? r.r[first] : nan,
                  r.par_over_t[quarter], r.perp_over_t[quarter], r.r[quarter]);
    summary << line << blocks_note(config_.blocks, r.blocks);
  }

  const CorrConfig& config_;
};

}  // namespace

formats::ResultSet corr_results(const CorrConfig& config, std::ostream& summary) {
  return analyze_files(CorrAnalysis(config), pass_of("corr", config), summary);
}

void run_corr(const CorrConfig& config, std::ostream& summary) {
  run_pass(CorrAnalysis(config), pass_of("corr", config), summary);
}

}  // namespace gran::analysis
