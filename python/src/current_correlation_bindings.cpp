// gran._gran.CurrentCorrelation over analysis::CurrentCorrelation: arrays and frame times in,
// the per-shell correlations and viscosity fits of CurrentCorrelation::result out.

#include <pybind11/stl.h>

#include <optional>
#include <stdexcept>

#include "bindings.hpp"
#include "frame_fed_kernel.hpp"
#include "gran/analysis/centre_of_mass.hpp"
#include "gran/analysis/current_correlation.hpp"
#include "numpy_views.hpp"

namespace gran::python {
namespace {

using analysis::CurrentCorrelationResult;
using analysis::MeanError;

const std::vector<std::pair<std::string, std::string>> current_keywords{
    {"--wave-vectors", "wave_vectors"},
    {"--kmax", "kmax"},
    {"--max-lag", "max_lag"},
    {"--fit-until", "fit_until"}};

class Currents {
 public:
  Currents(std::optional<std::size_t> wave_vectors, std::optional<double> k_max,
           std::optional<double> max_lag, std::optional<double> fit_until, bool lab_frame,
           std::size_t blocks)
      : cc_("CurrentCorrelation", blocks) {
    if (blocks < 1) throw py::value_error("blocks: expected at least 1, found 0");
    if (wave_vectors && k_max) {
      throw py::value_error("wave_vectors, kmax: give one (as --kmax excludes --wave-vectors)");
    }
    config_.wave_vectors = wave_vectors.value_or(config_.wave_vectors);
    config_.k_max = k_max;
    config_.max_lag = max_lag;
    config_.fit_until = fit_until;
    config_.lab_frame = lab_frame;
    guarded([&] { analysis::CurrentCorrelation check(config_); });
  }

  void compute(const py::handle& box, const py::handle& positions, const py::handle& velocities,
               double time, const py::handle& centre) {
    const Eigen::Vector2d edges = box_from(box, "box");
    const FrameArrays frame = frame_arrays(edges, positions, velocities);
    if (frame.positions.size() == 0) {
      throw py::value_error("positions: expected at least one particle, found 0");
    }
    if (!centre.is_none() && config_.lab_frame) {
      throw py::value_error("centre: not used by a lab-frame correlation (lab_frame=True)");
    }
    if (centre.is_none() && !config_.lab_frame && !analysis::at_rest(frame.velocities.view())) {
      throw py::value_error(
          "centre: needed: the gas drifts (its mean velocity is not zero), and with velocities "
          "relative to the frame's mean the phases must follow its centre of mass, the mean of "
          "positions + images x L (compute_trajectory passes it); or lab_frame=True");
    }
    const std::optional<Eigen::Vector2d> point =
        centre.is_none() ? std::nullopt
                         : std::optional<Eigen::Vector2d>(displacement_from(centre, "centre"));
    guarded([&] {
      analysis::CurrentCorrelation& kernel = cc_.build_once(config_);
      py::gil_scoped_release release;
      count_gil_state();
      kernel.accumulate(edges, frame.positions.view(), frame.velocities.view(), time, point);
    });
  }

  void reset() { cc_.reset(); }
  const CurrentCorrelationResult& result() {
    const CurrentCorrelationResult* r = nullptr;
    guarded([&] { r = &cc_.result(); });
    return *r;
  }
  [[nodiscard]] std::size_t frames() const { return cc_.frames(); }
  [[nodiscard]] const analysis::CurrentCorrelationConfig& config() const { return config_; }

 private:
  /// Runs `f`, with a kernel message naming an option rewritten to name the keyword.
  template <class F>
  static void guarded(F&& f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      throw py::value_error(keyword_message(e.what(), current_keywords));
    }
  }

  analysis::CurrentCorrelationConfig config_;
  FrameFedKernel<analysis::CurrentCorrelation> cc_;
};

/// shells x lags arrays of the means or the errors.
py::array_t<double> grid(const std::vector<std::vector<MeanError>>& cells, bool error) {
  std::vector<double> flat;
  for (const auto& row : cells) {
    for (const MeanError& m : row) flat.push_back(error ? m.error : m.mean);
  }
  return read_only(flat, cells.size(), cells.empty() ? 0 : cells.front().size());
}

template <class Value>
py::array_t<double> per_shell(const CurrentCorrelationResult& r, Value value) {
  std::vector<double> out;
  for (std::size_t s = 0; s < r.k.size(); ++s) out.push_back(value(r, s));
  return read_only(out);
}

}  // namespace

