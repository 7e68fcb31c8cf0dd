#include "gran/analysis/structure_factor.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "fourier_sums.hpp"
#include "number_text.hpp"
#include "structure_factor_wave_vectors.hpp"

namespace gran::analysis {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

void add_into(StructureSums& into, const StructureSums& from) {
  for (std::size_t b = 0; b < into.bins(); ++b) {
    into.par[b] += from.par[b];
    into.perp[b] += from.perp[b];
    into.wave_vectors[b] += from.wave_vectors[b];
    into.k_sum[b] += from.k_sum[b];
  }
}

}  // namespace

namespace detail {

void check_structure_input(const Eigen::Vector2d& box, std::size_t positions,
                           std::size_t velocities, double dk, double k_max) {
  if (!(box.x() > 0.0) || !(box.y() > 0.0) || !box.allFinite()) {
    throw std::invalid_argument("structure factor: expected a positive box, found " +
                                number_text(box.x()) + " x " + number_text(box.y()));
  }
  if (positions == 0) throw std::invalid_argument("structure factor: the frame has no particles");
  if (velocities != positions) {
    throw std::invalid_argument("structure factor: the frame has " + std::to_string(velocities) +
                                " velocities for " + std::to_string(positions) + " particles");
  }
  if (!(dk > 0.0) || !(k_max > 0.0)) {
    throw std::invalid_argument("structure factor: dk and k_max must be positive");
  }
  // The rows of wave vectors, k_max L / 2 pi along each edge, are listed (HalfPlane) before
  // either method's own bounds apply: a huge box is refused here, before any allocation.
  const double rows = k_max / (2.0 * std::numbers::pi) * std::max(box.x(), box.y());
  if (rows > 1e6) {
    throw std::invalid_argument("--kmax: " + number_text(k_max) + " needs " + number_text(rows) +
                                " rows of wave vectors (at most 1e6) in a box of " +
                                number_text(box.x()) + " x " + number_text(box.y()) + " sigma");
  }
}

}  // namespace detail

namespace {

constexpr std::pair<StructureFactorMethod, std::string_view> method_names[] = {
    {StructureFactorMethod::automatic, "auto"},
    {StructureFactorMethod::direct, "direct"},
    {StructureFactorMethod::gridded, "gridded"}};

}  // namespace

StructureFactorMethod parse_structure_factor_method(const std::string& text) {
  return detail::parse_name<StructureFactorMethod>(method_names, text, "--method");
}

std::string to_string(StructureFactorMethod method) {
  return detail::name_of<StructureFactorMethod>(method_names, method);
}

double default_dk(const Eigen::Vector2d& box) {
  return 2.0 * std::numbers::pi / std::min(box.x(), box.y());
}

std::size_t structure_bins(double dk, double k_max) {
  return static_cast<std::size_t>(std::ceil(k_max / dk - 1e-9));
}

