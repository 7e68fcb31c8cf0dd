#include "gran/analysis/pressure.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

#include "number_text.hpp"

namespace gran::analysis {
namespace {

void require_finite_non_negative(double value, const char* name) {
  if (!std::isfinite(value) || value < 0.0) {
    throw std::invalid_argument(std::string("pressure: interval ") + name +
                                " must be finite and >= 0, found " + detail::number_text(value));
  }
}

/// Sums of the consecutive blocks of exactly `length` intervals within each series (a tail
/// shorter than `length` left out in each).
std::vector<IntervalSums> sums_of_length(const std::vector<IntervalSums>& intervals,
                                         const std::vector<std::size_t>& series,
                                         std::size_t length) {
  std::vector<IntervalSums> sums;
  std::size_t offset = 0;
  for (std::size_t samples : series) {
    for (std::size_t b = 0; b < samples / length; ++b) {
      IntervalSums& block = sums.emplace_back();
      for (std::size_t k = offset + b * length; k < offset + (b + 1) * length; ++k) {
        block += intervals[k];
      }
    }
    offset += samples;
  }
  return sums;
}

/// The sums of `ranges` (blocks_within).
std::vector<IntervalSums> sums_of(const std::vector<IntervalSums>& intervals,
                                  const std::vector<BlockRange>& ranges) {
  std::vector<IntervalSums> sums(ranges.size());
  for (std::size_t b = 0; b < ranges.size(); ++b) {
    for (std::size_t k = ranges[b].begin; k < ranges[b].end; ++k) sums[b] += intervals[k];
  }
  return sums;
}

/// Standard error of `quantity` from the spread of its values over the blocks `sums`; NaN if a
/// block has no finite value (e.g. e_eff of an interval without collisions) or fewer than two.
template <class Quantity>
double spread_error(const std::vector<IntervalSums>& sums, Quantity quantity) {
  if (sums.size() < 2) return std::numeric_limits<double>::quiet_NaN();
  std::vector<double> values;
  for (const auto& block : sums) {
    values.push_back(quantity(block));
    if (!std::isfinite(values.back())) return std::numeric_limits<double>::quiet_NaN();
  }
  return block_average(values, values.size()).error;
}

/// Whether blocks of `length` intervals fit the blocking check: one in every series, two in all.
bool level_fits(const std::vector<std::size_t>& series, std::size_t length) {
  std::size_t blocks = 0;
  for (std::size_t samples : series) {
    if (samples < length) return false;
    blocks += samples / length;
  }
  return blocks >= 2;
}

/// The blocking check's reference: the error from the shortest blocks (1, 2, 4, ... intervals)
/// whose values are all finite. {0, NaN} if none of at least 2 blocks is.
template <class Quantity>
std::pair<std::size_t, double> base_error(const std::vector<IntervalSums>& intervals,
                                          const std::vector<std::size_t>& series,
                                          Quantity quantity) {
  for (std::size_t length = 1; level_fits(series, length); length *= 2) {
    const double error = spread_error(sums_of_length(intervals, series, length), quantity);
    if (std::isfinite(error)) return {length, error};
  }
  return {0, std::numeric_limits<double>::quiet_NaN()};
}

/// block_error_converged, with errors below 1e-12 of the value (rounding: a quantity that does
/// not fluctuate, like T of elastic disks without forcing) counted as zero.
bool converged(double error, std::size_t length, std::pair<std::size_t, double> base,
               std::size_t samples, double value) {
  const double negligible = 1e-12 * std::abs(value);
  const auto rounded = [negligible](double e) { return std::abs(e) <= negligible ? 0.0 : e; };
  return block_error_converged(rounded(error), length, rounded(base.second), base.first, samples);
}

/// Mean from the whole window; error from the spread of the per-block values.
template <class Quantity>
MeanError block_estimate(const IntervalSums& total, const std::vector<IntervalSums>& blocks,
                         Quantity quantity) {
  std::vector<double> values;
  values.reserve(blocks.size());
  for (const auto& block : blocks) values.push_back(quantity(block));
  MeanError estimate = block_average(values, values.size());
  estimate.mean = quantity(total);
  return estimate;
}

/// Ratio estimator sum(numerator) / sum(denominator) via block_ratio; the mean from the whole
/// window (block_ratio leaves out a tail shorter than one block).
template <class Numerator, class Denominator>
MeanError ratio_estimate(const std::vector<IntervalSums>& intervals,
                         const std::vector<BlockRange>& blocks, Numerator numerator,
                         Denominator denominator) {
  std::vector<double> num;
  std::vector<double> den;
  num.reserve(intervals.size());
  den.reserve(intervals.size());
  double total_num = 0.0;
  double total_den = 0.0;
  for (const auto& s : intervals) {
    num.push_back(numerator(s));
    den.push_back(denominator(s));
    total_num += num.back();
    total_den += den.back();
  }
  MeanError estimate = block_ratio(num, den, blocks);
  estimate.mean = total_num / total_den;
  return estimate;
}

MeanError scaled(MeanError value, double factor, double offset = 0.0) {
  value.mean = value.mean * factor + offset;
  value.error *= std::abs(factor);
  return value;
}

}  // namespace

IntervalSums& IntervalSums::operator+=(const IntervalSums& other) {
  duration += other.duration;
  collisions += other.collisions;
  sum_approach_speed += other.sum_approach_speed;
  sum_restitution_approach_speed += other.sum_restitution_approach_speed;
  sum_virial += other.sum_virial;
  thermal_energy_integral += other.thermal_energy_integral;
  return *this;
}

double PressureFormulas::temperature(const IntervalSums& s) const {
  return s.thermal_energy_integral / (static_cast<double>(system.particles) * s.duration);
}

double PressureFormulas::pressure(const IntervalSums& s) const {
  const double n = static_cast<double>(system.particles) / area();
  return n * temperature(s) + s.sum_virial / (2.0 * area() * s.duration);
}

double PressureFormulas::compressibility(const IntervalSums& s) const {
  // P / (n T) = 1 + sum virial / (2 A t n T) and A t n T = thermal energy integral.
  return 1.0 + s.sum_virial / (2.0 * s.thermal_energy_integral);
}

double PressureFormulas::restitution(const IntervalSums& s) const {
  return s.sum_restitution_approach_speed / s.sum_approach_speed;
}

double PressureFormulas::g(const IntervalSums& s) const {
  return (compressibility(s) - 1.0) / (1.0 + restitution(s));
}

double PressureFormulas::g_approach(const IntervalSums& s) const {
  return system.mass * system.diameter * s.sum_approach_speed / (4.0 * s.thermal_energy_integral);
}

double PressureFormulas::collision_frequency(const IntervalSums& s) const {
  return 2.0 * s.collisions / (static_cast<double>(system.particles) * s.duration);
}

double PressureFormulas::g_frequency(const IntervalSums& s) const {
  return std::sqrt(std::numbers::pi) * system.diameter * collision_frequency(s) /
         (8.0 * std::sqrt(temperature(s) / system.mass));
}

PressureEstimator::PressureEstimator(const PressureSystem& system, std::size_t blocks)
    : system_(system), blocks_(blocks) {
  if (system.particles < 1) {
    throw std::invalid_argument("pressure: requires at least one particle, found 0");
  }
  if (!(system.box.x() > 0.0 && system.box.y() > 0.0 && std::isfinite(system.box.x()) &&
        std::isfinite(system.box.y()))) {
    throw std::invalid_argument("pressure: requires positive finite box edges");
  }
  if (!(system.diameter > 0.0 && std::isfinite(system.diameter))) {
    throw std::invalid_argument("pressure: requires a positive diameter");
  }
  if (!(system.mass > 0.0 && std::isfinite(system.mass))) {
    throw std::invalid_argument("pressure: requires a positive mass");
  }
  if (blocks != automatic_blocks && blocks < 2) {
    throw std::invalid_argument("--blocks: error bars need at least 2 blocks, found " +
                                std::to_string(blocks));
  }
}

void PressureEstimator::accumulate(const IntervalSums& interval) {
  if (!(interval.duration > 0.0 && std::isfinite(interval.duration))) {
    throw std::invalid_argument("pressure: interval duration must be positive, found " +
                                detail::number_text(interval.duration));
  }
  require_finite_non_negative(interval.collisions, "collision count");
  require_finite_non_negative(interval.sum_approach_speed, "sum of approach speeds");
  require_finite_non_negative(interval.sum_restitution_approach_speed,
                              "sum of restitution * approach speed");
  require_finite_non_negative(interval.sum_virial, "virial sum");
  require_finite_non_negative(interval.thermal_energy_integral, "thermal energy integral");
  intervals_.push_back(interval);
  if (series_.empty()) series_.push_back(0);
  ++series_.back();
}

void PressureEstimator::append(const PressureEstimator& other, Series how) {
  const PressureSystem& a = system_;
  const PressureSystem& b = other.system_;
  if (a.particles != b.particles || a.box != b.box || a.diameter != b.diameter ||
      a.mass != b.mass) {
    throw std::invalid_argument(
        "pressure: cannot append the intervals of a different system (N, box, diameter or "
        "mass differ)");
  }
  intervals_.insert(intervals_.end(), other.intervals_.begin(), other.intervals_.end());
  join_series(series_, other.series_, how);
}

namespace {

/// The members of IntervalSums in state-array order.
constexpr std::array interval_members{
    &IntervalSums::duration,           &IntervalSums::collisions,
    &IntervalSums::sum_approach_speed, &IntervalSums::sum_restitution_approach_speed,
    &IntervalSums::sum_virial,         &IntervalSums::thermal_energy_integral};

}  // namespace

ComputeState PressureEstimator::state() const {
  ComputeState s;
  s.series = series_;
  StateArray a{"intervals", interval_members.size(), {}};
  for (const IntervalSums& interval : intervals_) {
    for (auto member : interval_members) a.values.push_back(interval.*member);
  }
  s.arrays = {std::move(a)};
  return s;
}

void PressureEstimator::restore(const ComputeState& state) {
  const auto& values = state.array("intervals", interval_members.size()).values;
  reset();
  for (std::size_t k = 0; k < state.samples(); ++k) {
    IntervalSums interval;
    for (std::size_t m = 0; m < interval_members.size(); ++m) {
      interval.*interval_members[m] = values[k * interval_members.size() + m];
    }
    intervals_.push_back(interval);
  }
  series_ = state.series;
}

void PressureEstimator::reset() {
  intervals_.clear();
  series_.clear();
}

PressureResult PressureEstimator::result() const {
  if (blocks_ != automatic_blocks) return result(blocks_);
  // The most blocks per series (the shortest blocks) whose every error passes the check.
  if (series_.empty()) throw std::invalid_argument("pressure: no intervals accumulated");
  const std::size_t shortest = *std::min_element(series_.begin(), series_.end());
  // At least 4 blocks in all where they fit: an error from K blocks is itself uncertain by
  // 1 / sqrt(2 (K - 1)), 71 % for 2, and the check passes an error that is small by chance.
  const std::size_t least = series_.size() >= 2 ? 1 : 2;
  const std::size_t wanted = (4 + series_.size() - 1) / series_.size();
  const std::size_t fewest = std::max(least, std::min(wanted, shortest));
  // Blocks double in length down to the fewest, which are the last rung even where the
  // doubling skips them (3000 intervals: 5 blocks of 600, then the 4 of 750).
  for (std::size_t length = 1;; length *= 2) {
    const std::size_t blocks = std::max(fewest, shortest / length);
    PressureResult r = result(blocks);  // throws for too few intervals
    if (r.unconverged.empty() || blocks == fewest) return r;
  }
}

PressureResult PressureEstimator::result(std::size_t blocks_per_series) const {
  if (series_.empty() || blocks_per_series < 1 ||
      *std::min_element(series_.begin(), series_.end()) < blocks_per_series ||
      blocks_per_series * series_.size() < 2) {
    throw std::invalid_argument("pressure: " + std::to_string(intervals_.size()) +
                                " intervals cannot fill " + std::to_string(blocks_per_series) +
                                " blocks per series (use fewer --blocks or more frames)");
  }
  IntervalSums total;
  for (const auto& s : intervals_) total += s;
  const std::vector<BlockRange> ranges = blocks_within(series_, blocks_per_series);
  const auto blocks = sums_of(intervals_, ranges);
  for (const auto& b : blocks) {
    // Named by the observables the sums come from (the file is added by the caller).
    if (b.thermal_energy_integral <= 0.0) {
      throw std::invalid_argument(
          "/observables/interval_thermal_energy_integral: expected a positive thermal energy in "
          "every block of the window, found a block with none");
    }
    if (b.sum_approach_speed <= 0.0) {
      throw std::invalid_argument(
          "/observables/interval_sum_approach_speed: expected collisions in every block of the "
          "window, found a block with none (use fewer --blocks or longer frame intervals)");
    }
  }

  const PressureFormulas f{system_};
  const double n_particles = static_cast<double>(system_.particles);
  const double area = f.area();
  PressureResult r;
  r.intervals = intervals_.size();
  r.blocks_per_series = blocks_per_series;
  r.duration = total.duration;
  r.collisions = total.collisions;
  const auto duration = [](const IntervalSums& s) { return s.duration; };
  r.temperature =
      scaled(ratio_estimate(
                 intervals_, ranges,
                 [](const IntervalSums& s) { return s.thermal_energy_integral; }, duration),
             1.0 / n_particles);
  r.pressure = ratio_estimate(
      intervals_, ranges,
      [area](const IntervalSums& s) {
        return (s.thermal_energy_integral + 0.5 * s.sum_virial) / area;
      },
      duration);
  r.compressibility =
      scaled(ratio_estimate(
                 intervals_, ranges, [](const IntervalSums& s) { return s.sum_virial; },
                 [](const IntervalSums& s) { return s.thermal_energy_integral; }),
             0.5, 1.0);
  r.restitution = ratio_estimate(
      intervals_, ranges, [](const IntervalSums& s) { return s.sum_restitution_approach_speed; },
      [](const IntervalSums& s) { return s.sum_approach_speed; });
  r.g = block_estimate(total, blocks, [&f](const IntervalSums& s) { return f.g(s); });
  r.g_approach =
      scaled(ratio_estimate(
                 intervals_, ranges, [](const IntervalSums& s) { return s.sum_approach_speed; },
                 [](const IntervalSums& s) { return s.thermal_energy_integral; }),
             system_.mass * system_.diameter / 4.0);
  r.collision_frequency =
      scaled(ratio_estimate(
                 intervals_, ranges, [](const IntervalSums& s) { return s.collisions; }, duration),
             2.0 / n_particles);
  r.g_frequency =
      block_estimate(total, blocks, [&f](const IntervalSums& s) { return f.g_frequency(s); });
  std::size_t shortest_block = intervals_.size();
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const std::size_t length = ranges[b].end - ranges[b].begin;
    shortest_block = std::min(shortest_block, length);
    r.blocks.push_back(PressureBlock{length, blocks[b].duration, f.temperature(blocks[b]),
                                     f.compressibility(blocks[b]), f.restitution(blocks[b]),
                                     f.g(blocks[b]), f.collision_frequency(blocks[b])});
  }
  check_convergence(blocks, shortest_block, r);
  return r;
}