void bind_current_correlation(py::module_& m) {
  py::class_<Currents> cls(
      m, "CurrentCorrelation",
      R"(Transverse and longitudinal current correlations and the shear viscosity.

The momentum density of a frame, j(k) = sum_i v_i exp(i k . r_i) (velocities relative to the
frame's mean unless lab_frame), at the wave vectors k = 2 pi (nx / Lx, ny / Ly) of the box,
splits into j_perp = j . p (p = k/|k| turned by 90 degrees) and j_par = j . k/|k|. Then

    C_a(k, t) = < Re j_a(k, t0 + t) conj(j_a(k, t0)) > / N,   a = perp, par,

averaged over time origins t0 and over the wave vectors of each shell of equal |k| (k and -k
count once), for lags t of whole frame intervals. Per shell, C_perp(k, t) / C_perp(k, 0) is
fitted by exp(-nu k^2 t), giving the kinematic shear viscosity nu (sigma v0) and
eta = rho nu (m v0 / sigma), rho = m N / (Lx Ly). The same computation as gran-analyze
currents; results equal its result tables.

A compute object in the manner of freud: compute() adds one frame with its time, the
results are formed from every frame added so far (frames must be equally spaced in time),
and reset() starts again. Errors: standard errors from `blocks` blocks of consecutive time
origins (the first n - lag_frames frames are the origins).

Parameters
----------
wave_vectors : int or None
    The shells of this many smallest wave vectors, the last shell completed (default 20;
    gran-analyze currents --wave-vectors), 1 to 5000.
kmax : float or None
    Instead of wave_vectors: every wave vector with |k| <= kmax, 1/sigma (--kmax).
max_lag : float or None
    Largest lag, sigma/v0, rounded to whole frame intervals (--max-lag). None: a quarter of
    the frames' span.
fit_until : float or None
    Fit the lags with t <= fit_until, sigma/v0 (--fit-until). None: the lags before the
    normalised C_perp first falls below e^-2 or below twice its error.
lab_frame : bool
    False (default): velocities relative to each frame's mean velocity. True: as given.
blocks : int
    Blocks of time origins for the error bars (default 10); fewer when there are fewer
    origins.

Units: lengths sigma, wave numbers 1/sigma, time sigma/v0, velocities v0, C in v0^2.
)");
  cls.def(py::init<std::optional<std::size_t>, std::optional<double>, std::optional<double>,
                   std::optional<double>, bool, std::size_t>(),
          py::arg("wave_vectors") = py::none(), py::arg("kmax") = py::none(),
          py::arg("max_lag") = py::none(), py::arg("fit_until") = py::none(),
          py::arg("lab_frame") = false, py::arg("blocks") = 10)
      .def(
          "compute",
          [](py::object self, const py::handle& box, const py::handle& positions,
             const py::handle& velocities, double time, const py::handle& centre) {
            self.cast<Currents&>().compute(box, positions, velocities, time, centre);
            return self;
          },
          py::arg("box"), py::arg("positions"), py::arg("velocities"), py::arg("time"),
          py::arg("centre") = py::none(),
          R"(Add one frame.

Parameters
----------
box : float or array_like
    L (square box), [Lx, Ly] or [Lx, Ly, Lz] (Lz ignored): periodic box edges, sigma. Every
    frame must have the first frame's box.
positions : array_like, N x 2 or N x 3
    Positions, sigma (z dropped).
velocities : array_like, N x 2 or N x 3
    Lab-frame velocities, v0 (z dropped), one row per position.
time : float
    The frame's time, sigma/v0 (frames must be equally spaced, to 1e-6 relative).
centre : array_like, [x, y], optional
    The centre of mass, sigma, which the phases follow unless lab_frame (velocities are
    relative to the frame's mean, so positions must move with it: a gas that drifts would
    otherwise turn every j(k) by k . its displacement): the mean of positions + images x L,
    or of unwrapped positions (compute_trajectory passes it). Needed unless the frame's mean
    velocity vanishes (below 1e-6 of the rms speed: the gas does not drift, and the origin
    is used); refused with lab_frame.

Raises ValueError naming the argument for a wrong shape, a non-finite value, no particles,
another box or particle number than the first frame's. The computation releases the GIL.
Returns self.
)")
      .def("reset", &Currents::reset, "Forget every frame computed so far.")
      .def_property_readonly("n_frames", &Currents::frames, "Frames computed so far.")
      .def_property_readonly(
          "lab_frame", [](const Currents& c) { return c.config().lab_frame; },
          "Whether velocities are used as given (True) or relative to the frame mean.")
      .def_property_readonly(
          "k", [](Currents& c) { return read_only(c.result().k); },
          "|k| of each shell, 1/sigma, smallest first.")
      .def_property_readonly(
          "wave_vectors", [](Currents& c) { return read_only(c.result().wave_vectors); },
          "Independent wave vectors in each shell (k and -k once).")
      .def_property_readonly(
          "lag_time", [](Currents& c) { return read_only(c.result().lag_time); },
          "Lag times l x interval, l = 0 .. lag_frames, sigma/v0.")
      .def_property_readonly(
          "interval", [](Currents& c) { return c.result().interval; }, "Frame interval, sigma/v0.")
      .def_property_readonly(
          "lag_frames", [](Currents& c) { return c.result().lag_frames; },
          "Largest lag in frame intervals.")
      .def_property_readonly(
          "origins", [](Currents& c) { return c.result().origins; }, "Time origins used.")
      .def_property_readonly(
          "blocks", [](Currents& c) { return c.result().blocks; },
          "Blocks of origins behind the error bars.")
      .def_property_readonly(
          "density", [](Currents& c) { return c.result().density; },
          "rho = N / (Lx Ly), m / sigma^2.")
      .def_property_readonly(
          "temperature", [](Currents& c) { return c.result().temperature.mean; },
          "Mean over frames of T = (1/2N) sum |v - V|^2, m v0^2.")
      .def_property_readonly(
          "temperature_error", [](Currents& c) { return c.result().temperature.error; },
          "Standard error of temperature (blocks of frames), m v0^2.");
  struct Grid {
    const char* name;
    std::vector<std::vector<MeanError>> CurrentCorrelationResult::*member;
    const char* doc;
  };
  const Grid grids[] = {
      {"c_perp", &CurrentCorrelationResult::c_perp,
       "C_perp(k, t), shells x lags, v0^2 (T at t = 0 for independent velocities)."},
      {"c_par", &CurrentCorrelationResult::c_par, "C_par(k, t), shells x lags, v0^2."},
      {"c_perp_norm", &CurrentCorrelationResult::c_perp_norm,
       "C_perp(k, t) / C_perp(k, 0), shells x lags (ratio of block sums)."},
      {"c_par_norm", &CurrentCorrelationResult::c_par_norm,
       "C_par(k, t) / C_par(k, 0), shells x lags."},
  };
  for (const Grid& g : grids) {
    cls.def_property_readonly(
        g.name, [member = g.member](Currents& c) { return grid(c.result().*member, false); },
        g.doc);
    cls.def_property_readonly(
        (std::string(g.name) + "_error").c_str(),
        [member = g.member](Currents& c) { return grid(c.result().*member, true); },
        (std::string("Standard error of ") + g.name + ".").c_str());
  }
  using R = CurrentCorrelationResult;
  cls.def_property_readonly(
         "rate",
         [](Currents& c) {
           return per_shell(c.result(), [](const R& r, std::size_t s) { return r.fit[s].rate; });
         },
         "Gamma of the fit C_perp / C_perp(0) = exp(-Gamma t) per shell, v0/sigma.")
      .def_property_readonly(
          "rate_error",
          [](Currents& c) {
            return per_shell(c.result(),
                             [](const R& r, std::size_t s) { return r.fit[s].rate_error; });
          },
          "Standard error of rate (the fit repeated per block), v0/sigma.")
      .def_property_readonly(
          "nu",
          [](Currents& c) {
            return per_shell(c.result(), [](const R& r, std::size_t s) { return r.nu[s].mean; });
          },
          "Kinematic shear viscosity Gamma / k^2 per shell, sigma v0.")
      .def_property_readonly(
          "nu_error",
          [](Currents& c) {
            return per_shell(c.result(), [](const R& r, std::size_t s) { return r.nu[s].error; });
          },
          "Standard error of nu, sigma v0.")
      .def_property_readonly(
          "eta",
          [](Currents& c) {
            return per_shell(c.result(), [](const R& r, std::size_t s) { return r.eta[s].mean; });
          },
          "Shear viscosity rho nu per shell, m v0 / sigma.")
      .def_property_readonly(
          "eta_error",
          [](Currents& c) {
            return per_shell(c.result(), [](const R& r, std::size_t s) { return r.eta[s].error; });
          },
          "Standard error of eta, m v0 / sigma.")
      .def_property_readonly(
          "chi2_dof",
          [](Currents& c) {
            return per_shell(c.result(),
                             [](const R& r, std::size_t s) { return r.fit[s].chi2_dof; });
          },
          "chi^2 / (fit_lags - 1) of each fit, block errors as weights.")
      .def_property_readonly(
          "fit_lags",
          [](Currents& c) {
            return per_shell(c.result(), [](const R& r, std::size_t s) {
              return static_cast<double>(r.fit[s].lags);
            });
          },
          "Lags fitted per shell, 1 .. fit_lags.")
      .def_property_readonly(
          "fit_time",
          [](Currents& c) {
            return per_shell(c.result(), [](const R& r, std::size_t s) { return r.fit[s].until; });
          },
          "Time of the last lag fitted per shell, sigma/v0.")
      .def_property_readonly(
          "fit_stop",
          [](Currents& c) {
            std::vector<std::string> out;
            for (const auto& f : c.result().fit) out.push_back(analysis::to_string(f.stop));
            return out;
          },
          "Why each fit window ends: 'below_e2', 'noise', 'max_lag', 'fit_until' or "
          "'too_short'.");
}

}  // namespace gran::python