StructureSums structure_sums_direct(const Eigen::Vector2d& box,
                                    std::span<const Eigen::Vector2d> position,
                                    std::span<const Eigen::Vector2d> velocity, double dk,
                                    double k_max, const ParticleProgress& report) {
  detail::check_structure_input(box, position.size(), velocity.size(), dk, k_max);
  const detail::HalfPlane plane(box, k_max);
  // Accumulators row by row: row ny holds nx = -nx_max .. nx_max (row 0 uses its right half).
  const auto width = static_cast<std::size_t>(2 * plane.nx_max + 1);
  const auto rows = static_cast<std::size_t>(plane.ny_max + 1);
  std::vector<double> xr(width * rows), xi(width * rows), yr(width * rows), yi(width * rows);
  std::vector<double> ex_re, ex_im, ey_re, ey_im;
  std::vector<double> row_re(width), row_im(width);  // e^{i nx qx x}, nx = -nx_max .. nx_max
  const auto half = static_cast<std::size_t>(plane.nx_max);
  for (std::size_t j = 0; j < position.size(); ++j) {
    if (report && j % 64 == 0) report(j, position.size());
    detail::powers(plane.qx, position[j].x(), half + 1, ex_re, ex_im);
    detail::powers(plane.qy, position[j].y(), rows, ey_re, ey_im);
    for (std::size_t n = 0; n <= half; ++n) {
      row_re[half + n] = ex_re[n];
      row_im[half + n] = ex_im[n];
      row_re[half - n] = ex_re[n];
      row_im[half - n] = -ex_im[n];
    }
    const double vx = velocity[j].x();
    const double vy = velocity[j].y();
    for (std::size_t ny = 0; ny < rows; ++ny) {
      const int last = plane.last_nx(static_cast<int>(ny));
      if (last < 0) continue;
      const auto lo =
          static_cast<std::size_t>(static_cast<int>(half) + plane.first_nx(static_cast<int>(ny)));
      const auto hi = half + static_cast<std::size_t>(last);
      const double cr = ey_re[ny];
      const double ci = ey_im[ny];
      double* axr = xr.data() + ny * width;
      double* axi = xi.data() + ny * width;
      double* ayr = yr.data() + ny * width;
      double* ayi = yi.data() + ny * width;
      for (std::size_t n = lo; n <= hi; ++n) {
        const double er = row_re[n] * cr - row_im[n] * ci;
        const double ei = row_re[n] * ci + row_im[n] * cr;
        axr[n] += vx * er;
        axi[n] += vx * ei;
        ayr[n] += vy * er;
        ayi[n] += vy * ei;
      }
    }
  }
  StructureSums sums(structure_bins(dk, k_max));
  const detail::Binner binner{1.0 / dk, 1.0 / static_cast<double>(position.size()), &sums};
  for (int ny = 0; ny <= plane.ny_max; ++ny) {
    for (int nx = plane.first_nx(ny); nx <= plane.last_nx(ny); ++nx) {
      const std::size_t at =
          static_cast<std::size_t>(ny) * width + static_cast<std::size_t>(nx + plane.nx_max);
      binner.add(nx * plane.qx, ny * plane.qy, xr[at], xi[at], yr[at], yi[at]);
    }
  }
  return sums;
}

StructureSums structure_sums(const Eigen::Vector2d& box, std::span<const Eigen::Vector2d> position,
                             std::span<const Eigen::Vector2d> velocity,
                             const StructureFactorConfig& params) {
  StructureFactorConfig p = params;
  if (p.dk == 0.0) p.dk = default_dk(box);
  StructureFactor sf(p);
  sf.accumulate(box, position, velocity);
  return sf.per_frame().front();
}

StructureFactor::StructureFactor(const StructureFactorConfig& params)
    : params_(params), gridded_(params.oversampling, params.window_width) {
  if (!(params_.dk > 0.0) || !std::isfinite(params_.dk)) {
    throw std::invalid_argument("--dk: expected a positive bin width, found " +
                                detail::number_text(params_.dk));
  }
  if (!(params_.k_max > 0.0) || !std::isfinite(params_.k_max)) {
    throw std::invalid_argument("--kmax: expected a positive wave number, found " +
                                detail::number_text(params_.k_max));
  }
  if (params_.k_max / params_.dk > 1e6) {
    throw std::invalid_argument("--dk: " + detail::number_text(params_.dk) +
                                " makes more than 1e6 bins up to " +
                                detail::number_text(params_.k_max));
  }
  if (!(params_.direct_up_to >= 0.0)) {
    throw std::invalid_argument("structure factor: direct_up_to must be >= 0, found " +
                                detail::number_text(params_.direct_up_to));
  }
  bins_ = structure_bins(params_.dk, params_.k_max);
}

double StructureFactor::bin_lower(std::size_t bin) const {
  return static_cast<double>(bin) * params_.dk;
}

double StructureFactor::bin_upper(std::size_t bin) const {
  return std::min(params_.k_max, static_cast<double>(bin + 1) * params_.dk);
}

void StructureFactor::accumulate(const formats::Frame& frame) {
  if (frame.velocity.empty()) {
    throw std::invalid_argument("structure factor: the frame has no velocities");
  }
  accumulate(frame.box, frame.position, frame.velocity);
}

