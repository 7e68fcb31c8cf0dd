// gran._gran.Trajectory and gran._gran.Frame: formats::TrajectoryReader and formats::Frame.
// Frame arrays are views into the C++ frame (kept alive by the Python Frame object). HDF5 calls
// keep the GIL: the library is not built thread-safe.

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cstdint>
#include <filesystem>
#include <vector>

#include "bindings.hpp"
#include "gran/formats/error.hpp"
#include "gran/formats/trajectory_reader.hpp"
#include "numpy_views.hpp"

namespace gran::python {
namespace {

/// An N x 2 view of `points` owned by `owner`; None for an empty vector.
template <typename Vector>
py::object points_view(const std::vector<Vector>& points, const py::object& owner) {
  if (points.empty()) return py::none();
  using Scalar = typename Vector::Scalar;
  const std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(points.size()), 2};
  const std::vector<py::ssize_t> strides{sizeof(Vector), sizeof(Scalar)};
  return py::array_t<Scalar>(shape, strides, points.front().data(), owner);
}

std::size_t frame_index(const formats::TrajectoryReader& reader, std::int64_t index) {
  const auto count = static_cast<std::int64_t>(reader.frame_count());
  const std::int64_t k = index < 0 ? index + count : index;
  if (k < 0 || k >= count) {
    throw py::index_error(reader.info().path.string() + ": frame " + std::to_string(index) +
                          " out of range for " + std::to_string(count) + " frames");
  }
  return static_cast<std::size_t>(k);
}

py::dict collisions(const formats::TrajectoryReader& reader, std::size_t first, std::size_t last) {
  if (!reader.has_collision_log()) {
    // The refusal of gran-analyze collisions (and gran.CollisionVelocities): an empty table
    // would read as "no collisions happened".
    throw formats::FormatError(
        reader.info().path.string(), "/events/collisions",
        "expected a collision log, found none; record one by running gran-sim with "
        "--collision-log all (or K for every K-th collision, or auto for about 1e6 records)");
  }
  const std::vector<formats::CollisionRecord> records = reader.read_collisions(first, last);
  const auto column = [&records](auto get) {
    using T = decltype(get(records.front()));
    py::array_t<T> out(static_cast<py::ssize_t>(records.size()));
    T* data = out.mutable_data();
    for (std::size_t r = 0; r < records.size(); ++r) data[r] = get(records[r]);
    return out;
  };
  using Record = formats::CollisionRecord;
  py::dict out;
  out["time"] = column([](const Record& c) { return c.time; });
  out["i"] = column([](const Record& c) { return c.i; });
  out["j"] = column([](const Record& c) { return c.j; });
  out["approach_speed"] = column([](const Record& c) { return c.approach_speed; });
  out["relative_speed"] = column([](const Record& c) { return c.relative_speed; });
  out["restitution"] = column([](const Record& c) { return c.restitution; });
  out["impulse"] = column([](const Record& c) { return c.impulse; });
  return out;
}

std::vector<Eigen::Vector2d> copy_of(const Points& points) {
  return {points.view().begin(), points.view().end()};
}

/// A frame built from arrays (gran's GSD reader, gran-convert): positions already in [0, L).
formats::Frame frame_from(std::int64_t step, double time, const py::handle& box,
                          const py::handle& positions, const py::handle& velocities,
                          const py::handle& images) {
  formats::Frame frame;
  frame.step = step;
  frame.time = time;
  frame.box = box_from(box, "box");
  const Points points = Points::from(positions, "positions");
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector2d& r = points.view()[i];
    if (!(r.x() >= 0.0 && r.x() < frame.box.x() && r.y() >= 0.0 && r.y() < frame.box.y())) {
      throw py::value_error("positions: expected values wrapped into [0, L), found (" +
                            std::to_string(r.x()) + ", " + std::to_string(r.y()) + ") in row " +
                            std::to_string(i));
    }
  }
  frame.position = copy_of(points);
  if (!velocities.is_none()) {
    const Points v = Points::from(velocities, "velocities");
    check_rows(v, points.size(), "velocities", "positions");
    frame.velocity = copy_of(v);
  }
  if (!images.is_none()) frame.image = images_from(images, points.size(), "images");
  return frame;
}

}  // namespace

