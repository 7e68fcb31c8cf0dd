// The _gran extension module: formats::FormatError becomes gran.FormatError (a ValueError);
// std::invalid_argument becomes ValueError and std::logic_error RuntimeError (pybind11's own
// translation).

#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "gran/formats/error.hpp"
#include "gran/formats/version.hpp"
#include "numpy_views.hpp"

PYBIND11_MODULE(_gran, m) {
  namespace py = pybind11;
  m.doc() = "C++ core of the gran Python package (use `import gran`).";
  m.attr("__version__") = gran::formats::software_version;
  // With __version__, the string the programs' --version prints: "VERSION (COMMIT)".
  m.attr("git_commit") = gran::formats::git_commit;
  py::register_exception<gran::formats::FormatError>(m, "FormatError", PyExc_ValueError).doc() =
      "A file does not hold what is needed; the message names the file and the HDF5 "
      "dataset: 'file: /hdf5/path: expected X, found Y'.";
  gran::python::bind_trajectory(m);
  gran::python::bind_correlation(m);
  gran::python::bind_flow_field(m);
  gran::python::bind_structure_factor(m);
  gran::python::bind_current_correlation(m);
  gran::python::bind_result_tables(m);
  gran::python::bind_trajectory_writer(m);
  m.def(
      "_debug_counters",
      [] {
        const gran::python::DebugCounters& c = gran::python::debug_counters();
        py::dict out;
        out["input_copies"] = c.input_copies.load();
        out["calls_without_gil"] = c.calls_without_gil.load();
        out["calls_with_gil"] = c.calls_with_gil.load();
        out["last_kernel_seconds"] = c.last_kernel_seconds.load();
        return out;
      },
      "Test and benchmark hook: input arrays copied, kernel calls with and without the GIL "
      "held, seconds of the last VelocityCorrelation kernel call.");
}
