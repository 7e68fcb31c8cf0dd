// gran-analyze currents on the shared trajectory pass: per file, CurrentCorrelation over the
// selected frames, its correlations and viscosity fits as two tables.

#include "gran/analysis/currents_run.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <ostream>
#include <stdexcept>

#include "gran/analysis/block_average.hpp"
#include "gran/analysis/frame_interval.hpp"
#include "gran/analysis/trajectory_pass.hpp"
#include "number_text.hpp"

namespace gran::analysis {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

formats::ResultColumn column(std::string name, std::string unit, std::string meaning,
                             std::vector<double> values) {
  return {std::move(name), std::move(unit), std::move(meaning), std::move(values)};
}

/// The attributes both tables carry.
formats::Parameters computation_attributes(const CurrentCorrelation& cc,
                                           const CurrentCorrelationResult& r) {
  const CurrentCorrelationConfig& p = cc.params();
  return {
      {"wave_vectors_requested", static_cast<std::int64_t>(p.k_max ? 0 : p.wave_vectors)},
      {"k_max", p.k_max.value_or(nan)},
      {"max_lag_requested", p.max_lag.value_or(nan)},
      {"fit_until", p.fit_until.value_or(nan)},
      {"interval", r.interval},
      {"lag_frames", static_cast<std::int64_t>(r.lag_frames)},
      {"max_lag", static_cast<double>(r.lag_frames) * r.interval},
      {"origins", static_cast<std::int64_t>(r.origins)},
      {"blocks", static_cast<std::int64_t>(r.blocks)},
      {"lab_frame", static_cast<std::int64_t>(p.lab_frame ? 1 : 0)},
      {"density", r.density},
      {"temperature", r.temperature.mean},
      {"temperature_error", r.temperature.error},
  };
}

formats::ResultTable correlation_table(const CurrentCorrelationResult& r, const std::string& v,
                                       const std::string& err) {
  std::vector<double> shell, k, count, lag, time;
  std::vector<std::vector<double>> values(8);
  for (std::size_t s = 0; s < r.k.size(); ++s) {
    for (std::size_t l = 0; l < r.lag_time.size(); ++l) {
      shell.push_back(static_cast<double>(s));
      k.push_back(r.k[s]);
      count.push_back(r.wave_vectors[s]);
      lag.push_back(static_cast<double>(l));
      time.push_back(r.lag_time[l]);
      const MeanError* cells[] = {&r.c_perp[s][l], &r.c_par[s][l], &r.c_perp_norm[s][l],
                                  &r.c_par_norm[s][l]};
      for (std::size_t c = 0; c < 4; ++c) {
        values[2 * c].push_back(cells[c]->mean);
        values[2 * c + 1].push_back(cells[c]->error);
      }
    }
  }
  formats::ResultTable table;
  table.columns = {
      column("shell", "1", "shell index, 0 = smallest |k|", shell),
      column("k", "1/sigma", "|k| of the shell's wave vectors", k),
      column("wave_vectors", "1", "independent wave vectors in the shell (k and -k once)", count),
      column("lag", "1", "lag in frame intervals", lag),
      column("time", "sigma/v0", "lag time: lag x interval", time),
      column("c_perp", "v0^2",
             "C_perp(k, t) = <Re j_perp(k, t0 + t) conj(j_perp(k, t0))> / N, shell mean, " + v,
             values[0]),
      column("c_perp_error", "v0^2", "error of c_perp: " + err, values[1]),
      column("c_par", "v0^2", "C_par(k, t), the same with j_par = j . k/|k|", values[2]),
      column("c_par_error", "v0^2", "error of c_par: " + err, values[3]),
      column("c_perp_norm", "1", "C_perp(k, t) / C_perp(k, 0), ratio of block sums", values[4]),
      column("c_perp_norm_error", "1", "error of c_perp_norm: " + err, values[5]),
      column("c_par_norm", "1", "C_par(k, t) / C_par(k, 0), ratio of block sums", values[6]),
      column("c_par_norm_error", "1", "error of c_par_norm: " + err, values[7]),
  };
  return table;
}

formats::ResultTable viscosity_table(const CurrentCorrelationResult& r, const std::string& err) {
  std::vector<double> shell, rate, rate_error, nu, nu_error, eta, eta_error, chi2, lags, until,
      stop;
  for (std::size_t s = 0; s < r.k.size(); ++s) {
    const ViscosityFit& f = r.fit[s];
    shell.push_back(static_cast<double>(s));
    rate.push_back(f.rate);
    rate_error.push_back(f.rate_error);
    nu.push_back(r.nu[s].mean);
    nu_error.push_back(r.nu[s].error);
    eta.push_back(r.eta[s].mean);
    eta_error.push_back(r.eta[s].error);
    chi2.push_back(f.chi2_dof);
    lags.push_back(static_cast<double>(f.lags));
    until.push_back(f.until);
    stop.push_back(static_cast<double>(static_cast<int>(f.stop)));
  }
  formats::ResultTable table;
  table.columns = {
      column("shell", "1", "shell index, 0 = smallest |k|", shell),
      column("k", "1/sigma", "|k| of the shell's wave vectors", r.k),
      column("wave_vectors", "1", "independent wave vectors in the shell (k and -k once)",
             r.wave_vectors),
      column("rate", "v0/sigma", "Gamma of the fit c_perp_norm = exp(-Gamma t)", rate),
      column("rate_error", "v0/sigma", "error of rate: " + err, rate_error),
      column("nu", "sigma v0", "kinematic shear viscosity Gamma / k^2", nu),
      column("nu_error", "sigma v0", "error of nu: " + err, nu_error),
      column("eta", "m v0/sigma", "shear viscosity rho nu, rho = m N / (Lx Ly)", eta),
      column("eta_error", "m v0/sigma", "error of eta: " + err, eta_error),
      column("chi2_dof", "1", "chi^2 / (fit_lags - 1) with the block errors as weights", chi2),
      column("fit_lags", "1", "lags fitted, 1 .. fit_lags", lags),
      column("fit_time", "sigma/v0", "time of the last lag fitted", until),
      column("fit_stop", "1",
             "why the window ends: 0 below e^-2, 1 noise (below twice its error), 2 max lag, "
             "3 --fit-until, 4 no lag (fit NaN)",
             stop),
  };
  table.attributes = {
      {"k0", r.k.front()},
      {"nu_k0", r.nu.front().mean},
      {"nu_k0_error", r.nu.front().error},
      {"eta_k0", r.eta.front().mean},
      {"eta_k0_error", r.eta.front().error},
  };
  return table;
}

class CurrentsAnalysis final : public ComputeAnalysis<CurrentCorrelation> {
 public:
  explicit CurrentsAnalysis(const CurrentsConfig& config)
      : ComputeAnalysis(config.frames), config_(config) {
    if (config.blocks < 1) throw std::invalid_argument("--blocks: expected at least 1, found 0");
    (void)CurrentCorrelation(cc_config());  // bad options fail before any file is read
  }

