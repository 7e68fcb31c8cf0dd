// gran._gran.FlowField over analysis::FlowField (the co-moving field of gran-analyze vortex):
// arrays in, FlowField::result and vortex_structure out, fields shaped (side, side) [iy, ix].

#include <pybind11/stl.h>

#include <optional>
#include <stdexcept>
#include <string>

#include "bindings.hpp"
#include "gran/analysis/centre_of_mass.hpp"
#include "gran/analysis/flow_field.hpp"
#include "gran/analysis/vortex_run.hpp"
#include "gran/analysis/vortex_structure.hpp"
#include "gran/formats/trajectory_reader.hpp"
#include "numpy_views.hpp"

namespace gran::python {
namespace {

const std::vector<std::pair<std::string, std::string>> flow_keywords{
    {"--extent / --bin", "extent / bin"}, {"--extent", "extent"}, {"--bin", "bin"}};

struct FlowResults {
  analysis::FlowFieldResult field;
  analysis::VortexStructure vortices;
};

class Flow {
 public:
  Flow(double extent, double bin, bool lab_frame, std::size_t blocks, std::size_t threads)
      : blocks_(blocks), field_(options(extent, bin, lab_frame, threads)) {
    if (blocks < 1) throw py::value_error("blocks: expected at least 1, found 0");
  }

  void compute(const py::handle& box, const py::handle& positions, const py::handle& velocities,
               const py::handle& later_positions, const py::handle& later_velocities,
               const py::handle& displacement) {
    const Eigen::Vector2d edges = box_from(box, "box");
    const bool lagged = !later_positions.is_none() || !later_velocities.is_none();
    if (lagged && (later_positions.is_none() || later_velocities.is_none())) {
      throw py::value_error(
          "later_positions, later_velocities: expected both (a lagged field) or neither");
    }
    const FrameArrays now = frame_arrays(edges, positions, velocities);
    const FrameArrays later =
        lagged ? frame_arrays(edges, later_positions, later_velocities, "later_") : FrameArrays{};
    if (lagged) check_rows(later.positions, now.positions.size(), "later_positions", "positions");
    if (!displacement.is_none() && !lagged) {
      throw py::value_error("displacement: belongs to a lagged field (give later_positions too)");
    }
    const bool lab_frame = !field_.options().subtract_mean_velocity;
    if (!displacement.is_none() && lab_frame) {
      throw py::value_error("displacement: not used by a lab-frame field (lab_frame=True)");
    }
    if (lagged && displacement.is_none() && !lab_frame &&
        !(analysis::at_rest(now.velocities.view()) && analysis::at_rest(later.velocities.view()))) {
      throw py::value_error(
          "displacement: needed: the gas drifts (its mean velocity is not zero), and with "
          "velocities relative to the frames' mean the separations must follow its centre of "
          "mass (compute_trajectory passes its displacement from the image counters); or "
          "lab_frame=True");
    }
    const Eigen::Vector2d shift = displacement.is_none()
                                      ? Eigen::Vector2d::Zero()
                                      : displacement_from(displacement, "displacement");
    result_.reset();
    try {
      py::gil_scoped_release release;
      count_gil_state();
      const analysis::FrameView origin(edges, now.positions.view(), now.velocities.view());
      if (lagged) {
        field_.accumulate(
            origin, analysis::FrameView(edges, later.positions.view(), later.velocities.view()),
            shift);
      } else {
        field_.accumulate(origin);
      }
    } catch (const std::invalid_argument& e) {
      throw py::value_error(keyword_message(e.what(), flow_keywords));
    }
  }

  void reset() {
    field_.reset();
    result_.reset();
  }

  [[nodiscard]] const FlowResults& result() {
    if (field_.frame_sums().empty()) {
      throw std::logic_error("FlowField: no frame computed yet; call compute() first");
    }
    if (!result_) {
      FlowResults r;
      r.field = field_.result(blocks_);
      r.vortices = analysis::vortex_structure(r.field.grid, r.field.u_x, r.field.u_y);
      result_ = std::move(r);
    }
    return *result_;
  }