void bind_trajectory(py::module_& m) {
  using formats::Frame;
  using formats::TrajectoryReader;

  py::class_<Frame>(m, "Frame", R"(One frame of a trajectory (returned by Trajectory[k]).

Attributes (numpy arrays are views into the frame, in gran's reduced units: lengths in
sigma, the particle diameter; velocities in v0; time in sigma/v0):
  time        simulated time, sigma/v0
  step        the writer's step counter (dimensionless)
  box         [Lx, Ly], periodic box edges, sigma
  positions   N x 2 float64, sigma, wrapped into [0, L) per axis
  velocities  N x 2 float64, v0 (lab frame); None if the file stores none
  images      N x 2 int32 periodic image counters; None if the file stores none

Frame(step, time, box, positions, velocities=None, images=None) builds one from arrays
(positions wrapped into [0, L), N x 2 float; velocities N x 2 float; images N x 2 integers).
)")
      .def(py::init(&frame_from), py::arg("step"), py::arg("time"), py::arg("box"),
           py::arg("positions"), py::arg("velocities") = py::none(), py::arg("images") = py::none())
      .def_readonly("time", &Frame::time, "Simulated time, sigma/v0.")
      .def_readonly("step", &Frame::step, "The writer's step counter (dimensionless).")
      .def_property_readonly(
          "box",
          [](const Frame& f) {
            py::array_t<double> box(2);
            box.mutable_at(0) = f.box.x();
            box.mutable_at(1) = f.box.y();
            return box;
          },
          "[Lx, Ly]: periodic box edge lengths, sigma.")
      .def_property_readonly(
          "positions",
          [](py::object self) { return points_view(self.cast<const Frame&>().position, self); },
          "N x 2 float64 positions, sigma, wrapped into [0, L) per axis.")
      .def_property_readonly(
          "velocities",
          [](py::object self) { return points_view(self.cast<const Frame&>().velocity, self); },
          "N x 2 float64 lab-frame velocities, v0; None if the file has none.")
      .def_property_readonly(
          "images",
          [](py::object self) { return points_view(self.cast<const Frame&>().image, self); },
          "N x 2 int32 periodic image counters; None if the file has none.")
      .def("__len__", &Frame::size, "Number of particles N.")
      .def("__repr__", [](const Frame& f) {
        return "<gran.Frame t=" + std::to_string(f.time) + " N=" + std::to_string(f.size()) + ">";
      });

  py::class_<TrajectoryReader>(m, "Trajectory", R"(A trajectory file opened with gran.open(path).

Reads gran's own files and H5MD written by others (LAMMPS `dump h5md`, MDAnalysis'
H5MDWriter, quasi-2D files whose z is dropped). The layout is checked at open; a file
that does not hold what is needed raises gran.FormatError naming the file and dataset.

traj[k] reads frame k (negative k counts from the end; IndexError out of range);
traj[start:stop:step] a list of frames; iterating gives every frame in order; len(traj) is
n_frames. Units: lengths sigma,
velocities v0, times sigma/v0.
)")
      .def(py::init([](const std::filesystem::path& path) { return TrajectoryReader(path); }),
           py::arg("path"))
      .def_property_readonly(
          "path", [](const TrajectoryReader& r) { return r.info().path.string(); },
          "The file's path.")
      .def_property_readonly(
          "n_particles", [](const TrajectoryReader& r) { return r.info().particle_count; },
          "Number of particles N.")
      .def_property_readonly("n_frames", &TrajectoryReader::frame_count, "Number of frames.")
      .def("__len__", &TrajectoryReader::frame_count)
      .def_property_readonly(
          "box",
          [](const TrajectoryReader& r) {
            py::array_t<double> box(2);
            box.mutable_at(0) = r.info().first_box.x();
            box.mutable_at(1) = r.info().first_box.y();
            return box;
          },
          "[Lx, Ly] of the first frame, sigma (see box_is_constant).")
      .def_property_readonly(
          "box_is_constant", [](const TrajectoryReader& r) { return r.info().box_is_constant; },
          "Whether every frame has the first frame's box.")
      .def_property_readonly(
          "times", [](const TrajectoryReader& r) { return read_only(r.times()); },
          "Frame times, sigma/v0, strictly increasing (read-only float64 array).")
      .def_property_readonly(
          "parameters", [](const TrajectoryReader& r) { return to_python(r.parameters()); },
          "The /parameters tree as a flat dict; a subgroup path is a key with '/', e.g. "
          "'restitution/epsilon'. Values are int, float or str (units: see data-schema/).")
      .def_property_readonly(
          "has_velocities", [](const TrajectoryReader& r) { return r.info().has_velocity; },
          "Whether the frames carry velocities.")
      .def_property_readonly(
          "has_images", [](const TrajectoryReader& r) { return r.info().has_image; },
          "Whether the frames carry periodic image counters (not those marked unknown).")
      .def_property_readonly(
          "file_dimension", [](const TrajectoryReader& r) { return r.info().file_dimension; },
          "2, or 3 for a quasi-2D file read with z dropped.")
      .def_property_readonly(
          "diameter", [](const TrajectoryReader& r) { return r.info().diameter; },
          "Particle diameter, sigma (1 when the file does not record it).")
      .def_property_readonly(
          "creator", [](const TrajectoryReader& r) { return r.info().creator; },
          "The program that wrote the file, with its version.")
      .def_property_readonly(
          "schema_version", [](const TrajectoryReader& r) { return r.info().schema_version; },
          "gran schema version ('' for files written by others).")
      .def_property_readonly(
          "particles_group", [](const TrajectoryReader& r) { return r.info().particles_group; },
          "HDF5 path of the particle group, e.g. '/particles/disks'.")
      .def_property_readonly(
          "warnings", [](const TrajectoryReader& r) { return r.info().warnings; },
          "What the reader adapted, e.g. a quasi-2D conversion (list of str).")
      .def_property_readonly(
          "n_collisions", [](const TrajectoryReader& r) { return r.info().collision_count; },
          "Rows in the collision log /events/collisions (0 if absent).")
      .def_property_readonly("observable_names", &TrajectoryReader::observable_names,
                             "Names of the per-frame series under /observables.")
      .def(
          "observable",
          [](const TrajectoryReader& r, const std::string& name) {
            return read_only(r.observable(name));
          },
          py::arg("name"),
          "One value per frame of /observables/<name> (units: data-schema/trajectory.md). "
          "Raises gran.FormatError if absent.")
      .def(
          "collisions",
          [](const TrajectoryReader& r, std::size_t start, std::optional<std::size_t> stop) {
            return collisions(r, start, stop.value_or(r.info().collision_count));
          },
          py::arg("start") = 0, py::arg("stop") = py::none(),
          "Rows start <= row < stop of the collision log as a dict of arrays: time "
          "(sigma/v0), i, j (particle indices), approach_speed u and relative_speed "
          "|v_i - v_j| before the collision (v0), restitution e(u) (1), impulse (m v0). "
          "Raises gran.FormatError if the file has no collision log.")
      .def(
          "__getitem__",
          [](const TrajectoryReader& r, std::int64_t k) { return r.read_frame(frame_index(r, k)); },
          py::arg("k"), "Frame k as a gran.Frame (negative k counts from the end).")
      .def(
          "__getitem__",
          [](const TrajectoryReader& r, const py::slice& selection) {
            py::ssize_t start = 0;
            py::ssize_t stop = 0;
            py::ssize_t step = 0;
            py::ssize_t length = 0;
            if (!selection.compute(static_cast<py::ssize_t>(r.frame_count()), &start, &stop, &step,
                                   &length)) {
              throw py::error_already_set();
            }
            py::list frames;
            for (py::ssize_t i = 0; i < length; ++i) {
              frames.append(r.read_frame(static_cast<std::size_t>(start + i * step)));
            }
            return frames;
          },
          py::arg("frames"),
          "The frames traj[start:stop:step] as a list of gran.Frame (Python slice rules: "
          "negative bounds count from the end, a negative step goes backwards).")
      .def("__repr__", [](const TrajectoryReader& r) {
        return "<gran.Trajectory '" + r.info().path.string() +
               "' N=" + std::to_string(r.info().particle_count) +
               " frames=" + std::to_string(r.frame_count()) + ">";
      });
}

}  // namespace gran::python