void PressureEstimator::check_convergence(const std::vector<IntervalSums>& blocks,
                                          std::size_t length, PressureResult& r) const {
  const PressureFormulas f{system_};
  const std::size_t n = intervals_.size();
  const auto g = [&f](const IntervalSums& s) { return f.g(s); };
  const auto temperature = [&f](const IntervalSums& s) { return f.temperature(s); };
  // Both sides of the criterion as the spread of per-block values of the quantity (for the
  // ratios the reported error centres the spread on the window's ratio instead, which differs
  // from this to second order).
  const auto check = [&](const char* name, double mean, auto quantity) {
    if (!converged(spread_error(blocks, quantity), length,
                   base_error(intervals_, series_, quantity), n, mean)) {
      r.unconverged.emplace_back(name);
    }
  };
  check("T", r.temperature.mean, temperature);
  check("P", r.pressure.mean, [&f](const IntervalSums& s) { return f.pressure(s); });
  check("Z", r.compressibility.mean, [&f](const IntervalSums& s) { return f.compressibility(s); });
  check("e_eff", r.restitution.mean, [&f](const IntervalSums& s) { return f.restitution(s); });
  check("G", r.g.mean, g);
  check("G_u", r.g_approach.mean, [&f](const IntervalSums& s) { return f.g_approach(s); });
  check("omega", r.collision_frequency.mean,
        [&f](const IntervalSums& s) { return f.collision_frequency(s); });
  check("G_omega", r.g_frequency.mean, [&f](const IntervalSums& s) { return f.g_frequency(s); });

  const auto g_base = base_error(intervals_, series_, g);
  const auto t_base = base_error(intervals_, series_, temperature);
  for (std::size_t level = 1; level_fits(series_, level); level *= 2) {
    const std::vector<IntervalSums> sums = sums_of_length(intervals_, series_, level);
    BlockingLevel b;
    b.length = level;
    b.blocks = sums.size();
    b.duration = r.duration / static_cast<double>(n) * static_cast<double>(level);
    b.g_error = spread_error(sums, g);
    b.temperature_error = spread_error(sums, temperature);
    b.g_converged = converged(b.g_error, level, g_base, n, r.g.mean);
    b.temperature_converged = converged(b.temperature_error, level, t_base, n, r.temperature.mean);
    r.blocking.push_back(b);
  }
}

