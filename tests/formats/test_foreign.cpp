// Files written by others, bad inputs, and MDAnalysis' view of our files. The fixtures are made
// by make_fixtures.py (ctest fixture setup, run with ${GRAN_PYTHON}) in GRAN_FIXTURE_DIR.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "gran/formats/error.hpp"
#include "gran/formats/trajectory_reader.hpp"
#include "gran/formats/validation.hpp"

namespace gran::formats {
namespace {

std::filesystem::path fixture(const std::string& name) {
  return std::filesystem::path(GRAN_FIXTURE_DIR) / name;
}

struct Truth {
  std::size_t frames = 0, n = 0;
  std::vector<double> time;
  std::vector<Eigen::Vector2d> box;
  std::vector<std::vector<Eigen::Vector2d>> position, velocity;
};

Truth read_truth(const std::string& name) {
  std::ifstream in(fixture(name));
  EXPECT_TRUE(in) << "missing fixture " << name << " (run ctest, which makes them first)";
  Truth t;
  in >> t.frames >> t.n;
  t.time.resize(t.frames);
  t.box.resize(t.frames);
  t.position.assign(t.frames, std::vector<Eigen::Vector2d>(t.n));
  t.velocity = t.position;
  for (std::size_t k = 0; k < t.frames; ++k) {
    in >> t.time[k] >> t.box[k].x() >> t.box[k].y();
    for (std::size_t i = 0; i < t.n; ++i) {
      in >> t.position[k][i].x() >> t.position[k][i].y() >> t.velocity[k][i].x() >>
          t.velocity[k][i].y();
    }
  }
  return t;
}

/// The reader returns exactly the values in the file (converted to double), frame by frame.
void expect_matches_truth(const TrajectoryReader& reader, const Truth& truth) {
  ASSERT_EQ(reader.frame_count(), truth.frames);
  ASSERT_EQ(reader.info().particle_count, truth.n);
  for (std::size_t k = 0; k < truth.frames; ++k) {
    const Frame f = reader.read_frame(k);
    EXPECT_EQ(f.time, truth.time[k]);
    EXPECT_EQ(f.box, truth.box[k]);
    ASSERT_EQ(f.velocity.size(), truth.n);
    for (std::size_t i = 0; i < truth.n; ++i) {
      EXPECT_EQ(f.position[i], truth.position[k][i]) << "frame " << k << " particle " << i;
      EXPECT_EQ(f.velocity[i], truth.velocity[k][i]) << "frame " << k << " particle " << i;
    }
  }
}

bool has_warning(const TrajectoryInfo& info, const std::string& text) {
  for (const std::string& w : info.warnings) {
    if (w.find(text) != std::string::npos) return true;
  }
  return false;
}

TEST(ForeignFiles, LammpsDumpH5md) {
  const TrajectoryReader reader(fixture("foreign_lammps.h5md"));
  const TrajectoryInfo& info = reader.info();
  EXPECT_EQ(info.h5md_version, "1.0");
  EXPECT_EQ(info.creator, "lammps 2Aug2023");  // fixed-length strings
  EXPECT_EQ(info.particles_group, "/particles/all");
  EXPECT_TRUE(info.schema_version.empty());
  EXPECT_TRUE(info.has_image);
  expect_matches_truth(reader, read_truth("foreign_lammps.txt"));
  EXPECT_TRUE(validate_trajectory(fixture("foreign_lammps.h5md")).empty());
}

TEST(ForeignFiles, MDAnalysisH5MDWriter) {
  const TrajectoryReader reader(fixture("foreign_mdanalysis.h5md"));
  const TrajectoryInfo& info = reader.info();
  EXPECT_EQ(info.particles_group, "/particles/trajectory");
  EXPECT_EQ(info.file_dimension, 3);
  EXPECT_FALSE(info.box_is_constant && info.first_box.x() != 10.0);
  EXPECT_TRUE(has_warning(info, "quasi-2D"));
  EXPECT_TRUE(has_warning(info, "float32 times"));
  EXPECT_TRUE(has_warning(info, "float32 data"));
  expect_matches_truth(reader, read_truth("foreign_mdanalysis.txt"));
}

TEST(ForeignFiles, QuasiTwoDimensionalFixedMatrixBox) {
  const TrajectoryReader reader(fixture("foreign_quasi2d.h5md"));
  EXPECT_EQ(reader.info().particles_group, "/particles/atoms");
  EXPECT_EQ(reader.info().diameter, 0.8);
  EXPECT_TRUE(reader.info().box_is_constant);
  EXPECT_FALSE(reader.info().has_image);
  expect_matches_truth(reader, read_truth("foreign_quasi2d.txt"));
}

TEST(ForeignFiles, FixedIntervalStepAndTime) {
  const TrajectoryReader reader(fixture("foreign_scalar_time.h5md"));
  expect_matches_truth(reader, read_truth("foreign_scalar_time.txt"));
  EXPECT_EQ(reader.read_frame(3).step, 5 + 3 * 10);
}

TEST(ForeignFiles, PrefersTheTwoDimensionalGroup) {
  const TrajectoryReader reader(fixture("foreign_two_groups.h5md"));
  EXPECT_EQ(reader.info().particles_group, "/particles/b_disks2d");
  EXPECT_EQ(reader.info().file_dimension, 2);
  EXPECT_FALSE(reader.info().has_velocity);
  EXPECT_EQ(reader.read_frame(1).size(), 3U);
}

TEST(SchemaVersion, OlderAndNewerMinorAreAccepted) {
  EXPECT_EQ(TrajectoryReader(fixture("compat_older_schema.h5md")).info().schema_version, "0.9");
  EXPECT_EQ(TrajectoryReader(fixture("compat_newer_minor.h5md")).info().schema_version, "1.7");
}

struct BadCase {
  const char* file;
  const char* dataset;   ///< the HDF5 path the message must name
  const char* expected;  ///< a piece of the message
};

void PrintTo(const BadCase& c, std::ostream* out) {
  *out << c.file;
}

class BadInput : public ::testing::TestWithParam<BadCase> {};

/// Opening and reading every frame: the first error must name the file and the dataset.
std::string first_error(const std::filesystem::path& path) {
  try {
    const TrajectoryReader reader(path);
    for (std::size_t k = 0; k < reader.frame_count(); ++k) (void)reader.read_frame(k);
  } catch (const FormatError& e) {
    return e.what();
  }
  return "";
}

TEST_P(BadInput, ReaderRefusesNamingFileAndDataset) {
  const BadCase& c = GetParam();
  const auto path = fixture(c.file);
  const std::string message = first_error(path);
  ASSERT_FALSE(message.empty()) << c.file << " was accepted";
  EXPECT_EQ(message.rfind(path.string() + ": " + c.dataset, 0), 0U) << message;
  EXPECT_NE(message.find(c.expected), std::string::npos) << message;
  // validate lists the same problem.
  const auto problems = validate_trajectory(path);
  ASSERT_FALSE(problems.empty());
  bool named = false;
  for (const ValidationProblem& p : problems) named = named || p.hdf5_path == c.dataset;
  EXPECT_TRUE(named) << c.file << ": no problem at " << c.dataset << "; first is "
                     << problems.front().hdf5_path << ": " << problems.front().message;
}

INSTANTIATE_TEST_SUITE_P(
    Fixtures, BadInput,
    ::testing::Values(BadCase{"bad_not_hdf5.h5md", "/", "not an HDF5 file"},
                      BadCase{"bad_truncated.h5md", "/", "truncated"},
                      BadCase{"bad_missing_velocity.h5md", "/particles/disks/velocity",
                              "found nothing"},
                      BadCase{"bad_wrong_shape.h5md", "/particles/disks/position/value",
                              "expected shape [F][N][2], found [5][6][3]"},
                      BadCase{"bad_n_changing.h5md", "/particles/disks/velocity/value",
                              "expected N = 6 particles"},
                      BadCase{"bad_nan.h5md", "/particles/disks/position/value", "found (nan"},
                      BadCase{"bad_inf.h5md", "/particles/disks/velocity/value",
                              "inf) for particle 0 at frame 2"},
                      BadCase{"bad_non_monotonic_time.h5md", "/particles/disks/position/time",
                              "expected strictly increasing times"},
                      BadCase{"bad_newer_schema.h5md", "/h5md/modules/gran@version", "found 2.0"},
                      BadCase{"bad_h5md_version.h5md", "/h5md@version", "found 2.0"},
                      BadCase{"bad_wrong_dtype.h5md", "/particles/disks/position/value",
                              "expected floating-point data, found int64"}),
    [](const ::testing::TestParamInfo<BadCase>& param) {
      std::string name = param.param.file;
      name = name.substr(4, name.find('.') - 4);
      return name;
    });

// --- gran-analyze info / validate: exit codes and messages --------------------------------------

struct CommandResult {
  int status = -1;
  std::string output;  // stdout and stderr
};

CommandResult run(const std::string& arguments) {
  const std::string command = std::string(GRAN_ANALYZE) + " " + arguments + " 2>&1";
  CommandResult r;
  FILE* pipe = popen(command.c_str(), "r");
  char buffer[4096];
  for (std::size_t got; (got = fread(buffer, 1, sizeof buffer, pipe)) > 0;)
    r.output.append(buffer, got);
  const int status = pclose(pipe);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

TEST(Cli, ValidateExitsThreeAndNamesFileAndDataset) {
  const auto bad = fixture("bad_non_monotonic_time.h5md").string();
  const auto good = fixture("gran_sample.h5md").string();
  const CommandResult r = run("validate " + good + " " + bad);
  EXPECT_EQ(r.status, 3) << r.output;
  EXPECT_NE(r.output.find(good + ": ok"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(bad + ": /particles/disks/position/time: expected strictly increasing"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(run("validate " + good).status, 0);
  const auto lammps = fixture("foreign_lammps.h5md").string();
  const CommandResult foreign = run("validate " + lammps);
  EXPECT_EQ(foreign.status, 0) << foreign.output;
  EXPECT_NE(foreign.output.find(lammps + ": ok (foreign H5MD"), std::string::npos)
      << foreign.output;
}

TEST(Cli, InfoSummarisesAndFailsOnBadData) {
  const CommandResult ok = run("info " + fixture("gran_sample.h5md").string());
  EXPECT_EQ(ok.status, 0) << ok.output;
  for (const std::string& text :
       {"gran schema " + schema_version(), std::string("N = 6 in /particles/disks"),
        std::string("frames:       5"), std::string("restitution:  paper (epsilon = 0.8)"),
        std::string("collisions:   25 logged")}) {
    EXPECT_NE(ok.output.find(text), std::string::npos) << text << " missing in\n" << ok.output;
  }
  const CommandResult foreign = run("info " + fixture("foreign_mdanalysis.h5md").string());
  EXPECT_EQ(foreign.status, 0) << foreign.output;
  EXPECT_NE(foreign.output.find("foreign file"), std::string::npos) << foreign.output;
  EXPECT_NE(foreign.output.find("quasi-2D"), std::string::npos) << foreign.output;
  const CommandResult bad = run("info " + fixture("bad_missing_velocity.h5md").string());
  EXPECT_EQ(bad.status, 3) << bad.output;
  EXPECT_NE(bad.output.find("bad_missing_velocity.h5md: /particles/disks/velocity: expected"),
            std::string::npos)
      << bad.output;
  EXPECT_EQ(bad.output.find("HDF5-DIAG"), std::string::npos) << "HDF5 error stack leaked";
  EXPECT_EQ(run("info").status, 2);  // usage: no file given
}

// --- MDAnalysis reads our files: same values, same minimum-image distances -------------------

void expect_mdanalysis_agrees(const std::string& readback) {
  const TrajectoryReader reader(fixture("gran_sample.h5md"));
  std::ifstream in(fixture(readback));
  ASSERT_TRUE(in) << readback;
  std::size_t frames = 0, n = 0;
  in >> frames >> n;
  ASSERT_EQ(frames, reader.frame_count());
  ASSERT_EQ(n, reader.info().particle_count);
  for (std::size_t k = 0; k < frames; ++k) {
    const Frame f = reader.read_frame(k);
    double t = 0, lx = 0, ly = 0, lz = 0;
    in >> t >> lx >> ly >> lz;
    // MDAnalysis keeps float64 times but float32 boxes, positions and velocities: compare the
    // latter at float32 resolution (relative 2^-23 of the largest magnitude, here L = 25).
    EXPECT_EQ(t, f.time);
    const double tol = 25.0 * std::ldexp(1.0, -23);
    EXPECT_NEAR(lx, f.box.x(), tol);
    EXPECT_NEAR(ly, f.box.y(), tol);
    EXPECT_GT(lz, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
      double x, y, z, vx, vy, vz;
      in >> x >> y >> z >> vx >> vy >> vz;
      EXPECT_NEAR(x, f.position[i].x(), tol);
      EXPECT_NEAR(y, f.position[i].y(), tol);
      EXPECT_EQ(z, 0.0);
      EXPECT_NEAR(vx, f.velocity[i].x(), 1e-6 * std::max(1.0, std::abs(f.velocity[i].x())));
      EXPECT_NEAR(vy, f.velocity[i].y(), 1e-6 * std::max(1.0, std::abs(f.velocity[i].y())));
      EXPECT_EQ(vz, 0.0);
    }
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j) {
        double d_mda = 0;
        in >> d_mda;
        Eigen::Vector2d d = f.position[i] - f.position[j];
        for (int a = 0; a < 2; ++a) d[a] -= f.box[a] * std::round(d[a] / f.box[a]);
        // float32 coordinates: a few ulps of L per component.
        EXPECT_NEAR(d_mda, d.norm(), 4 * tol) << "frame " << k << " pair " << i << "," << j;
      }
    }
  }
}

TEST(MDAnalysis, ReadsOurViewWithSameValuesAndDistances) {
  expect_mdanalysis_agrees("mda_sample.txt");
}

TEST(MDAnalysis, ViewStillLoadsAfterH5repack) {
  expect_mdanalysis_agrees("mda_repacked.txt");
}

}  // namespace
}  // namespace gran::formats