void StructureFactor::accumulate(const Eigen::Vector2d& box,
                                 std::span<const Eigen::Vector2d> position,
                                 std::span<const Eigen::Vector2d> velocity) {
  detail::check_structure_input(box, position.size(), velocity.size(), params_.dk, params_.k_max);
  bool direct = params_.method == StructureFactorMethod::direct;
  if (params_.method == StructureFactorMethod::automatic) {
    const detail::HalfPlane plane(box, params_.k_max);
    direct = static_cast<double>(position.size()) * static_cast<double>(plane.count) <=
             params_.direct_up_to;
  }
  std::vector<Eigen::Vector2d> v;
  const double temperature = detail::prepare_velocities(velocity, params_.lab_frame, v);
  if (direct) {
    per_frame_.push_back(
        structure_sums_direct(box, position, v, params_.dk, params_.k_max, report_));
    method_used_ = "direct";
  } else {
    per_frame_.push_back(gridded_.compute(box, position, v, params_.dk, params_.k_max));
    method_used_ = "gridded";
    grid_size_ = gridded_.grid_size();
  }
  temperatures_.push_back(temperature);
  if (series_.empty()) series_.push_back(0);
  ++series_.back();
}

void StructureFactor::append(const StructureFactor& other, Series how) {
  if (other.bins_ != bins_ || other.params_.dk != params_.dk ||
      other.params_.k_max != params_.k_max) {
    throw std::invalid_argument("structure factor: cannot append " + std::to_string(other.bins_) +
                                " bins of width " + detail::number_text(other.params_.dk) + " to " +
                                std::to_string(bins_) + " of width " +
                                detail::number_text(params_.dk));
  }
  per_frame_.insert(per_frame_.end(), other.per_frame_.begin(), other.per_frame_.end());
  temperatures_.insert(temperatures_.end(), other.temperatures_.begin(), other.temperatures_.end());
  join_series(series_, other.series_, how);
  if (!other.method_used_.empty()) method_used_ = other.method_used_;
  if (other.grid_size_ != Eigen::Vector2i::Zero()) grid_size_ = other.grid_size_;
}

ComputeState StructureFactor::state() const {
  ComputeState s;
  s.series = series_;
  StateArray par{"par", bins_, {}};
  StateArray perp{"perp", bins_, {}};
  StateArray wave_vectors{"wave_vectors", bins_, {}};
  StateArray k_sum{"k_sum", bins_, {}};
  for (const StructureSums& f : per_frame_) {
    par.values.insert(par.values.end(), f.par.begin(), f.par.end());
    perp.values.insert(perp.values.end(), f.perp.begin(), f.perp.end());
    wave_vectors.values.insert(wave_vectors.values.end(), f.wave_vectors.begin(),
                               f.wave_vectors.end());
    k_sum.values.insert(k_sum.values.end(), f.k_sum.begin(), f.k_sum.end());
  }
  s.arrays = {std::move(par), std::move(perp), std::move(wave_vectors), std::move(k_sum),
              StateArray{"temperature", 1, temperatures_}};
  s.attributes = {{"method_used", method_used_},
                  {"grid_x", static_cast<std::int64_t>(grid_size_.x())},
                  {"grid_y", static_cast<std::int64_t>(grid_size_.y())}};
  return s;
}

void StructureFactor::restore(const ComputeState& state) {
  const std::array arrays{&state.array("par", bins_).values, &state.array("perp", bins_).values,
                          &state.array("wave_vectors", bins_).values,
                          &state.array("k_sum", bins_).values};
  reset();
  for (std::size_t f = 0; f < state.samples(); ++f) {
    StructureSums sums(bins_);
    const std::array into{&sums.par, &sums.perp, &sums.wave_vectors, &sums.k_sum};
    for (std::size_t a = 0; a < arrays.size(); ++a) {
      const auto from = arrays[a]->begin() + static_cast<std::ptrdiff_t>(f * bins_);
      std::copy(from, from + static_cast<std::ptrdiff_t>(bins_), into[a]->begin());
    }
    per_frame_.push_back(std::move(sums));
  }
  temperatures_ = state.array("temperature", 1).values;
  series_ = state.series;
  method_used_ = state.text("method_used");
  grid_size_ = {static_cast<int>(state.number("grid_x")), static_cast<int>(state.number("grid_y"))};
}

