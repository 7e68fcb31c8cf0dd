// Result tables and the printed summary of gran-analyze pressure (layout documented in
// data-schema/results/pressure.md; keep the two in step).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>

#include "gran/analysis/pressure_run.hpp"
#include "gran/analysis/provenance.hpp"
#include "number_text.hpp"

namespace gran::analysis {
namespace {

using formats::ResultColumn;
using formats::ResultTable;
namespace ref = pressure_reference;
using detail::number_text;

/// Adds `name` and `name_error` columns from one MeanError per run.
template <class Get>
void add_with_error(ResultTable& table, const std::vector<PressureRun>& runs,
                    const std::string& name, const std::string& unit, const std::string& meaning,
                    Get get) {
  ResultColumn value{name, unit, meaning, {}};
  ResultColumn error{
      name + "_error", unit, "standard error of " + name + " from block averaging over frames", {}};
  for (const auto& run : runs) {
    const MeanError m = get(run.result);
    value.values.push_back(m.mean);
    error.values.push_back(m.error);
  }
  table.columns.push_back(std::move(value));
  table.columns.push_back(std::move(error));
}

template <class Get>
ResultColumn run_column(const std::vector<PressureRun>& runs, std::string name, std::string unit,
                        std::string meaning, Get get) {
  ResultColumn column{std::move(name), std::move(unit), std::move(meaning), {}};
  for (const auto& run : runs) column.values.push_back(get(run));
  return column;
}

bool g_converged(const PressureRun& run) {
  const auto& names = run.result.unconverged;
  return std::find(names.begin(), names.end(), "G") == names.end();
}

/// The --blocks option as stored: a count, or "auto".
formats::ParameterValue blocks_option(std::size_t blocks) {
  if (blocks == PressureEstimator::automatic_blocks) return std::string("auto");
  return static_cast<std::int64_t>(blocks);
}

/// A value of the run's only seed; NaN for an ensemble (run<i>/seeds has one per seed).
template <class Get>
double single_seed(const PressureRun& run, Get get) {
  return run.seeds.size() == 1 ? get(run.seeds.front()) : std::nan("");
}

ResultTable runs_table(const std::vector<PressureRun>& runs, std::size_t blocks) {
  ResultTable t;
  t.name = "runs";
  t.attributes["blocks"] = blocks_option(blocks);
  t.attributes["elastic_G_reference"] = ref::elastic_g;
  t.attributes["elastic_Z_reference"] = ref::elastic_z;
  t.attributes["temperature_definition"] =
      std::string("(1/2N) sum m |v - V_cm|^2, time-averaged, V_cm subtracted");
  for (std::size_t i = 0; i < runs.size(); ++i) {
    t.attributes["source_" + std::to_string(i)] = runs[i].sources();
  }
  auto& c = t.columns;
  c.push_back(run_column(runs, "run", "1", "index of the run (input file order; see source_<i>)",
                         [i = 0.0](const PressureRun&) mutable { return i++; }));
  c.push_back(run_column(runs, "L", "sigma", "box edge sqrt(Lx Ly)",
                         [](const PressureRun& r) { return r.box_edge; }));
  c.push_back(run_column(runs, "Lx", "sigma", "box edge along x",
                         [](const PressureRun& r) { return r.system.box.x(); }));
  c.push_back(run_column(runs, "Ly", "sigma", "box edge along y",
                         [](const PressureRun& r) { return r.system.box.y(); }));
  c.push_back(run_column(runs, "N", "1", "number of disks", [](const PressureRun& r) {
    return static_cast<double>(r.system.particles);
  }));
  c.push_back(run_column(runs, "nu", "1", "packing fraction N pi sigma^2 / (4 Lx Ly)",
                         [](const PressureRun& r) { return r.packing_fraction; }));
  c.push_back(run_column(runs, "seeds", "1", "files averaged as one state (1 without --ensemble)",
                         [](const PressureRun& r) { return static_cast<double>(r.seeds.size()); }));
  c.push_back(run_column(
      runs, "skip", "sigma/v0",
      "time discarded as transient, from the first frame (NaN for several seeds: run<i>/seeds)",
      [](const PressureRun& r) {
        return single_seed(r,
                           [](const PressureWindow& w) { return w.window_start - w.first_time; });
      }));
  c.push_back(run_column(
      runs, "skip_automatic", "1",
      "1 if the transient was detected automatically (in every seed), 0 if set by --skip or "
      "--frames",
      [](const PressureRun& r) { return r.seeds.front().skip_automatic ? 1.0 : 0.0; }));
  c.push_back(run_column(runs, "first_frame", "1",
                         "frame at which the window starts (NaN for several seeds: run<i>/seeds)",
                         [](const PressureRun& r) {
                           return single_seed(
                               r, [](const PressureWindow& w) { return double(w.first_frame); });
                         }));
  c.push_back(run_column(runs, "intervals", "1", "frame intervals averaged over",
                         [](const auto& r) { return static_cast<double>(r.result.intervals); }));
  c.push_back(run_column(
      runs, "blocks", "1", "blocks per seed behind the error bars (--blocks, or chosen by auto)",
      [](const auto& r) { return static_cast<double>(r.result.blocks_per_series); }));
  c.push_back(run_column(runs, "duration", "sigma/v0", "length t of the averaging window",
                         [](const PressureRun& r) { return r.result.duration; }));
  c.push_back(run_column(runs, "collisions", "1", "collisions in the window",
                         [](const PressureRun& r) { return r.result.collisions; }));
  add_with_error(t, runs, "T", "m v0^2", "temperature per degree of freedom, time average",
                 [](const PressureResult& r) { return r.temperature; });
  add_with_error(t, runs, "P", "m v0^2/sigma^2", "virial pressure n T + sum sigma |dp| / (2 A t)",
                 [](const PressureResult& r) { return r.pressure; });
  add_with_error(t, runs, "Z", "1", "compressibility factor P / (n T)",
                 [](const PressureResult& r) { return r.compressibility; });
  add_with_error(t, runs, "e_eff", "1", "impulse-weighted restitution sum e u / sum u",
                 [](const PressureResult& r) { return r.restitution; });
  add_with_error(t, runs, "G", "1", "G = (Z - 1) / (1 + e_eff), paper eq. 4",
                 [](const PressureResult& r) { return r.g; });
  c.push_back(
      run_column(runs, "Z_elastic", "1",
                 "Z of elastic hard disks at this nu (Liu's equation of state; NaN for "
                 "nu > 0.70, beyond the hard-disk fluid)",
                 [](const PressureRun& r) { return ref::elastic_z_at(r.packing_fraction); }));
  c.push_back(
      run_column(runs, "G_elastic", "1",
                 "G of elastic hard disks at this nu, (Z_elastic - 1) / 2 (NaN for nu > "
                 "0.70)",
                 [](const PressureRun& r) { return ref::elastic_g_at(r.packing_fraction); }));
  add_with_error(t, runs, "G_u", "1", "cross-check m sigma sum u / (4 A t n T); equals G",
                 [](const PressureResult& r) { return r.g_approach; });
  add_with_error(t, runs, "omega", "v0/sigma", "collisions per particle per time, 2 C / (N t)",
                 [](const PressureResult& r) { return r.collision_frequency; });
  add_with_error(t, runs, "G_omega", "1",
                 "Enskog estimate sqrt(pi) sigma omega / (8 sqrt(T/m)) from the collision rate",
                 [](const PressureResult& r) { return r.g_frequency; });
  c.push_back(run_column(
      runs, "errors_converged", "1",
      "1 if every error bar of the run passes the blocking check; 0: the blocks are short "
      "for the correlation time and the errors are underestimates (see run<i>/blocking)",
      [](const PressureRun& r) { return r.result.unconverged.empty() ? 1.0 : 0.0; }));
  c.push_back(run_column(runs, "G_error_converged", "1",
                         "1 if G's error bar passes the blocking check (see errors_converged)",
                         [](const PressureRun& r) { return g_converged(r) ? 1.0 : 0.0; }));
  return t;
}

ResultTable blocking_table(const PressureRun& run, std::size_t index) {
  ResultTable t;
  t.name = "run" + std::to_string(index) + "/blocking";
  t.attributes["source"] = run.sources();
  t.attributes["criterion"] = std::string(
      "converged when B^3 > 2 n (error_B / error_1)^4, B = block length, n = intervals "
      "(Lee, Conduit, Nemec, Lopez Rios & Drummond, PRE 83, 066706, 2011)");
  ResultColumn length{"length", "1", "intervals per block", {}};
  ResultColumn blocks{"blocks", "1", "blocks of that length in the window, over every seed", {}};
  ResultColumn duration{"duration", "sigma/v0", "mean duration of a block", {}};
  ResultColumn g{"G_error", "1", "standard error of G from blocks of this length", {}};
  ResultColumn temperature{"T_error", "m v0^2", "standard error of T from these blocks", {}};
  ResultColumn g_ok{"G_converged", "1", "1 if G's error passes the criterion at this length", {}};
  ResultColumn t_ok{"T_converged", "1", "1 if T's error passes the criterion at this length", {}};
  for (const auto& level : run.result.blocking) {
    length.values.push_back(static_cast<double>(level.length));
    blocks.values.push_back(static_cast<double>(level.blocks));
    duration.values.push_back(level.duration);
    g.values.push_back(level.g_error);
    temperature.values.push_back(level.temperature_error);
    g_ok.values.push_back(level.g_converged ? 1.0 : 0.0);
    t_ok.values.push_back(level.temperature_converged ? 1.0 : 0.0);
  }
  t.columns = {length, blocks, duration, g, temperature, g_ok, t_ok};
  return t;
}

ResultTable blocks_table(const PressureRun& run, std::size_t index) {
  ResultTable t;
  t.name = "run" + std::to_string(index) + "/blocks";
  t.attributes["source"] = run.sources();
  t.attributes["schema_version"] = run.schema_version;
  t.attributes["N"] = static_cast<std::int64_t>(run.system.particles);
  t.attributes["L"] = run.box_edge;
  t.attributes["diameter"] = run.system.diameter;
  t.attributes["mass"] = run.system.mass;
  t.attributes["seeds"] = static_cast<std::int64_t>(run.seeds.size());
  if (run.seeds.size() == 1) {
    const PressureWindow& w = run.seeds.front();
    t.attributes["first_frame"] = static_cast<std::int64_t>(w.first_frame);
    t.attributes["frames"] = static_cast<std::int64_t>(w.frame_count);
    t.attributes["window_start"] = w.window_start;
    t.attributes["window_end"] = w.window_end;
    t.attributes["skip_automatic"] = static_cast<std::int64_t>(w.skip_automatic ? 1 : 0);
    if (w.skip_automatic) {
      t.attributes["drift_statistic"] = w.drift_statistic;
      t.attributes["trend_statistic"] = w.trend_statistic;
    }
  }

  ResultColumn seed{"seed", "1", "seed (file) of the block, index into run<i>/seeds", {}};
  ResultColumn start{"t_start", "sigma/v0", "start of the block in its seed's time", {}};
  ResultColumn end{"t_end", "sigma/v0", "end of the block", {}};
  ResultColumn temperature{"T", "m v0^2", "temperature over the block", {}};
  ResultColumn z{"Z", "1", "compressibility factor over the block", {}};
  ResultColumn e{"e_eff", "1", "impulse-weighted restitution over the block", {}};
  ResultColumn g{"G", "1", "G over the block", {}};
  ResultColumn omega{"omega", "v0/sigma", "collision frequency per particle over the block", {}};
  const std::size_t per_seed = run.result.blocks_per_series;
  double time = 0.0;
  for (std::size_t k = 0; k < run.result.blocks.size(); ++k) {
    const PressureBlock& b = run.result.blocks[k];
    const std::size_t s = k / per_seed;
    if (k % per_seed == 0) time = run.seeds[s].window_start;
    seed.values.push_back(static_cast<double>(s));
    start.values.push_back(time);
    time += b.duration;
    end.values.push_back(time);
    temperature.values.push_back(b.temperature);
    z.values.push_back(b.compressibility);
    e.values.push_back(b.restitution);
    g.values.push_back(b.g);
    omega.values.push_back(b.collision_frequency);
  }
  t.columns = {seed, start, end, temperature, z, e, g, omega};
  return t;
}

ResultTable seeds_table(const PressureRun& run, std::size_t index) {
  ResultTable t;
  t.name = "run" + std::to_string(index) + "/seeds";
  for (std::size_t k = 0; k < run.seeds.size(); ++k) {
    t.attributes["source_" + std::to_string(k)] = run.seeds[k].source.string();
  }
  const auto column = [&run](std::string name, std::string unit, std::string meaning, auto get) {
    ResultColumn c{std::move(name), std::move(unit), std::move(meaning), {}};
    for (const auto& w : run.seeds) c.values.push_back(get(w));
    return c;
  };
  using W = PressureWindow;
  t.columns = {
      column("seed", "1", "index of the seed (see source_<k>)",
             [k = 0.0](const W&) mutable { return k++; }),
      column("frames", "1", "frames in the file",
             [](const W& w) { return static_cast<double>(w.frame_count); }),
      column("first_frame", "1", "frame at which the window starts",
             [](const W& w) { return static_cast<double>(w.first_frame); }),
      column("skip", "sigma/v0", "time discarded as transient, from the first frame",
             [](const W& w) { return w.window_start - w.first_time; }),
      column("window_start", "sigma/v0", "time of first_frame",
             [](const W& w) { return w.window_start; }),
      column("window_end", "sigma/v0", "time of the window's last frame",
             [](const W& w) { return w.window_end; }),
      column("intervals", "1", "frame intervals in the window",
             [](const W& w) { return static_cast<double>(w.intervals); }),
      column("skip_automatic", "1", "1 if the transient was detected automatically",
             [](const W& w) { return w.skip_automatic ? 1.0 : 0.0; }),
      column("drift_statistic", "1", "TransientDetection statistic at the start (NaN: --skip)",
             [](const W& w) { return w.skip_automatic ? w.drift_statistic : std::nan(""); }),
      column("trend_statistic", "1",
             "|slope| of the window's 20 block temperatures in standard errors (NaN: --skip)",
             [](const W& w) { return w.skip_automatic ? w.trend_statistic : std::nan(""); }),
  };
  return t;
}

ResultTable fit_table(const std::vector<PressureFit>& fits, const std::vector<PressureRun>& runs) {
  ResultTable t;
  t.name = "fit";
  t.attributes["model"] = std::string("G = a + b log2(L / L0), weighted by 1 / G_error^2 (GSL)");
  t.attributes["paper_L0"] = ref::paper_l0;
  t.attributes["paper_all_a"] = ref::paper_all_a;
  t.attributes["paper_all_b"] = ref::paper_all_b;
  t.attributes["paper_largest3_a"] = ref::paper_largest3_a;
  t.attributes["paper_largest3_b"] = ref::paper_largest3_b;
  t.attributes["elastic_G_reference"] = ref::elastic_g;
  for (std::size_t i = 0; i < fits.size(); ++i) {
    t.attributes["range_" + std::to_string(i)] = fits[i].range.to_string();
  }
  auto column = [&fits](std::string name, std::string unit, std::string meaning, auto get) {
    ResultColumn c{std::move(name), std::move(unit), std::move(meaning), {}};
    for (const auto& f : fits) c.values.push_back(get(f));
    return c;
  };
  t.columns = {
      column("range", "1", "index of the fit range (see range_<i>)",
             [i = 0.0](const PressureFit&) mutable { return i++; }),
      column("L0", "sigma", "reference box edge", [](const PressureFit& f) { return f.fit.l0; }),
      column("a", "1", "G at L = L0", [](const PressureFit& f) { return f.fit.a; }),
      column("a_error", "1", "standard error of a (from the weights, not rescaled)",
             [](const PressureFit& f) { return f.fit.a_error; }),
      column("b", "1", "change of G per doubling of L",
             [](const PressureFit& f) { return f.fit.b; }),
      column("b_error", "1", "standard error of b (from the weights, not rescaled)",
             [](const PressureFit& f) { return f.fit.b_error; }),
      column("cov_ab", "1", "covariance of a and b",
             [](const PressureFit& f) { return f.fit.covariance_ab; }),
      column("chi2", "1", "weighted sum of squared residuals",
             [](const PressureFit& f) { return f.fit.chi_squared; }),
      column("dof", "1", "degrees of freedom, runs - 2",
             [](const PressureFit& f) { return static_cast<double>(f.fit.degrees_of_freedom); }),
      column("chi2_per_dof", "1", "chi2 / dof (NaN for two runs)",
             [](const PressureFit& f) { return f.fit.chi_squared_per_dof; }),
      column("runs", "1", "number of runs fitted",
             [](const PressureFit& f) { return static_cast<double>(f.runs.size()); }),
      column("L_min", "sigma", "smallest L fitted",
             [&runs](const PressureFit& f) { return runs[f.runs.front()].box_edge; }),
      column("L_max", "sigma", "largest L fitted",
             [&runs](const PressureFit& f) { return runs[f.runs.back()].box_edge; }),
      column("errors_converged", "1",
             "1 if the G error of every fitted run passes the blocking check; 0: some are "
             "underestimates, and chi2 then overstates the misfit",
             [&runs](const PressureFit& f) {
               return std::all_of(f.runs.begin(), f.runs.end(),
                                  [&runs](std::size_t i) { return g_converged(runs[i]); })
                          ? 1.0
                          : 0.0;
             }),
  };
  return t;
}

/// "1.2345 +- 0.0012": the error to two significant digits, the value to the same decimal.
std::string with_error(const MeanError& m) {
  char buffer[96];
  // No spread (or none beyond rounding, e.g. e_eff = 1 for elastic disks): the value alone.
  if (!(m.error > 1e-12 * std::abs(m.mean)) || !std::isfinite(m.error)) {
    std::snprintf(buffer, sizeof buffer, "%.6g", m.mean);
    return buffer;
  }
  const int decimals = std::max(0, 1 - static_cast<int>(std::floor(std::log10(m.error))));
  std::snprintf(buffer, sizeof buffer, "%.*f +- %.*f", decimals, m.mean, decimals, m.error);
  return buffer;
}

std::string fit_line(double a, double b) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "G = %g %c %g log2(L/L0)", a, b < 0 ? '-' : '+',
                std::abs(b));
  return buffer;
}

}  // namespace