  [[nodiscard]] const analysis::FlowField& field() const { return field_; }
  /// The same parameters without frames; join() adds its frames after this one's.
  [[nodiscard]] Flow empty_like() const {
    const analysis::FlowFieldConfig& o = field_.options();
    return Flow(o.extent, o.bin, !o.subtract_mean_velocity, blocks_, o.threads);
  }
  void join(Flow& later) {
    field_.append(later.field_, analysis::Series::continued);
    later.reset();
    result_.reset();
  }

 private:
  static analysis::FlowFieldConfig options(double extent, double bin, bool lab_frame,
                                           std::size_t threads) {
    if (threads < 1 || threads > 256) {
      throw py::value_error("threads: expected 1 to 256, found " + std::to_string(threads));
    }
    try {
      const analysis::FlowFieldConfig o{extent, bin, !lab_frame, threads};
      analysis::FlowField check(o);
      return o;
    } catch (const std::invalid_argument& e) {
      throw py::value_error(keyword_message(e.what(), flow_keywords));
    }
  }

  std::size_t blocks_;
  analysis::FlowField field_;
  std::optional<FlowResults> result_;
};

py::object centre(const analysis::VortexCentre& c) {
  if (!c.found) return py::none();
  py::dict out;
  out["x"] = c.x;
  out["y"] = c.y;
  out["stream_function"] = c.stream_function;
  out["vorticity"] = c.vorticity;
  return out;
}

}  // namespace

void bind_flow_field(py::module_& m) {
  m.def(
      "_at_rest",
      [](const py::handle& velocities) {
        const Points v = Points::from(velocities, "velocities");
        return analysis::at_rest(v.view());
      },
      py::arg("velocities"),
      "Whether the mean velocity vanishes (below 1e-6 of the rms speed): a gas that does not "
      "drift.");
  m.def(
      "_file_centre_of_mass",
      [](const formats::Frame& frame, const std::string& who) {
        try {
          const Eigen::Vector2d c =
              analysis::file_centre_of_mass(frame, who, "give lab_frame=True for such a file");
          return py::make_tuple(c.x(), c.y());
        } catch (const std::invalid_argument& e) {
          throw py::value_error(e.what());
        }
      },
      py::arg("frame"), py::arg("who"),
      "The centre of mass of a frame read from a file, sigma, as gran-analyze follows it.");
  m.def(
      "_lag_frames",
      [](const formats::TrajectoryReader& reader, double lag) {
        try {
          const analysis::LagPlan plan = analysis::plan_lag(reader, lag);
          return std::pair<std::size_t, double>(plan.frames, plan.time);
        } catch (const std::invalid_argument& e) {
          std::string message = e.what();  // names --lag; the keyword is lag
          for (std::size_t at = message.find("--lag"); at != std::string::npos;
               at = message.find("--lag", at)) {
            message.erase(at, 2);
          }
          throw py::value_error(message);
        }
      },
      py::arg("trajectory"), py::arg("lag"),
      "(frames, time): a lag in sigma/v0 in whole frame intervals of the file, by "
      "gran-analyze vortex --lag's rule (analysis::plan_lag).");
  using Result = analysis::FlowFieldResult;
  struct Field {
    const char* name;
    std::vector<double> Result::*member;
    const char* doc;
  };
  const Field fields[] = {
      {"count", &Result::count, "Neighbours binned over all centres and frames."},
      {"pair_distribution", &Result::pair_distribution,
       "g(x, y) in the co-moving frame: count / (centres B^2 n), n = (N - 1) / (Lx Ly); "
       "dimensionless."},
      {"u_x", &Result::u_x, "Eq. 6 field, x: sum of rotated neighbour velocities / centres, v0."},
      {"u_y", &Result::u_y, "Eq. 6 field, y, v0."},
      {"u_x_error", &Result::u_x_error, "Block-average standard error of u_x, v0."},
      {"u_y_error", &Result::u_y_error, "Block-average standard error of u_y, v0."},
      {"mean_x", &Result::mean_x,
       "Conditional mean velocity of a neighbour in the bin, x, v0 (NaN where none was found)."},
      {"mean_y", &Result::mean_y, "Conditional mean velocity of a neighbour in the bin, y, v0."},
      {"mean_x_error", &Result::mean_x_error, "Standard error of mean_x, v0."},
      {"mean_y_error", &Result::mean_y_error, "Standard error of mean_y, v0."},
  };
  const auto centres = [](const Flow& f) {
    const analysis::FlowGrid& g = f.field().grid();
    std::vector<double> c;
    for (int i = 0; i < g.side(); ++i) c.push_back(g.centre(i));
    return read_only(c);
  };
  const auto square = [](Flow& f, const std::vector<double>& values) {
    const auto side = static_cast<std::size_t>(f.result().field.grid.side());
    return read_only(values, side, side);
  };
  const auto scalar = [](auto get) { return [get](Flow& f) { return get(f.result().field); }; };

  py::class_<Flow> cls(
      m, "FlowField",
      R"(The mean velocity field around a particle in its co-moving frame (paper eqs. 5-7).

For every centre particle i (velocity, relative to the frame mean unless lab_frame, not
zero) the displacement r_j(t') - r_i(t) of every other particle j (minimum image) and its
velocity v_j(t') are rotated so that v_i(t) points along +x, and binned on a square grid of
bins of side `bin` centred on k*bin, k = -K..K, K = floor(extent / bin). t' = t gives the
equal-time field; t' > t the Alder-Wainwright lagged field. The same kernel as
`gran-analyze vortex` (whose --lag is t' - t rounded to whole frame intervals).

compute() adds one origin frame (with later_* arrays: one origin with its lagged frame);
results are read-only numpy arrays of shape (side, side), side = 2K + 1, indexed [iy, ix]
with bin centres y[iy], x[ix]; errors from `blocks` blocks of consecutive compute() calls.

Parameters
----------
extent : float
    R, sigma: the outermost bin centre (default 10). The grid's half-diagonal must stay below
    half the shorter box edge.
bin : float
    B, sigma: side of a square bin, <= extent (default 1).
lab_frame : bool
    False (default): velocities relative to each frame's mean velocity.
blocks : int
    Blocks of consecutive compute() calls behind the error bars (default 10, as
    gran-analyze vortex).
threads : int
    Worker threads within each frame (default 1; the sums have the same bits for any
    number). compute_trajectory's threads= spreads whole frames over threads instead.

Units: lengths sigma, velocities v0.
)");
  cls.def(py::init<double, double, bool, std::size_t, std::size_t>(), py::arg("extent") = 10.0,
          py::arg("bin") = 1.0, py::arg("lab_frame") = false, py::arg("blocks") = 10,
          py::arg("threads") = 1)
      .def(
          "compute",
          [](py::object self, const py::handle& box, const py::handle& positions,
             const py::handle& velocities, const py::handle& later_positions,
             const py::handle& later_velocities, const py::handle& displacement) {
            self.cast<Flow&>().compute(box, positions, velocities, later_positions,
                                       later_velocities, displacement);
            return self;
          },
          py::arg("box"), py::arg("positions"), py::arg("velocities"),
          py::arg("later_positions") = py::none(), py::arg("later_velocities") = py::none(),
          py::arg("displacement") = py::none(),
          R"(Add one origin frame.

Parameters
----------
box : float or array_like
    L, [Lx, Ly] or [Lx, Ly, Lz] (Lz ignored), sigma; the same box for both times.
positions, velocities : array_like, N x 2 or N x 3
    The origin frame at time t: positions (sigma) and lab-frame velocities (v0). Centres and
    their directions come from here. float32 or float64, any memory order; C-contiguous
    float64 N x 2 arrays are read in place.
later_positions, later_velocities : array_like, N x 2 or N x 3, optional
    The same particles (same order) at t' > t for the lagged field; omitted: t' = t.
displacement : array_like, [dx, dy], optional
    The centre of mass's displacement from t to t', sigma, subtracted from every separation
    of the lagged field (compute_trajectory takes it from the frames' image counters). With
    velocities relative to the frames' mean (not lab_frame) the separations belong in the
    centre of mass's frame too: a gas that drifts would otherwise shift the lagged field.
    Needed for a lagged field unless both frames' mean velocities vanish (below 1e-6 of the
    rms speed: the gas does not drift); refused with lab_frame.

Raises ValueError naming the argument for a wrong shape, a non-finite value, a row count
different from positions, a box that cannot hold N disks of diameter 1 sigma, a position more than
1e9 box lengths outside the box or a speed above 1e150 v0 (the trajectory reader's checks), and for a grid that does not fit the
box; TypeError for positions or velocities of another dtype than float32 or float64. Releases the GIL.
Returns self.
)")
      .def("reset", &Flow::reset, "Forget every frame computed so far.")
      .def("_empty_like", &Flow::empty_like)
      .def("_join", &Flow::join)
      .def_property_readonly(
          "n_frames", [](const Flow& f) { return f.field().frame_sums().size(); },
          "Origin frames computed so far.")
      .def_property_readonly(
          "lab_frame", [](const Flow& f) { return !f.field().options().subtract_mean_velocity; },
          "Whether velocities are used as given (True) or relative to the frame mean.")
      .def_property_readonly(
          "side", [](const Flow& f) { return f.field().grid().side(); },
          "Bins along each axis, 2K + 1.")
      .def_property_readonly(
          "x", centres,
          "Bin centres along the centre particle's velocity, sigma (column coordinate).")
      .def_property_readonly(
          "y", centres,
          "Bin centres perpendicular to it (left of the motion is +y), sigma (row coordinate).")
      .def_property_readonly(
          "upper_vortex", [](Flow& f) { return centre(f.result().vortices.upper); },
          "The vortex at y > 0 (stream-function extremum) as a dict x, y (sigma), "
          "stream_function (v0 sigma), vorticity (v0/sigma); None if not found.")
      .def_property_readonly(
          "lower_vortex", [](Flow& f) { return centre(f.result().vortices.lower); },
          "The vortex at y < 0, as upper_vortex.")
      .def_property_readonly("origin_speed", scalar([](const Result& r) { return r.origin.mean; }),
                             "Mean own rotated velocity at t', x (<|v_i|> at zero lag), v0.")
      .def_property_readonly("origin_speed_error",
                             scalar([](const Result& r) { return r.origin.error; }),
                             "Standard error of origin_speed, v0.")
      .def_property_readonly("origin_perpendicular",
                             scalar([](const Result& r) { return r.origin_perpendicular.mean; }),
                             "Mean own rotated velocity at t', y (0 by symmetry), v0.")
      .def_property_readonly("longest", scalar([](const Result& r) { return r.longest; }),
                             "Longest off-origin vector |u| of the eq. 6 field, v0.")
      .def_property_readonly("longest_error",
                             scalar([](const Result& r) { return r.longest_error; }),
                             "Standard error of longest, v0.")
      .def_property_readonly("longest_position", scalar([](const Result& r) {
                               const int side = r.grid.side();
                               const int index = static_cast<int>(r.longest_index);
                               return std::pair<double, double>(r.grid.centre(index % side),
                                                                r.grid.centre(index / side));
                             }),
                             "(x, y) bin centre of the longest vector, sigma.")
      .def_property_readonly("ratio", scalar([](const Result& r) { return r.ratio; }),
                             "longest / origin_speed, dimensionless.")
      .def_property_readonly("ratio_error", scalar([](const Result& r) { return r.ratio_error; }),
                             "Standard error of ratio.")
      .def_property_readonly("centres", scalar([](const Result& r) { return r.centres; }),
                             "Centre particles summed over frames.")
      .def_property_readonly("skipped", scalar([](const Result& r) { return r.skipped; }),
                             "Particles without a direction (zero velocity), summed over frames.")
      .def_property_readonly("blocks", scalar([](const Result& r) { return r.error_blocks; }),
                             "Blocks behind the error bars (NaN errors below 2).")
      .def_property_readonly(
          "vorticity", [square](Flow& f) { return square(f, f.result().vortices.vorticity); },
          "d u_y/dx - d u_x/dy of the eq. 6 field, v0/sigma.")
      .def_property_readonly(
          "stream_function",
          [square](Flow& f) { return square(f, f.result().vortices.stream_function); },
          "psi with u = (dpsi/dy, -dpsi/dx) and psi = 0 outside the grid, v0 sigma.");
  for (const Field& field : fields) {
    cls.def_property_readonly(
        field.name,
        [square, member = field.member](Flow& f) { return square(f, f.result().field.*member); },
        field.doc);
  }
}

}  // namespace gran::python
