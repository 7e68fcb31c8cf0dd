// Reading, window selection and fitting for gran-analyze pressure. Output and the summary are in
// pressure_report.cpp.

#include "gran/analysis/pressure_run.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <string>
#include <variant>

#include "gran/analysis/output_path.hpp"
#include "gran/analysis/trajectory_pass.hpp"
#include "gran/formats/error.hpp"
#include "gran/formats/observables.hpp"
#include "gran/formats/parameter_keys.hpp"
#include "number_text.hpp"

namespace gran::analysis {
namespace {

namespace obs = formats::observables;

/// The per-interval series this analysis needs, in IntervalSums order.
constexpr std::array needed{
    obs::interval_duration,           obs::interval_collisions,
    obs::interval_sum_approach_speed, obs::interval_sum_restitution_approach_speed,
    obs::interval_sum_virial,         obs::interval_thermal_energy_integral};

std::string needed_list() {
  std::string list;
  for (const auto& spec : needed) {
    if (!list.empty()) list += ", ";
    list += spec.name;
  }
  return list;
}

std::string dataset_path(const obs::Spec& spec) {
  return "/observables/" + std::string(spec.name);
}

double mass_of(const formats::TrajectoryReader& reader) {
  const auto value = reader.parameter(std::string(formats::parameter_keys::mass));
  if (!value) return 1.0;
  if (const auto* d = std::get_if<double>(&*value)) return *d;
  if (const auto* i = std::get_if<std::int64_t>(&*value)) return static_cast<double>(*i);
  throw formats::FormatError(reader.info().path.string(),
                             "/parameters/" + std::string(formats::parameter_keys::mass),
                             "expected a number, found a string");
}

/// The six series, checked: present, one value per frame, finite and >= 0 (durations > 0 after
/// the first frame).
std::array<std::vector<double>, needed.size()> read_series(
    const formats::TrajectoryReader& reader) {
  const std::string file = reader.info().path.string();
  std::array<std::vector<double>, needed.size()> series;
  for (std::size_t i = 0; i < needed.size(); ++i) {
    const std::string name(needed[i].name);
    if (!reader.has_observable(name)) {
      throw formats::FormatError(
          file, dataset_path(needed[i]),
          "expected the per-interval series that gran-sim writes (pressure needs " + needed_list() +
              "), found no such dataset");
    }
    series[i] = reader.observable(name);
    for (std::size_t k = 0; k < series[i].size(); ++k) {
      const double v = series[i][k];
      const bool duration = i == 0;
      if (!std::isfinite(v) || v < 0.0 || (duration && k > 0 && v <= 0.0)) {
        throw formats::FormatError(file, dataset_path(needed[i]),
                                   std::string("expected ") + (duration ? "> 0" : ">= 0") +
                                       " at frame " + std::to_string(k) + ", found " +
                                       detail::number_text(v));
      }
    }
  }
  return series;
}

IntervalSums interval_at(const std::array<std::vector<double>, needed.size()>& s, std::size_t k) {
  return IntervalSums{s[0][k], s[1][k], s[2][k], s[3][k], s[4][k], s[5][k]};
}

/// First frame whose time is at least first time + skip (a relative tolerance absorbs the
/// rounding of frame times written as multiples of the frame interval).
std::size_t frame_after(const std::vector<double>& times, double skip, const std::string& file) {
  const double target = times.front() + skip;
  const double slack = 1e-9 * std::max(1.0, std::abs(target));
  const auto it =
      std::find_if(times.begin(), times.end(), [&](double t) { return t >= target - slack; });
  if (it == times.end()) {
    throw std::invalid_argument("--skip " + detail::number_text(skip) + ": " + file +
                                " lasts only " + detail::number_text(times.back() - times.front()) +
                                " sigma/v0");
  }
  return static_cast<std::size_t>(it - times.begin());
}

/// One file read: its system, its window after the transient and that window's intervals.
struct FileWindow {
  std::string schema_version;
  PressureSystem system;
  PressureWindow window;
  PressureEstimator estimator;
};

/// The frame at which the transient ends (--skip, or detected): the window's first frame.
std::size_t transient_end(const std::array<std::vector<double>, needed.size()>& series,
                          const std::vector<double>& times, std::optional<double> skip,
                          const std::string& file, PressureWindow& w) {
  if (skip) {
    if (!(*skip >= 0.0) || !std::isfinite(*skip)) {
      throw std::invalid_argument("--skip: expected a time >= 0, found " +
                                  detail::number_text(*skip));
    }
    return frame_after(times, *skip, file);
  }
  // Interval k ends at frame k; frame 0's is empty. Detect on the intervals of frames 1...
  const std::vector<double> energy(series[5].begin() + 1, series[5].end());
  const std::vector<double> duration(series[0].begin() + 1, series[0].end());
  try {
    const TransientDetection detection = detect_transient(energy, duration);
    w.drift_statistic = detection.drift_statistic;
    w.trend_statistic = detection.trend_statistic;
    w.skip_automatic = true;
    return detection.first_interval;  // the interval of frame s + 1 starts at s
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(file + ": " + dataset_path(obs::interval_thermal_energy_integral) +
                                ": " + e.what());
  } catch (const std::runtime_error& e) {
    throw formats::FormatError(file, dataset_path(obs::interval_thermal_energy_integral), e.what());
  }
}

/// The frames bounding the window's samples, in increasing order: those of --frames, or every
/// frame from the transient's end on.
std::vector<std::size_t> window_frames(const std::array<std::vector<double>, needed.size()>& series,
                                       const std::vector<double>& times, std::optional<double> skip,
                                       const std::optional<FrameRange>& frames,
                                       const std::string& file, PressureWindow& w) {
  if (frames) {
    std::vector<std::size_t> selected;
    try {
      selected = frames->indices(times.size());
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(file + ": " + e.what());
    }
    if (selected.size() < 2) {
      throw std::invalid_argument(file + ": --frames " + frames->to_string() +
                                  ": expected at least 2 frames (the pressure's samples are the "
                                  "intervals between selected frames), found " +
                                  std::to_string(selected.size()));
    }
    w.frame_selection = frames->to_string();
    return selected;
  }
  std::vector<std::size_t> all(times.size() - transient_end(series, times, skip, file, w));
  std::iota(all.begin(), all.end(), times.size() - all.size());
  return all;
}

FileWindow read_window(const std::filesystem::path& path, std::optional<double> skip,
                       std::size_t blocks, const std::optional<FrameRange>& frames) {
  const TrajectoryInput input(path, 0);
  const formats::TrajectoryReader& reader = input.reader();
  const formats::TrajectoryInfo& info = input.info();
  const std::string& file = input.file();
  if (!info.box_is_constant) {
    throw formats::FormatError(file, info.particles_group + "/box/edges",
                               "expected a constant box, found one that changes between frames");
  }
  input.require_frames(2);
  if (!info.times_known) {
    throw formats::FormatError(file, info.particles_group + "/position/time",
                               "expected frame times (the pressure is a rate per unit time), "
                               "found one time for every frame (times unknown)");
  }
  const auto series = read_series(reader);
  const std::vector<double>& times = reader.times();

  const PressureSystem system{info.particle_count, info.first_box, info.diameter, mass_of(reader)};
  PressureWindow w;
  w.source = path;
  w.frame_count = info.frame_count;
  w.first_time = times.front();
  const std::vector<std::size_t> bounds = window_frames(series, times, skip, frames, file, w);
  w.first_frame = bounds.front();
  w.last_frame = bounds.back();
  w.window_start = times[w.first_frame];
  w.window_end = times[w.last_frame];

  // One sample per pair of consecutive window frames: the frame intervals between them summed
  // (interval k covers (t[k-1], t[k]]), so every sum stays a sum over the same time.
  PressureEstimator estimator(system, blocks);
  double total_duration = 0.0;
  for (std::size_t b = 1; b < bounds.size(); ++b) {
    IntervalSums sample;
    for (std::size_t k = bounds[b - 1] + 1; k <= bounds[b]; ++k) sample += interval_at(series, k);
    estimator.accumulate(sample);
    total_duration += sample.duration;
  }
  w.intervals = estimator.intervals();
  const double span = w.window_end - w.window_start;
  if (std::abs(total_duration - span) > 1e-6 * std::max(span, 1.0)) {
    throw formats::FormatError(
        file, dataset_path(obs::interval_duration),
        "expected the durations from frame " + std::to_string(w.first_frame) + " to frame " +
            std::to_string(w.last_frame) + " to add up to the frame " + "time span " +
            detail::number_text(span) + ", found " + detail::number_text(total_duration));
  }
  if (blocks != PressureEstimator::automatic_blocks && w.intervals < blocks) {
    throw std::invalid_argument(
        file + ": --blocks " + std::to_string(blocks) + ": expected at most one block per " +
        (frames ? "interval between the --frames frames" : "frame after the transient") +
        ", found " + std::to_string(w.intervals) + " such " + (frames ? "intervals" : "frames"));
  }
  return {info.schema_version, system, std::move(w), std::move(estimator)};
}

/// The files of one run (one, or the seeds of a state) through one estimator.
PressureRun run_of(std::vector<FileWindow> files) {
  PressureRun run;
  run.schema_version = files.front().schema_version;
  run.system = files.front().system;
  const double area = run.system.box.x() * run.system.box.y();
  run.box_edge = std::sqrt(area);
  run.packing_fraction = static_cast<double>(run.system.particles) * std::numbers::pi *
                         run.system.diameter * run.system.diameter / (4.0 * area);
  PressureEstimator estimator = std::move(files.front().estimator);
  for (std::size_t k = 1; k < files.size(); ++k) {
    try {
      estimator.append(files[k].estimator);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(files[k].window.source.string() + ": " + std::string(e.what()) +
                                  " (against " + files.front().window.source.string() + ")");
    }
  }
  for (auto& file : files) run.seeds.push_back(std::move(file.window));
  try {
    run.result = estimator.result();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(run.sources() + ": " + e.what());
  }
  return run;
}

}  // namespace

std::string PressureRun::sources() const {
  std::string list;
  for (const auto& seed : seeds) {
    if (!list.empty()) list += ' ';
    list += seed.source.string();
  }
  return list;
}

PressureRun analyze_pressure_file(const std::filesystem::path& path, std::optional<double> skip,
                                  std::size_t blocks, const std::optional<FrameRange>& frames) {
  std::vector<FileWindow> files;
  files.push_back(read_window(path, skip, blocks, frames));
  return run_of(std::move(files));
}

PressureRun analyze_pressure_ensemble(const std::vector<std::filesystem::path>& paths,
                                      std::optional<double> skip, std::size_t blocks,
                                      const std::optional<FrameRange>& frames) {
  std::vector<FileWindow> files;
  for (const auto& path : paths) files.push_back(read_window(path, skip, blocks, frames));
  return run_of(std::move(files));
}

std::vector<PressureFit> fit_pressure_runs(const std::vector<PressureRun>& runs,
                                           const PressureConfig& options) {
  std::vector<PressureFit> fits;
  if (!options.fit) return fits;
  std::vector<double> boxes;
  for (const auto& run : runs) boxes.push_back(run.box_edge);
  const double l0 = options.l0 ? *options.l0 : *std::min_element(boxes.begin(), boxes.end());
  const std::vector<std::string> specs =
      options.fit_ranges.empty() ? std::vector<std::string>{"all"} : options.fit_ranges;
  for (const auto& spec : specs) {
    PressureFit fit{FitRange::parse(spec), {}, {}};
    fit.runs = fit.range.select(boxes);
    std::vector<double> box;
    std::vector<double> g;
    std::vector<double> error;
    for (std::size_t i : fit.runs) {
      box.push_back(runs[i].box_edge);
      g.push_back(runs[i].result.g.mean);
      error.push_back(runs[i].result.g.error);
    }
    try {
      fit.fit = fit_log2(box, g, error, l0);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string(e.what()) + " (fit range '" + spec + "')");
    }
    fits.push_back(std::move(fit));
  }
  return fits;
}

