// gran._gran.StructureFactor over analysis::StructureFactor: arrays in, the result columns of
// StructureFactor::result out.

#include <pybind11/stl.h>

#include <numbers>
#include <optional>
#include <stdexcept>

#include "bindings.hpp"
#include "frame_fed_kernel.hpp"
#include "gran/analysis/block_average.hpp"
#include "gran/analysis/structure_factor.hpp"
#include "numpy_views.hpp"

namespace gran::python {
namespace {

using StructureConfig = analysis::StructureFactorConfig;

const std::vector<std::pair<std::string, std::string>> structure_keywords{
    {"--dk", "dk"}, {"--kmax", "kmax"}, {"--method", "method"}};

class Structure {
 public:
  Structure(std::optional<double> dk, double k_max, const std::string& method, bool lab_frame,
            std::size_t blocks)
      : dk_(dk), method_(method), sf_("StructureFactor", blocks) {
    if (blocks < 1) throw py::value_error("blocks: expected at least 1, found 0");
    config_.k_max = k_max;
    config_.lab_frame = lab_frame;
    try {
      config_.method = analysis::parse_structure_factor_method(method);
      // Checks k_max (and dk if given) before any box; an unset dk waits for the first frame.
      config_.dk = dk.value_or(k_max > 0.0 ? k_max : 1.0);
      analysis::StructureFactor check(config_);
    } catch (const std::invalid_argument& e) {
      throw py::value_error(keyword_message(e.what(), structure_keywords));
    }
  }

  void compute(const py::handle& box, const py::handle& positions, const py::handle& velocities) {
    const Eigen::Vector2d edges = box_from(box, "box");
    const FrameArrays frame = frame_arrays(edges, positions, velocities);
    if (frame.positions.size() == 0) {
      throw py::value_error("positions: expected at least one particle, found 0");
    }
    try {
      if (!sf_.built()) config_.dk = dk_.value_or(analysis::default_dk(edges));
      analysis::StructureFactor& kernel = sf_.build_once(config_);
      result_.reset();
      py::gil_scoped_release release;
      count_gil_state();
      kernel.accumulate(edges, frame.positions.view(), frame.velocities.view());
    } catch (const std::invalid_argument& e) {
      throw py::value_error(keyword_message(e.what(), structure_keywords));
    }
  }

  void reset() {
    sf_.reset();
    result_.reset();
  }
  /// The same parameters without frames; join() adds its frames after this one's.
  [[nodiscard]] Structure empty_like() const {
    return Structure(dk(), config_.k_max, method_, config_.lab_frame, sf_.requested_blocks());
  }
  void join(Structure& later) {
    if (!sf_.built()) config_ = later.config_;  // the parameters its kernel was built with
    sf_.join(later.sf_);
    result_.reset();
  }
  /// The kernel's result without its empty bins, as gran-analyze structure writes it.
  [[nodiscard]] const analysis::StructureFactorResult& result() {
    if (!result_) result_ = analysis::without_empty_bins(sf_.result());
    return *result_;
  }

  /// Mean and block-average error of the per-frame temperatures, m v0^2 (as the CLI's table).
  [[nodiscard]] analysis::MeanError temperature() { return result().temperature; }

  [[nodiscard]] std::size_t frames() const { return sf_.frames(); }
  [[nodiscard]] const StructureConfig& config() const { return config_; }
  [[nodiscard]] std::optional<double> dk() const {
    return sf_.built() ? std::optional<double>(config_.dk) : dk_;
  }
  [[nodiscard]] std::size_t blocks() const {
    return std::min(sf_.requested_blocks(), std::max<std::size_t>(frames(), 1));
  }
  [[nodiscard]] const analysis::StructureFactor* kernel() const { return sf_.get(); }

