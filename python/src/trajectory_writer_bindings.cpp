// gran._gran._TrajectoryWriter: formats::TrajectoryWriter for gran-convert (gran/convert.py),
// so that converted files are written by the same code as gran-sim's. HDF5 calls keep the GIL.

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <string>

#include "bindings.hpp"
#include "gran/formats/output_lock.hpp"
#include "gran/formats/trajectory_writer.hpp"
#include "gran/formats/validation.hpp"
#include "gran/formats/version.hpp"
#include "numpy_views.hpp"

namespace gran::python {
namespace {

formats::Parameters parameters_from(const py::dict& given) {
  formats::Parameters parameters;
  for (const auto& [key, value] : given) {
    const std::string name = py::str(key);
    if (py::isinstance<py::bool_>(value)) {
      throw py::type_error("parameters['" + name + "']: expected int, float or str, found bool");
    }
    if (py::isinstance<py::int_>(value)) {
      parameters[name] = value.cast<std::int64_t>();
    } else if (py::isinstance<py::float_>(value)) {
      parameters[name] = value.cast<double>();
    } else if (py::isinstance<py::str>(value)) {
      parameters[name] = value.cast<std::string>();
    } else {
      throw py::type_error("parameters['" + name + "']: expected int, float or str, found " +
                           py::str(py::type::of(value)).cast<std::string>());
    }
  }
  return parameters;
}

}  // namespace

void bind_trajectory_writer(py::module_& m) {
  using formats::TrajectoryWriter;
  m.attr("_build") = std::string(formats::software_version) + " (" + formats::git_commit + ")";
  py::class_<TrajectoryWriter>(m, "_TrajectoryWriter", R"(gran's H5MD trajectory writer.

_TrajectoryWriter(path, n_particles, diameter, parameters, creator_name, image_counters=True)
creates `path` (data-schema/README.md): N disks of one diameter (sigma) and mass 1, /parameters
from the dict (int, float or str values; '/' in a key makes subgroups), no observables, no
collision log; image_counters=False marks the image counters unknown (gran_unknown).
write_frame(frame) appends a gran.Frame with velocities; close() finishes the file.
)")
      .def(py::init([](const std::filesystem::path& path, std::size_t n_particles, double diameter,
                       const py::dict& parameters, const std::string& creator_name,
                       bool image_counters) {
             formats::TrajectoryHeader header;
             header.image_counters_known = image_counters;
             header.particle_count = n_particles;
             header.diameter = diameter;
             header.parameters = parameters_from(parameters);
             header.creator_name = creator_name;
             header.creator_version =
                 std::string(formats::software_version) + " (" + formats::git_commit + ")";
             return TrajectoryWriter::create(path, header);
           }),
           py::arg("path"), py::arg("n_particles"), py::arg("diameter"), py::arg("parameters"),
           py::arg("creator_name"), py::arg("image_counters") = true)
      .def(
          "write_frame",
          [](TrajectoryWriter& writer, const formats::Frame& frame) {
            writer.write_frame(frame, {});
          },
          py::arg("frame"), "Append one frame (it must carry velocities).")
      .def_property_readonly("frames_written", &TrajectoryWriter::frames_written)
      .def("close", &TrajectoryWriter::close, "Flush and close the file.");

  // The one-writer-per-output lock gran-sim takes, so that gran-convert never replaces a file
  // a run is still writing (formats/output_lock.hpp).
  py::register_exception<formats::OutputBusy>(m, "_OutputBusy", PyExc_RuntimeError);
  py::class_<formats::OutputLock>(m, "_OutputLock",
                                  "_OutputLock(path): the lock of output `path` until release().")
      .def(py::init(&formats::OutputLock::acquire), py::arg("path"))
      .def("release", &formats::OutputLock::release);
  m.def(
      "_validate",
      [](const std::filesystem::path& path) {
        std::vector<std::pair<std::string, std::string>> problems;
        for (const auto& p : formats::validate_trajectory(path)) {
          problems.emplace_back(p.hdf5_path, p.message);
        }
        return problems;
      },
      py::arg("path"), "(hdf5 path, message) of every problem of a trajectory, as validate finds.");
}

}  // namespace gran::python
