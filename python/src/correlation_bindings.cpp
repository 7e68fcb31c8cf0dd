// gran._gran.VelocityCorrelation over analysis::VelocityCorrelation: arrays in, the result
// columns of gran-analyze corr (VelocityCorrelation::result) out.

#include <pybind11/stl.h>

#include <chrono>
#include <optional>
#include <stdexcept>

#include "bindings.hpp"
#include "frame_fed_kernel.hpp"
#include "gran/analysis/velocity_correlation.hpp"
#include "numpy_views.hpp"

namespace gran::python {
namespace {

const std::vector<std::pair<std::string, std::string>> correlation_keywords{
    {"--dr", "dr"}, {"--rmax", "rmax"}, {"--method", "method"}, {"--blocks", "blocks"}};

class Correlation {
 public:
  Correlation(double dr, std::optional<double> r_max, const std::string& method, bool lab_frame,
              std::size_t blocks)
      : r_max_(r_max), method_(method), corr_("VelocityCorrelation", blocks) {
    if (blocks < 1) throw py::value_error("blocks: expected at least 1, found 0");
    params_.dr = dr;
    params_.lab_frame = lab_frame;
    try {
      params_.method = analysis::parse_correlation_method(method);
      params_.r_max = r_max.value_or(dr);  // checks dr now even when r_max waits for a box
      analysis::VelocityCorrelation check(params_);
    } catch (const std::invalid_argument& e) {
      throw py::value_error(keyword_message(e.what(), correlation_keywords));
    }
  }

  void compute(const py::handle& box, const py::handle& positions, const py::handle& velocities) {
    const Eigen::Vector2d edges = box_from(box, "box");
    const FrameArrays frame = frame_arrays(edges, positions, velocities);
    try {
      if (!corr_.built()) params_.r_max = r_max_.value_or(0.5 * edges.minCoeff());
      analysis::VelocityCorrelation& kernel = corr_.build_once(params_);
      py::gil_scoped_release release;
      count_gil_state();
      const auto start = std::chrono::steady_clock::now();
      kernel.accumulate(
          analysis::FrameView(edges, frame.positions.view(), frame.velocities.view()));
      debug_counters().last_kernel_seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    } catch (const std::invalid_argument& e) {
      throw py::value_error(keyword_message(e.what(), correlation_keywords));
    }
  }

  void reset() { corr_.reset(); }
  /// The same parameters without frames; join() adds its frames after this one's.
  [[nodiscard]] Correlation empty_like() const {
    return Correlation(params_.dr, r_max(), method_, params_.lab_frame, blocks());
  }
  void join(Correlation& later) {
    if (!corr_.built()) params_ = later.params_;  // the parameters its kernel was built with
    corr_.join(later.corr_);
  }
  [[nodiscard]] const analysis::CorrelationResult& result() { return corr_.result(); }
  [[nodiscard]] std::size_t frames() const { return corr_.frames(); }
  [[nodiscard]] const analysis::VelocityCorrelationConfig& params() const { return params_; }
  [[nodiscard]] std::optional<double> r_max() const {
    return corr_.built() ? std::optional<double>(params_.r_max) : r_max_;
  }
  [[nodiscard]] std::size_t blocks() const { return corr_.requested_blocks(); }
  [[nodiscard]] const analysis::VelocityCorrelation* kernel() const { return corr_.get(); }

 private:
  analysis::VelocityCorrelationConfig params_;
  std::optional<double> r_max_;
  std::string method_;
  FrameFedKernel<analysis::VelocityCorrelation> corr_;
};

/// The C++ kernel alone on one frame held as a formats::Frame (copied once, at construction):
/// the reference the binding's overhead is measured against.
class KernelTimer {
 public:
  KernelTimer(const Correlation& like, const py::handle& box, const py::handle& positions,
              const py::handle& velocities)
      : corr_(params_for(like, box_from(box, "box"))) {
    frame_.box = box_from(box, "box");
    const FrameArrays frame = frame_arrays(frame_.box, positions, velocities);
    frame_.position.assign(frame.positions.view().begin(), frame.positions.view().end());
    frame_.velocity.assign(frame.velocities.view().begin(), frame.velocities.view().end());
  }

