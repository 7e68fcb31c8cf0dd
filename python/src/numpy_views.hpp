#pragma once
// Conversions between numpy arrays and the plain data the kernels read, with the checks the
// Python API documents: coordinates are N x 2 or N x 3 arrays of float32 or float64 (z
// dropped), finite, within the reader's limits (check_box_holds, check_within_box,
// check_speeds), and a C-contiguous, aligned float64 N x 2 array is read in place.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <atomic>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "gran/formats/parameters.hpp"
#include "gran/formats/result_writer.hpp"

namespace gran::python {

namespace py = pybind11;

/// Counters the tests read through _gran._debug_counters(): how often an input array had to be
/// copied, and how many kernel calls ran with the GIL released.
struct DebugCounters {
  std::atomic<std::size_t> input_copies{0};
  std::atomic<std::size_t> calls_without_gil{0};
  std::atomic<std::size_t> calls_with_gil{0};
  /// Seconds the kernel itself took in the last VelocityCorrelation.compute (the rest of the
  /// call is the binding's overhead).
  std::atomic<double> last_kernel_seconds{0.0};
};
DebugCounters& debug_counters();

/// Records whether the calling thread holds the GIL (call it inside a gil_scoped_release).
void count_gil_state();

/// N points in the plane: either a view into a caller's array (kept alive by `owner`) or a
/// converted copy.
class Points {
 public:
  Points() = default;
  Points(Points&&) = default;  // the view stays on the moved buffer
  Points& operator=(Points&&) = default;
  Points(const Points&) = delete;  // a copy's view would point into the original's buffer
  Points& operator=(const Points&) = delete;
  [[nodiscard]] std::span<const Eigen::Vector2d> view() const { return view_; }
  [[nodiscard]] std::size_t size() const { return view_.size(); }

  /// Throws py::value_error naming `name` for a wrong shape or a non-finite value, and
  /// py::type_error for a non-numeric array.
  static Points from(const py::handle& object, const std::string& name);

 private:
  py::object owner_;
  std::vector<Eigen::Vector2d> copy_;
  std::span<const Eigen::Vector2d> view_;
};

/// A box given as L (square), [Lx, Ly] or [Lx, Ly, Lz] (Lz ignored), sigma; positive and finite.
Eigen::Vector2d box_from(const py::handle& object, const std::string& name);

/// The checks gran's trajectory reader applies to every frame it reads
/// (formats/src/trajectory_reader.cpp and trajectory_reader_checks.cpp), so that a kernel gets
/// from numpy arrays only what it gets from files; each throws py::value_error naming `name`.
/// A box that holds `particles` disks of diameter sigma: packing fraction N pi / (4 Lx Ly) at
/// most that of the hexagonal close packing (a box of 1e-300 would put every disk in one cell).
void check_box_holds(const Eigen::Vector2d& box, std::size_t particles, const std::string& name);
/// Positions within 1e9 box lengths of the box: the kernels wrap them into [0, L), which
/// beyond that keeps less than 1e-7 L of the coordinate and past 2^31 box lengths overflows a
/// cell or bin index.
void check_within_box(const Points& positions, const Eigen::Vector2d& box, const std::string& name);
/// Speeds at most 1e150 v0 per component, so that m v^2 (temperature, products) is finite.
void check_speeds(const Points& velocities, const std::string& name);

/// One frame's arrays, read and checked: shapes, dtypes, finite values, velocities with one row
/// per position, and the three checks above. `prefix` ("later_" for a lagged frame) goes in
/// front of the argument names.
struct FrameArrays {
  Points positions;
  Points velocities;
};
FrameArrays frame_arrays(const Eigen::Vector2d& box, const py::handle& positions,
                         const py::handle& velocities, const std::string& prefix = "");

/// N x 2 (or N x 3, z dropped) integer image counters of `rows` particles, 32-bit; errors name
/// the argument `name`.
std::vector<Eigen::Vector2i> images_from(const py::handle& object, std::size_t rows,
                                         const std::string& name);
/// A displacement [dx, dy] (or [dx, dy, dz], dz ignored), sigma, finite.
Eigen::Vector2d displacement_from(const py::handle& object, const std::string& name);

/// Throws py::value_error unless `points` has `expected` rows.
void check_rows(const Points& points, std::size_t expected, const std::string& name,
                const std::string& reference);

/// A read-only float64 array holding a copy of `values`.
py::array_t<double> read_only(const std::vector<double>& values);
/// The same, reshaped to rows x columns (row-major).
py::array_t<double> read_only(const std::vector<double>& values, std::size_t rows,
                              std::size_t columns);

py::object to_python(const formats::ParameterValue& value);
py::dict to_python(const formats::Parameters& parameters);
/// {"name", "columns": {name: read-only array}, "units", "descriptions", "attributes"}.
py::dict to_python(const formats::ResultTable& table);

/// Kernel messages name the gran-analyze option ("--rmax: ..."); the Python API names the
/// keyword argument instead. Rewrites a leading "--option" by `keywords` (option -> keyword).
std::string keyword_message(const std::string& message,
                            const std::vector<std::pair<std::string, std::string>>& keywords);

}  // namespace gran::python