TransientDetection detect_transient(std::span<const double> thermal_energy_integral,
                                    std::span<const double> duration, double threshold,
                                    double trend_threshold) {
  constexpr std::size_t steps = 20;   // candidate starts at multiples of 1/20 of the series
  constexpr std::size_t tested = 10;  // ... up to half of it
  constexpr std::size_t blocks = 20;  // 18 successive differences estimate the spread
  const std::size_t count = thermal_energy_integral.size();
  if (duration.size() != count) {
    throw std::invalid_argument("transient detection: series differ in length");
  }
  if (count < 2 * blocks) {
    throw std::invalid_argument("transient detection needs at least " + std::to_string(2 * blocks) +
                                " intervals, found " + std::to_string(count) +
                                "; give --skip TIME instead");
  }
  TransientDetection detection;
  double statistic = 0.0;
  double trend = 0.0;
  for (std::size_t step = 0; step <= tested; ++step) {
    const std::size_t start = step * count / steps;
    const std::size_t length = (count - start) / blocks;
    std::vector<double> temperature(blocks);
    for (std::size_t b = 0; b < blocks; ++b) {
      double energy = 0.0;
      double time = 0.0;
      for (std::size_t k = start + b * length; k < start + (b + 1) * length; ++k) {
        energy += thermal_energy_integral[k];
        time += duration[k];
      }
      temperature[b] = energy / time;
    }
    // The spread of one block comes from the mean squared successive difference of the blocks
    // after the first (von Neumann): unbiased for independent blocks and, unlike the plain
    // variance, hardly inflated by a smooth drift, which would otherwise hide itself. A floor of
    // 1e-12 relative keeps an exactly constant temperature (elastic, undriven) drift-free.
    const MeanError rest =
        block_average(std::span<const double>(temperature).subspan(1), blocks - 1);
    double squared_steps = 0.0;
    for (std::size_t b = 2; b < blocks; ++b) {
      squared_steps +=
          (temperature[b] - temperature[b - 1]) * (temperature[b] - temperature[b - 1]);
    }
    const double variance = squared_steps / (2.0 * static_cast<double>(blocks - 2));
    const double error =
        std::max(std::sqrt(variance * (1.0 + 1.0 / static_cast<double>(blocks - 1))),
                 1e-12 * std::abs(rest.mean));
    statistic = std::abs(temperature[0] - rest.mean) / error;
    // A slow rise over the whole window (the largest boxes' shear flows build up for hundreds
    // of sigma/v0) moves the first block little against the rest; a straight line through all
    // the block means sees it: its slope against the slope's error from the same block spread.
    const double centre = 0.5 * static_cast<double>(blocks - 1);
    double sxx = 0.0;
    double sxy = 0.0;
    for (std::size_t b = 0; b < blocks; ++b) {
      const double x = static_cast<double>(b) - centre;
      sxx += x * x;
      sxy += x * temperature[b];
    }
    const double slope_error =
        std::max(std::sqrt(variance / sxx), 1e-12 * std::abs(rest.mean) / std::sqrt(sxx));
    trend = std::abs(sxy / sxx) / slope_error;
    ++detection.candidates_tested;
    if (statistic <= threshold && trend <= trend_threshold) {
      detection.first_interval = start;
      detection.drift_statistic = statistic;
      detection.trend_statistic = trend;
      return detection;
    }
  }
  throw std::runtime_error(
      "no steady state: the temperature still drifts after discarding half of the run (first "
      "block " +
      detail::number_text(statistic) + " standard errors from the rest, trend over the window " +
      detail::number_text(trend) + " standard errors); give --skip TIME");
}

}  // namespace gran::analysis