 private:
  StructureConfig config_;
  std::optional<double> dk_;
  std::string method_;
  FrameFedKernel<analysis::StructureFactor> sf_;
  std::optional<analysis::StructureFactorResult> result_;  ///< until the next frame or reset
};

std::vector<double> means(const std::vector<analysis::MeanError>& values) {
  std::vector<double> out;
  for (const analysis::MeanError& v : values) out.push_back(v.mean);
  return out;
}

std::vector<double> errors(const std::vector<analysis::MeanError>& values) {
  std::vector<double> out;
  for (const analysis::MeanError& v : values) out.push_back(v.error);
  return out;
}

}  // namespace

void bind_structure_factor(py::module_& m) {
  using Result = analysis::StructureFactorResult;
  const ResultColumn<Result> columns[] = {
      {"k", &Result::k,
       "Mean |k| of each bin's wave vectors, 1/sigma. Bins without a wave vector of the box "
       "are left out (as in gran-analyze structure's result)."},
      {"k_lower", &Result::k_lower, "Bin lower edges (inclusive), 1/sigma."},
      {"k_upper", &Result::k_upper, "Bin upper edges (exclusive), 1/sigma."},
      {"wave_vectors", &Result::wave_vectors,
       "Wave vectors per frame in each bin, k and -k counted separately."},
  };
  struct Estimate {
    const char* name;
    std::vector<analysis::MeanError> Result::*member;
    const char* doc;
    const char* error_doc;
  };
  const Estimate estimates[] = {
      {"s_par", &Result::s_par,
       "S_par(k) = (1/N) |sum_j (v_j . k/|k|) exp(i k . r_j)|^2, bin mean over wave vectors and "
       "frames, v0^2 (T for independent velocities).",
       "Standard error of s_par, v0^2."},
      {"s_perp", &Result::s_perp, "S_perp(k), the same with the velocity component across k, v0^2.",
       "Standard error of s_perp, v0^2."},
      {"s_par_over_T", &Result::s_par_over_T,
       "s_par with each frame's S divided by that frame's temperature, dimensionless (1 for "
       "independent velocities).",
       "Standard error of s_par_over_T, dimensionless."},
      {"s_perp_over_T", &Result::s_perp_over_T,
       "s_perp divided frame by frame by T, dimensionless.",
       "Standard error of s_perp_over_T, dimensionless."},
  };
  py::class_<Structure> cls(
      m, "StructureFactor",
      R"(Longitudinal and transverse velocity structure factors of a 2D system.

    S_a(k) = (1/N) < |sum_j v_j^a exp(i k . r_j)|^2 >,   a = par: v . k/|k|,  a = perp: v . p

with p = k/|k| rotated by 90 degrees, for the wave vectors of the periodic box
k = 2 pi (nx / Lx, ny / Ly), integer nx, ny, k != 0, binned in |k|: bin b holds
b dk <= |k| < (b+1) dk, the last bin clipped at kmax. k and -k are both counted.

A compute object in the manner of freud: compute() adds one frame, the result properties
(read-only numpy arrays, one entry per bin) are formed from every frame added so far, and
reset() starts again. Values are sums of S over all frames and wave vectors of a bin divided
by their number; the *_error properties are standard errors from `blocks` blocks of
consecutive frames (block_ratio; NaN below two blocks or in an empty bin).

Parameters
----------
dk : float or None
    Bin width, 1/sigma (> 0). None: 2 pi / min(Lx, Ly) of the first frame computed, which
    puts every integer |n| of a square box on a bin edge.
kmax : float
    Upper edge of the last bin (exclusive), 1/sigma (gran-analyze structure --kmax). Default
    2 pi (one particle diameter).
method : {"auto", "direct", "gridded"}
    "direct": the sums as written, O(N x wave vectors), exact. "gridded": velocities spread
    onto an oversampled grid with a deconvolved window and one FFT per component; agrees
    with the direct sum within 1e-3 relative up to k = 2 pi. "auto": direct while N x (wave
    vectors in the half plane) <= 4e7, gridded beyond.
lab_frame : bool
    False (default): velocities relative to each frame's mean velocity. True: as given.
blocks : int
    Blocks of consecutive frames for the error bars (default 10); fewer when fewer frames
    were computed.

Units: lengths sigma, wave numbers 1/sigma, velocities v0, temperature m v0^2 (m = 1).
)");
  cls.def(py::init<std::optional<double>, double, const std::string&, bool, std::size_t>(),
          py::arg("dk") = py::none(), py::arg("kmax") = 2.0 * std::numbers::pi,
          py::arg("method") = "auto", py::arg("lab_frame") = false, py::arg("blocks") = 10)
      .def(
          "compute",
          [](py::object self, const py::handle& box, const py::handle& positions,
             const py::handle& velocities) {
            self.cast<Structure&>().compute(box, positions, velocities);
            return self;
          },
          py::arg("box"), py::arg("positions"), py::arg("velocities"), R"(Add one frame.

Parameters
----------
box : float or array_like
    L (square box), [Lx, Ly] or [Lx, Ly, Lz] (Lz ignored): periodic box edges, sigma.
positions : array_like, N x 2 or N x 3
    Positions, sigma (z dropped; any periodic image). float32 or float64, any memory order;
    a C-contiguous float64 N x 2 array is read in place, without a copy.
velocities : array_like, N x 2 or N x 3
    Lab-frame velocities, v0 (z dropped), one row per position.

Raises ValueError naming the argument for a wrong shape, a non-finite value, no particles,
a row count that differs from positions, a box that cannot hold N disks of diameter 1 sigma, a position more than
1e9 box lengths outside the box or a speed above 1e150 v0 (the trajectory reader's checks), or a kmax the gridded
method cannot reach in this box; TypeError for positions or velocities of another dtype than float32 or float64. The computation releases the GIL. Returns self.
)")
      .def("reset", &Structure::reset, "Forget every frame computed so far.")
      .def("_empty_like", &Structure::empty_like)
      .def("_join", &Structure::join)
      .def_property_readonly("n_frames", &Structure::frames, "Frames computed so far.")
      .def_property_readonly("dk", &Structure::dk,
                             "Bin width, 1/sigma (None until the first frame when it defaults "
                             "to 2 pi / min(Lx, Ly)).")
      .def_property_readonly(
          "kmax", [](const Structure& s) { return s.config().k_max; },
          "Upper edge of the last bin, 1/sigma.")
      .def_property_readonly(
          "method", [](const Structure& s) { return analysis::to_string(s.config().method); },
          "The method requested: 'auto', 'direct' or 'gridded'.")
      .def_property_readonly(
          "lab_frame", [](const Structure& s) { return s.config().lab_frame; },
          "Whether velocities are used as given (True) or relative to the frame mean.")
      .def_property_readonly(
          "method_used",
          [](const Structure& s) { return s.kernel() ? s.kernel()->method_used() : ""; },
          "Method used for the last frame: 'direct' or 'gridded'.")
      .def_property_readonly("blocks", &Structure::blocks,
                             "Blocks behind the error bars: min(blocks requested, n_frames).")
      .def_property_readonly(
          "temperature", [](Structure& s) { return s.temperature().mean; },
          "Mean over frames of T = (1/2N) sum |v - V|^2 (V: the frame's mean velocity), "
          "m v0^2.")
      .def_property_readonly(
          "temperature_error", [](Structure& s) { return s.temperature().error; },
          "Standard error of temperature (block average), m v0^2.");
  def_result_columns<Structure, Result>(cls, columns);
  for (const Estimate& e : estimates) {
    cls.def_property_readonly(
        e.name,
        [member = e.member](Structure& self) { return read_only(means(self.result().*member)); },
        e.doc);
    cls.def_property_readonly(
        (std::string(e.name) + "_error").c_str(),
        [member = e.member](Structure& self) { return read_only(errors(self.result().*member)); },
        e.error_doc);
  }
}

}  // namespace gran::python