 protected:
  void require(const TrajectoryInput& input) const override {
    // A part of a merge may hold one frame, and its lags reach into the next part: the lags
    // are checked on all of the merge's frames.
    input.require_frames(input.partial() ? 1 : 2, "(currents correlates frames at time lags)");
    input.require_velocities("(currents sums momenta)");
    (void)equal_frame_interval(input.reader(), "the time lags of currents (--max-lag)");
    if (!input.partial()) check_lags(input, selected(input));
  }

  CurrentCorrelation start(const TrajectoryInput& /*input*/,
                           std::size_t /*inner_threads*/) const override {
    return CurrentCorrelation(cc_config());
  }

  void add(CurrentCorrelation& cc, const TrajectoryInput& /*input*/, std::size_t frame,
           FrameCache& cache) const override {
    cc.accumulate(cache.get(frame));
  }

  std::vector<formats::ResultTable> tables(const CurrentCorrelation& cc,
                                           const TrajectoryInput& first,
                                           const formats::Parameters& attributes,
                                           std::ostream& summary) const override {
    const CurrentCorrelationResult r = cc.result(config_.blocks);
    std::vector<formats::ResultTable> out = current_correlation_tables(cc, r);
    const char* names[] = {"currents", "viscosity"};
    for (std::size_t t = 0; t < out.size(); ++t) {
      out[t].name = first.table_name(names[t]);
      formats::Parameters merged = attributes;
      merged.merge(out[t].attributes);
      out[t].attributes = std::move(merged);
    }
    print_summary(first, cc, r, summary);
    return out;
  }

