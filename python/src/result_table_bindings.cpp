// File-level analyses whose result is gran-analyze's own table: the collision-velocity
// distributions (analyze_collisions_file) and the pressure report (compute_pressure +
// pressure_results), plus the block average every error bar uses.

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <sstream>

#include "bindings.hpp"
#include "gran/analysis/block_average.hpp"
#include "gran/analysis/collision_distribution.hpp"
#include "gran/analysis/collisions_run.hpp"
#include "gran/analysis/pressure_run.hpp"
#include "gran/analysis/trajectory_pass.hpp"
#include "numpy_views.hpp"

namespace gran::python {
namespace {

py::dict collisions_table(const std::filesystem::path& path, double bin_width, double x_max,
                          std::size_t blocks) {
  if (blocks < 1) throw py::value_error("blocks: expected at least 1, found 0");
  analysis::CollisionsConfig config;
  config.bin_width = bin_width;
  config.x_max = x_max;
  config.blocks = blocks;
  std::ostringstream summary;
  const analysis::TrajectoryInput input(path, 0);
  return to_python(analysis::analyze_collisions_file(config, input, summary));
}

void check_collision_parameters(double bin_width, double x_max) {
  try {
    analysis::CollisionDistribution({1.0, bin_width, x_max});
  } catch (const std::invalid_argument& e) {
    throw py::value_error(
        keyword_message(e.what(), {{"--bin-width", "bin_width"}, {"--xmax", "xmax"}}));
  }
}

py::dict pressure(const std::vector<std::filesystem::path>& paths, std::optional<double> skip,
                  std::optional<std::string> frames, std::size_t blocks, bool fit,
                  const std::vector<std::string>& fit_ranges, std::optional<double> l0) {
  analysis::PressureConfig options;
  options.inputs = paths;
  options.skip = skip;
  options.frames = std::move(frames);
  options.blocks = blocks;
  options.fit = fit;
  options.fit_ranges = fit_ranges;
  options.l0 = l0;
  analysis::PressureReport report;
  try {
    report = analysis::compute_pressure(options);
  } catch (const std::invalid_argument& e) {
    throw py::value_error(keyword_message(e.what(), {{"--blocks", "blocks"},
                                                     {"--l0", "l0"},
                                                     {"--skip", "skip"},
                                                     {"--fit-range", "fit_range"},
                                                     {"--fit", "fit"}}));
  }
  const formats::ResultSet set = analysis::pressure_results(report, options);
  py::dict tables;
  for (const formats::ResultTable& table : set.tables)
    tables[py::str(table.name)] = to_python(table);
  py::dict out;
  out["tables"] = tables;
  out["warnings"] = analysis::pressure_warnings(report);
  return out;
}

}  // namespace

void bind_result_tables(py::module_& m) {
  m.def("_collisions_table", &collisions_table, py::arg("path"), py::arg("bin_width"),
        py::arg("x_max"), py::arg("blocks"),
        "The run0/collisions table gran-analyze collisions writes for one file.");
  m.def("_check_collision_parameters", &check_collision_parameters, py::arg("bin_width"),
        py::arg("x_max"));
  m.def("_pressure", &pressure, py::arg("paths"), py::arg("skip"), py::arg("frames"),
        py::arg("blocks"), py::arg("fit"), py::arg("fit_ranges"), py::arg("l0"),
        "{'tables': every table gran-analyze pressure writes, by name, 'warnings': the "
        "warnings its summary prints}; frames: --frames text or None; blocks 0: automatic "
        "(--blocks auto).");
  m.def(
      "block_average",
      [](const std::vector<double>& values, std::size_t blocks) {
        const analysis::MeanError me = analysis::block_average(values, blocks);
        return py::make_tuple(me.mean, me.error);
      },
      py::arg("values"), py::arg("blocks") = 10,
      R"(Mean and standard error of a correlated series by block averaging.

The series is cut into `blocks` equal contiguous blocks (a tail shorter than one block is
dropped) whose means are treated as independent samples (Flyvbjerg & Petersen 1989), as
for every error bar gran reports. Returns (mean, error) in the unit of the values; error is
NaN below two blocks. Raises ValueError if len(values) < blocks or blocks < 1.
)");
}

}  // namespace gran::python