void StructureFactor::reset() {
  per_frame_.clear();
  temperatures_.clear();
  series_.clear();
  method_used_.clear();
  grid_size_ = Eigen::Vector2i::Zero();
}

Eigen::Vector2i StructureFactor::grid_size() const {
  return grid_size_;
}

StructureFactorResult StructureFactor::result(std::size_t blocks) const {
  if (per_frame_.empty()) throw std::invalid_argument("structure factor: no frame accumulated");
  const std::size_t nframes = per_frame_.size();
  blocks = std::clamp<std::size_t>(blocks, 1, *std::min_element(series_.begin(), series_.end()));
  const std::vector<BlockRange> ranges = blocks_within(series_, blocks);
  const bool has_error = ranges.size() >= 2;
  StructureFactorResult out;
  out.blocks = blocks;
  out.frames = nframes;
  StructureSums total(bins_);
  for (const auto& f : per_frame_) add_into(total, f);
  std::vector<double> counts(nframes), par(nframes), perp(nframes), par_t(nframes), perp_t(nframes);
  for (std::size_t b = 0; b < bins_; ++b) {
    out.k_lower.push_back(bin_lower(b));
    out.k_upper.push_back(bin_upper(b));
    const double count = total.wave_vectors[b];
    out.k.push_back(count > 0.0 ? total.k_sum[b] / count : nan);
    out.wave_vectors.push_back(count / static_cast<double>(nframes));
    for (std::size_t f = 0; f < nframes; ++f) {
      const StructureSums& s = per_frame_[f];
      const double t = temperatures_[f];
      counts[f] = s.wave_vectors[b];
      par[f] = s.par[b];
      perp[f] = s.perp[b];
      par_t[f] = t > 0.0 ? s.par[b] / t : nan;
      perp_t[f] = t > 0.0 ? s.perp[b] / t : nan;
    }
    const auto ratio = [&](const std::vector<double>& num) {
      if (!(count > 0.0)) return MeanError{nan, nan, blocks};
      // The central value uses every frame; block_ratio drops a tail shorter than a block.
      MeanError me = block_ratio(num, counts, ranges);
      double sum = 0.0;
      for (double x : num) sum += x;
      me.mean = sum / count;
      if (!has_error) me.error = nan;
      return me;
    };
    out.s_par.push_back(ratio(par));
    out.s_perp.push_back(ratio(perp));
    out.s_par_over_T.push_back(ratio(par_t));
    out.s_perp_over_T.push_back(ratio(perp_t));
  }
  const std::vector<double> ones(nframes, 1.0);
  out.temperature = block_ratio(temperatures_, ones, ranges);
  double t_all = 0.0;
  for (double t : temperatures_) t_all += t;
  out.temperature.mean = t_all / static_cast<double>(nframes);
  if (!has_error) out.temperature.error = nan;
  return out;
}

StructureFactorResult without_empty_bins(const StructureFactorResult& r) {
  StructureFactorResult out;
  out.temperature = r.temperature;
  out.blocks = r.blocks;
  out.frames = r.frames;
  for (std::size_t b = 0; b < r.k.size(); ++b) {
    if (!(r.wave_vectors[b] > 0.0)) continue;
    out.k.push_back(r.k[b]);
    out.k_lower.push_back(r.k_lower[b]);
    out.k_upper.push_back(r.k_upper[b]);
    out.wave_vectors.push_back(r.wave_vectors[b]);
    out.s_par.push_back(r.s_par[b]);
    out.s_perp.push_back(r.s_perp[b]);
    out.s_par_over_T.push_back(r.s_par_over_T[b]);
    out.s_perp_over_T.push_back(r.s_perp_over_T[b]);
  }
  return out;
}

}  // namespace gran::analysis