namespace {

/// Options are checked before any file is read.
void check_pressure_config(const PressureConfig& options) {
  if (options.inputs.empty()) throw std::invalid_argument("pressure: no input files");
  for (const auto& spec : options.fit_ranges) (void)FitRange::parse(spec);
  if (options.l0 && !(*options.l0 > 0.0)) {
    throw std::invalid_argument("--l0: expected a positive box edge, found " +
                                detail::number_text(*options.l0));
  }
  if (options.frames && options.skip) {
    throw std::invalid_argument("--frames " + *options.frames +
                                ": excludes --skip (the selected frames are the window)");
  }
  if (options.frames) (void)FrameRange::parse(*options.frames);
  if (options.blocks != PressureEstimator::automatic_blocks && options.blocks < 2) {
    throw std::invalid_argument("--blocks: expected at least 2 or auto, found " +
                                std::to_string(options.blocks));
  }
}

PressureReport analyze_and_fit(const PressureConfig& options) {
  PressureReport report;
  const std::optional<FrameRange> frames =
      options.frames ? std::optional<FrameRange>(FrameRange::parse(*options.frames)) : std::nullopt;
  formats::ProgressMeter meter(options.progress, "");
  std::size_t files_done = 0;
  const auto done = [&](std::size_t files) {
    files_done += files;
    if (meter.due()) {
      meter.show(formats::count_progress("file", files_done, options.inputs.size(),
                                         meter.elapsed_seconds()));
    }
  };
  if (options.ensemble) {
    for (const auto& group : group_by_state(options.inputs)) {
      std::vector<std::filesystem::path> paths;
      for (std::size_t k : group) paths.push_back(options.inputs[k]);
      report.runs.push_back(analyze_pressure_ensemble(paths, options.skip, options.blocks, frames));
      done(paths.size());
    }
  } else {
    for (const auto& input : options.inputs) {
      report.runs.push_back(analyze_pressure_file(input, options.skip, options.blocks, frames));
      done(1);
    }
  }
  report.fits = fit_pressure_runs(report.runs, options);
  return report;
}

}  // namespace

PressureReport compute_pressure(const PressureConfig& options) {
  check_pressure_config(options);
  return analyze_and_fit(options);
}

PressureReport run_pressure(const PressureConfig& options, std::ostream& out) {
  check_pressure_config(options);
  check_output_path(options.output);
  PressureReport report = analyze_and_fit(options);
  formats::write_results(options.output, pressure_results(report, options));
  print_pressure_report(report, options, out);
  return report;
}

}  // namespace gran::analysis