 private:
  CurrentCorrelationConfig cc_config() const {
    CurrentCorrelationConfig c;
    c.wave_vectors = config_.wave_vectors;
    c.k_max = config_.k_max;
    c.max_lag = config_.max_lag;
    c.fit_until = config_.fit_until;
    c.lab_frame = config_.lab_frame;
    return c;
  }

  /// --max-lag against the selected frames, before any is read.
  void check_lags(const TrajectoryInput& input, std::span<const std::size_t> frames) const {
    const std::string& file = input.file();
    if (frames.size() < 2) {
      throw std::invalid_argument(file + ": --frames " + config_.frames + ": selects " +
                                  std::to_string(frames.size()) +
                                  " frame; currents needs at least 2");
    }
    if (!config_.max_lag) return;
    const std::vector<double>& t = input.reader().times();
    const double dt =
        (t[frames.back()] - t[frames.front()]) / static_cast<double>(frames.size() - 1);
    const double lags = std::round(*config_.max_lag / dt);
    if (lags >= static_cast<double>(frames.size())) {
      throw std::invalid_argument(
          file + ": --max-lag " + detail::number_text(*config_.max_lag) + ": is " +
          detail::number_text(lags) + " frame intervals of " + detail::number_text(dt) +
          " sigma/v0; the " + std::to_string(frames.size()) +
          " selected frames hold lags of at most " + std::to_string(frames.size() - 1));
    }
  }

  void print_summary(const TrajectoryInput& input, const CurrentCorrelation& cc,
                     const CurrentCorrelationResult& r, std::ostream& summary) const {
    const ViscosityFit& f = r.fit.front();
    char line[640];
    std::snprintf(
        line, sizeof line,
        "%s: N = %zu, L = %.4g, %zu seed(s), %zu frame(s), interval %.4g, max lag %.4g "
        "(%zu frames), %zu shell(s), T = %.4g; nu = %.4g +- %.2g sigma v0 at k = %.3g (eta = "
        "%.4g +- %.2g; fit to t = %.4g, %s, chi2/dof %.3g)\n",
        input.file().c_str(), input.info().particle_count, input.info().first_box.x(),
        cc.series().size(), r.frames, r.interval, static_cast<double>(r.lag_frames) * r.interval,
        r.lag_frames, r.k.size(), r.temperature.mean, r.nu.front().mean, r.nu.front().error,
        r.k.front(), r.eta.front().mean, r.eta.front().error, f.until, to_string(f.stop).c_str(),
        f.chi2_dof);
    summary << line << blocks_note(config_.blocks, r.blocks);
  }

  const CurrentsConfig& config_;
};

}  // namespace

std::vector<formats::ResultTable> current_correlation_tables(const CurrentCorrelation& cc,
                                                             const CurrentCorrelationResult& r) {
  const std::string v =
      cc.params().lab_frame ? "lab-frame velocity" : "velocity relative to the frame mean";
  const std::string err = "standard error from " + std::to_string(r.blocks) +
                          " block(s) of time origins per series (NaN below 2 blocks)";
  std::vector<formats::ResultTable> out = {correlation_table(r, v, err), viscosity_table(r, err)};
  const formats::Parameters common = computation_attributes(cc, r);
  for (formats::ResultTable& table : out) {
    formats::Parameters merged = common;
    merged.merge(table.attributes);
    table.attributes = std::move(merged);
  }
  return out;
}

void run_currents(const CurrentsConfig& config, std::ostream& summary) {
  run_pass(CurrentsAnalysis(config), pass_of("currents", config), summary);
}

formats::ResultSet currents_results(const CurrentsConfig& config, std::ostream& summary) {
  return analyze_files(CurrentsAnalysis(config), pass_of("currents", config), summary);
}

}  // namespace gran::analysis