formats::ResultSet pressure_results(const PressureReport& report, const PressureConfig& options) {
  formats::ResultSet set;
  set.kind = "pressure";
  set.provenance = result_provenance(options.command_line, options.inputs);
  set.provenance["skip"] = options.skip     ? std::to_string(*options.skip)
                           : options.frames ? std::string("none (--frames)")
                                            : std::string("automatic");
  if (options.frames) set.provenance["frames"] = *options.frames;
  set.provenance["blocks"] = blocks_option(options.blocks);
  set.tables.push_back(runs_table(report.runs, options.blocks));
  for (std::size_t i = 0; i < report.runs.size(); ++i) {
    set.tables.push_back(blocks_table(report.runs[i], i));
    set.tables.push_back(blocking_table(report.runs[i], i));
    set.tables.push_back(seeds_table(report.runs[i], i));
  }
  if (!report.fits.empty()) set.tables.push_back(fit_table(report.fits, report.runs));
  return set;
}

namespace {

/// The summary's warning for run i, whose errors (r.result.unconverged) have not converged.
std::string unconverged_warning(const PressureRun& r, std::size_t i) {
  std::string names;
  for (const auto& name : r.result.unconverged) names += (names.empty() ? "" : ", ") + name;
  return "warning: the error bars of " + names + " have not converged: blocks of " +
         number_text(r.result.blocks.front().duration) +
         " sigma/v0 are short for this run's correlation time, so these errors are too small "
         "(run" +
         std::to_string(i) +
         "/blocking in the result file has the errors for every block length; run longer)";
}

/// The summary's note on a fit over runs whose G errors have not converged ("" if none).
std::string fit_warning(const PressureFit& f, const PressureReport& report) {
  const auto unconverged = std::count_if(
      f.runs.begin(), f.runs.end(), [&](std::size_t i) { return !g_converged(report.runs[i]); });
  if (unconverged == 0) return "";
  return "the G errors of " + std::to_string(unconverged) +
         " of these runs have not converged (see above): chi2/dof overstates the misfit";
}

}  // namespace