  /// Seconds of one VelocityCorrelation::accumulate on the frame.
  double time() {
    py::gil_scoped_release release;
    const auto start = std::chrono::steady_clock::now();
    corr_.accumulate(frame_);
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }

 private:
  static analysis::VelocityCorrelationConfig params_for(const Correlation& like,
                                                        const Eigen::Vector2d& box) {
    analysis::VelocityCorrelationConfig params = like.params();
    params.r_max = like.r_max().value_or(0.5 * box.minCoeff());
    return params;
  }

  formats::Frame frame_;
  analysis::VelocityCorrelation corr_;
};

}  // namespace

void bind_correlation(py::module_& m) {
  using Result = analysis::CorrelationResult;
  const ResultColumn<Result> columns[] = {
      {"r", &Result::r, "Bin centres, sigma."},
      {"r_lower", &Result::r_lower, "Bin lower edges (inclusive), sigma."},
      {"r_upper", &Result::r_upper, "Bin upper edges (exclusive), sigma."},
      {"pairs", &Result::pairs,
       "Mean number of pairs per frame in each bin (fft bins: pairs placed by grid offset)."},
      {"par", &Result::par, "<v1par v2par>(r), v0^2 (NaN in a bin without pairs)."},
      {"par_error", &Result::par_error, "Standard error of par, v0^2."},
      {"perp", &Result::perp, "<v1perp v2perp>(r), v0^2."},
      {"perp_error", &Result::perp_error, "Standard error of perp, v0^2."},
      {"par_over_T", &Result::par_over_t,
       "par with each frame's products divided by that frame's temperature T, dimensionless "
       "(0 for independent velocities)."},
      {"par_over_T_error", &Result::par_over_t_error,
       "Standard error of par_over_T, dimensionless."},
      {"perp_over_T", &Result::perp_over_t, "perp divided frame by frame by T, dimensionless."},
      {"perp_over_T_error", &Result::perp_over_t_error,
       "Standard error of perp_over_T, dimensionless."},
  };
  py::class_<Correlation> cls(m, "VelocityCorrelation",
                              R"(Spatial velocity correlations of a 2D system (paper eqs. 2-3).

    <v1par v2par>(r)   = sum over pairs in the bin of (v1 . k)(v2 . k) / N_r
    <v1perp v2perp>(r) = sum over pairs in the bin of (v1 . p)(v2 . p) / N_r

with k the unit vector from particle 1 to particle 2 (minimum image in the periodic box),
p = k rotated by 90 degrees, N_r the number of pairs in the bin. Bins are
[b dr, (b+1) dr), the last one clipped at rmax. The same kernel as `gran-analyze corr`.

A compute object in the manner of freud: compute() adds one frame, the result properties
(read-only numpy arrays, one entry per bin) are formed from every frame added so far, and
reset() starts again. Values are ratios of sums over all frames; the *_error properties are
standard errors from `blocks` blocks of consecutive frames (block_ratio; NaN below two
blocks), exactly as in gran-analyze corr's result file.

Parameters
----------
dr : float
    Bin width, sigma (> 0). Default 0.5.
rmax : float or None
    Outer edge of the last bin, sigma (gran-analyze corr --rmax); at most half the shorter box
    edge. None: half the shorter box edge of the first frame computed.
method : {"auto", "exact", "fft"}
    "exact": every pair within rmax (cell lists). "fft": pairs placed by their offset on a
    grid of spacing h <= min(dr/2, 0.25) sigma, off their true separation by < sqrt(2) h.
    "auto": exact up to rmax = 10 sigma, beyond that exact below 6 sigma and fft above.
lab_frame : bool
    False (default): velocities relative to each frame's mean velocity. True: as given.
blocks : int
    Blocks of consecutive frames for the error bars (default 10, as gran-analyze corr
    --blocks); fewer when fewer frames were computed.

Units: lengths sigma, velocities v0, temperature m v0^2 (m = 1).
)");
  cls.def(py::init<double, std::optional<double>, const std::string&, bool, std::size_t>(),
          py::arg("dr") = 0.5, py::arg("rmax") = py::none(), py::arg("method") = "auto",
          py::arg("lab_frame") = false, py::arg("blocks") = 10)
      .def(
          "compute",
          [](py::object self, const py::handle& box, const py::handle& positions,
             const py::handle& velocities) {
            self.cast<Correlation&>().compute(box, positions, velocities);
            return self;
          },
          py::arg("box"), py::arg("positions"), py::arg("velocities"), R"(Add one frame.

Parameters
----------
box : float or array_like
    L (square box), [Lx, Ly] or [Lx, Ly, Lz] (Lz ignored): periodic box edges, sigma.
positions : array_like, N x 2 or N x 3
    Positions, sigma (z dropped; any position, wrapped into the box). float32 or float64, any
    memory order; a C-contiguous float64 N x 2 array is read in place, without a copy.
velocities : array_like, N x 2 or N x 3
    Lab-frame velocities, v0 (z dropped), one row per position.

Raises ValueError naming the argument for a wrong shape, a non-finite value, a row count
that differs from positions, a box that cannot hold N disks of diameter 1 sigma, a position more than
1e9 box lengths outside the box or a speed above 1e150 v0 (the trajectory reader's checks), or rmax above half the shorter box edge;
TypeError for positions or velocities of another dtype than float32 or float64. The computation releases the GIL. Returns self, so results can be read as vc.compute(...).par.
)")
      .def("reset", &Correlation::reset, "Forget every frame computed so far.")
      .def("_empty_like", &Correlation::empty_like)
      .def("_join", &Correlation::join)
      .def_property_readonly("n_frames", &Correlation::frames, "Frames computed so far.")
      .def_property_readonly(
          "dr", [](const Correlation& c) { return c.params().dr; }, "Bin width, sigma.")
      .def_property_readonly("rmax", &Correlation::r_max,
                             "Outer edge of the last bin, sigma (None until the first frame "
                             "when it defaults to half the box).")
      .def_property_readonly(
          "method", [](const Correlation& c) { return analysis::to_string(c.params().method); },
          "The method requested: 'auto', 'exact' or 'fft'.")
      .def_property_readonly(
          "lab_frame", [](const Correlation& c) { return c.params().lab_frame; },
          "Whether velocities are used as given (True) or relative to the frame mean.")
      .def_property_readonly(
          "method_used",
          [](const Correlation& c) { return c.kernel() ? c.kernel()->method_used() : ""; },
          "Methods used for the last frame: 'exact', 'fft' or 'exact+fft'.")
      .def_property_readonly(
          "grid_spacing_used",
          [](const Correlation& c) { return c.kernel() ? c.kernel()->grid_spacing_used() : 0.0; },
          "FFT grid spacing used for the last frame, sigma (0 if no FFT ran).")
      .def_property_readonly(
          "blocks", [](Correlation& c) { return c.result().blocks; },
          "Blocks behind the error bars: min(blocks requested, n_frames).")
      .def_property_readonly(
          "temperature", [](Correlation& c) { return c.result().temperature; },
          "Mean over frames of T = (1/2N) sum |v - V|^2 (V: the frame's mean velocity), "
          "m v0^2.")
      .def_property_readonly(
          "temperature_error", [](Correlation& c) { return c.result().temperature_error; },
          "Standard error of temperature (block average), m v0^2.");
  def_result_columns<Correlation, Result>(cls, columns);

  py::class_<KernelTimer>(m, "_CorrelationKernelTimer",
                          "Benchmark hook: the C++ kernel alone on one frame, with the "
                          "parameters of a VelocityCorrelation; time() gives seconds per frame.")
      .def(py::init<const Correlation&, const py::handle&, const py::handle&, const py::handle&>(),
           py::arg("like"), py::arg("box"), py::arg("positions"), py::arg("velocities"))
      .def("time", &KernelTimer::time);
}

}  // namespace gran::python