std::vector<std::string> pressure_warnings(const PressureReport& report) {
  std::vector<std::string> warnings;
  for (std::size_t i = 0; i < report.runs.size(); ++i) {
    if (!report.runs[i].result.unconverged.empty()) {
      warnings.push_back(unconverged_warning(report.runs[i], i));
    }
  }
  for (const auto& f : report.fits) {
    std::string note = fit_warning(f, report);
    if (!note.empty()) warnings.push_back(std::move(note));
  }
  return warnings;
}

void print_pressure_report(const PressureReport& report, const PressureConfig& options,
                           std::ostream& out) {
  out << "gran-analyze pressure: " << report.runs.size() << " run"
      << (report.runs.size() == 1 ? "" : "s") << ", errors are one standard error from "
      << (options.blocks == PressureEstimator::automatic_blocks
              ? std::string("the blocking check's choice of")
              : std::to_string(options.blocks))
      << " blocks per " << (options.ensemble ? "seed" : "run") << '\n';
  char line[512];
  for (std::size_t i = 0; i < report.runs.size(); ++i) {
    const PressureRun& r = report.runs[i];
    std::snprintf(line, sizeof line,
                  "run %zu: %s\n  N = %zu, L = %.4g, nu = %.4f; %zu seed(s), %zu blocks per seed, "
                  "%zu intervals, %.4g collisions\n",
                  i, r.sources().c_str(), r.system.particles, r.box_edge, r.packing_fraction,
                  r.seeds.size(), r.result.blocks_per_series, r.result.intervals,
                  r.result.collisions);
    out << line;
    for (const PressureWindow& w : r.seeds) {
      std::snprintf(line, sizeof line, "  %swindow t = %.6g .. %.6g; skipped %.6g",
                    r.seeds.size() > 1 ? (w.source.filename().string() + ": ").c_str() : "",
                    w.window_start, w.window_end, w.window_start - w.first_time);
      out << line
          << (w.skip_automatic ? " (automatic: temperature drift-free from frame " +
                                     std::to_string(w.first_frame) + ")"
              : w.frame_selection.empty()
                  ? std::string(" (--skip)")
                  : " (--frames " + w.frame_selection + ": frames " +
                        std::to_string(w.first_frame) + " .. " + std::to_string(w.last_frame) + ")")
          << '\n';
    }
    out << "  T = " << with_error(r.result.temperature)
        << "   P = " << with_error(r.result.pressure)
        << "   Z = " << with_error(r.result.compressibility) << '\n'
        << "  e_eff = " << with_error(r.result.restitution) << "   G = " << with_error(r.result.g)
        << "   (G_u = " << with_error(r.result.g_approach) << ")\n"
        << "  omega = " << with_error(r.result.collision_frequency)
        << "   G_omega = " << with_error(r.result.g_frequency) << '\n';
    if (r.packing_fraction <= ref::fluid_limit) {
      std::snprintf(line, sizeof line,
                    "  elastic hard disks at nu = %.4f (Liu's equation of state): G = %.5f, Z = "
                    "%.5f\n",
                    r.packing_fraction, ref::elastic_g_at(r.packing_fraction),
                    ref::elastic_z_at(r.packing_fraction));
      out << line;
    } else {
      out << "  no elastic reference: nu > 0.70 is beyond the hard-disk fluid\n";
    }
    if (!r.result.unconverged.empty()) out << "  " << unconverged_warning(r, i) << '\n';
  }
  for (const auto& f : report.fits) {
    std::snprintf(line, sizeof line,
                  "fit '%s' (%zu runs, L0 = %.4g): G = (%.4f +- %.4f) + (%.4f +- %.4f) "
                  "log2(L/L0), cov(a,b) = %.3g, chi2/dof = %.3g (dof %zu)\n",
                  f.range.to_string().c_str(), f.runs.size(), f.fit.l0, f.fit.a, f.fit.a_error,
                  f.fit.b, f.fit.b_error, f.fit.covariance_ab, f.fit.chi_squared_per_dof,
                  f.fit.degrees_of_freedom);
    out << line;
    const std::string note = fit_warning(f, report);
    if (!note.empty()) out << "  " << note << '\n';
  }
  if (!report.fits.empty()) {
    out << "paper (L0 = 52 sigma): all four boxes " << fit_line(ref::paper_all_a, ref::paper_all_b)
        << "; three largest " << fit_line(ref::paper_largest3_a, ref::paper_largest3_b) << '\n';
  }
  out << "wrote " << options.output.string() << '\n';
}

}  // namespace gran::analysis
