// Round trip: what TrajectoryWriter writes, TrajectoryReader returns bit for bit; reopen()
// truncates and continues; write_results produces the documented HDF5 and CSV layouts.

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>

#include "../common/temp_dir.hpp"
#include "gran/formats/error.hpp"
#include "gran/formats/result_writer.hpp"
#include "gran/formats/trajectory_reader.hpp"
#include "gran/formats/trajectory_writer.hpp"
#include "gran/formats/validation.hpp"
#include "sample_trajectory.hpp"

namespace gran::formats {
namespace {

using test_support::TempDir;
using testing::sample_frame;
using testing::sample_header;

constexpr std::size_t n = 7;
constexpr double box = 12.5;

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

void expect_same(const Frame& expected, const Frame& actual) {
  EXPECT_EQ(expected.step, actual.step);
  EXPECT_TRUE(same_bits(expected.time, actual.time));
  EXPECT_TRUE(same_bits(expected.box.x(), actual.box.x()));
  EXPECT_TRUE(same_bits(expected.box.y(), actual.box.y()));
  ASSERT_EQ(expected.size(), actual.size());
  ASSERT_EQ(expected.velocity.size(), actual.velocity.size());
  ASSERT_EQ(expected.image.size(), actual.image.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    for (int a = 0; a < 2; ++a) {
      EXPECT_TRUE(same_bits(expected.position[i][a], actual.position[i][a])) << i;
      EXPECT_TRUE(same_bits(expected.velocity[i][a], actual.velocity[i][a])) << i;
      EXPECT_EQ(expected.image[i][a], actual.image[i][a]) << i;
    }
  }
}

std::vector<CollisionRecord> sample_collisions(double t0, std::size_t count) {
  std::vector<CollisionRecord> records;
  for (std::size_t k = 0; k < count; ++k) {
    const double u = 0.1 + 0.01 * static_cast<double>(k);
    records.push_back({t0 + 0.01 * static_cast<double>(k), static_cast<std::int32_t>(k % n),
                       static_cast<std::int32_t>((k + 1) % n), u, 1.5 * u, 0.8, 0.9 * u});
  }
  return records;
}

/// Writes `frames` frames (time 0.5 k + 0.125), 3 collisions before each frame.
std::vector<Frame> write_sample(const std::filesystem::path& path, std::size_t frames) {
  TrajectoryWriter writer = TrajectoryWriter::create(path, sample_header(n));
  std::vector<Frame> written;
  for (std::size_t k = 0; k < frames; ++k) {
    const double t = 0.5 * static_cast<double>(k) + 0.125;
    Frame f = sample_frame(n, box, static_cast<std::int64_t>(10 * k), t,
                           static_cast<std::uint32_t>(k + 1));
    const auto records = sample_collisions(t - 0.1, 3);
    writer.append_collisions(records);
    const double observables[2] = {1.0 / 3.0 + static_cast<double>(k), static_cast<double>(3 * k)};
    const std::uint64_t state[3] = {k, ~std::uint64_t{0} - k, 0x0123456789abcdefULL};
    writer.write_frame(f, observables, state);
    written.push_back(std::move(f));
  }
  EXPECT_EQ(writer.frames_written(), frames);
  writer.close();
  return written;
}

TEST(RoundTrip, FramesObservablesParametersAreBitIdentical) {
  TempDir dir;
  const auto path = dir / "run.h5";
  const std::vector<Frame> written = write_sample(path, 5);

  const TrajectoryReader reader(path);
  const TrajectoryInfo& info = reader.info();
  EXPECT_EQ(info.h5md_version, "1.1");
  EXPECT_EQ(info.schema_version, schema_version());
  EXPECT_EQ(info.creator, "gran test 1.2.3");
  EXPECT_EQ(info.particles_group, "/particles/disks");
  EXPECT_EQ(info.file_dimension, 2);
  EXPECT_EQ(info.particle_count, n);
  ASSERT_EQ(reader.frame_count(), 5U);
  EXPECT_TRUE(info.has_velocity);
  EXPECT_TRUE(info.has_image);
  EXPECT_TRUE(info.box_is_constant);
  EXPECT_EQ(info.diameter, 1.0);
  EXPECT_EQ(info.first_time, 0.125);
  EXPECT_EQ(info.last_time, 2.125);
  EXPECT_TRUE(info.warnings.empty());
  for (std::size_t k = 0; k < written.size(); ++k) expect_same(written[k], reader.read_frame(k));

  EXPECT_EQ(reader.observable_names(),
            (std::vector<std::string>{"kinetic_energy", "interval_collisions"}));
  const std::vector<double> energy = reader.observable("kinetic_energy");
  ASSERT_EQ(energy.size(), 5U);
  EXPECT_TRUE(same_bits(energy[2], 1.0 / 3.0 + 2.0));
  EXPECT_FALSE(reader.has_observable("temperature"));
  EXPECT_THROW((void)reader.observable("temperature"), FormatError);

  EXPECT_EQ(reader.parameters(), sample_header(n).parameters);
  EXPECT_EQ(std::get<double>(*reader.parameter("restitution/epsilon")), 0.8);
  EXPECT_FALSE(reader.parameter("no/such/key").has_value());

  ASSERT_TRUE(reader.has_collision_log());
  EXPECT_EQ(info.collision_count, 15U);
  const auto records = reader.read_collisions(3, 6);
  const auto expected = sample_collisions(0.5 + 0.125 - 0.1, 3);
  ASSERT_EQ(records.size(), 3U);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_TRUE(same_bits(records[k].time, expected[k].time));
    EXPECT_EQ(records[k].i, expected[k].i);
    EXPECT_EQ(records[k].j, expected[k].j);
    EXPECT_TRUE(same_bits(records[k].impulse, expected[k].impulse));
    EXPECT_TRUE(same_bits(records[k].relative_speed, expected[k].relative_speed));
  }
  EXPECT_EQ(reader.read_collisions(14).size(), 1U);
  EXPECT_EQ(reader.checkpoint(4),
            (std::vector<std::uint64_t>{4, ~std::uint64_t{0} - 4, 0x0123456789abcdefULL}));
  EXPECT_THROW((void)reader.read_frame(5), FormatError);
}

TEST(RoundTrip, ReopenTruncatesSeriesAndCollisionsThenAppends) {
  TempDir dir;
  const auto path = dir / "run.h5";
  const std::vector<Frame> written = write_sample(path, 5);
  {
    TrajectoryWriter writer = TrajectoryWriter::reopen(path, 2);
    EXPECT_EQ(writer.frames_written(), 2U);
    Frame f = sample_frame(n, box, 99, 0.75, 42);
    const double observables[2] = {7.0, 8.0};
    const std::uint64_t state[3] = {1, 2, 3};
    // A frame that does not come after the kept ones is refused.
    Frame early = f;
    early.time = 0.5;
    EXPECT_THROW(writer.write_frame(early, observables, state), FormatError);
    writer.write_frame(f, observables, state);
    writer.close();
    const TrajectoryReader reader(path);
    ASSERT_EQ(reader.frame_count(), 3U);
    expect_same(written[0], reader.read_frame(0));
    expect_same(written[1], reader.read_frame(1));
    expect_same(f, reader.read_frame(2));
    EXPECT_EQ(reader.observable("interval_collisions")[2], 8.0);
    // Frame 1 is at t = 0.625; collisions at 0.025.. and 0.525.. are kept (6 rows).
    EXPECT_EQ(reader.info().collision_count, 6U);
    for (const CollisionRecord& r : reader.read_collisions()) EXPECT_LE(r.time, 0.625);
  }
  EXPECT_THROW((void)TrajectoryWriter::reopen(path, 4), FormatError);
  TrajectoryWriter::reopen(path, 0).close();
  const TrajectoryReader empty(path);
  EXPECT_EQ(empty.frame_count(), 0U);
  EXPECT_EQ(empty.info().collision_count, 0U);
}

TEST(RoundTrip, WriterRefusesInconsistentFrames) {
  TempDir dir;
  TrajectoryWriter writer = TrajectoryWriter::create(dir / "bad.h5", sample_header(n));
  Frame f = sample_frame(n, box, 0, 1.0, 1);
  const double observables[2] = {0.0, 0.0};
  const std::uint64_t state[3] = {0, 0, 0};
  Frame short_frame = f;
  short_frame.position.pop_back();
  EXPECT_THROW(writer.write_frame(short_frame, observables, state), FormatError);
  EXPECT_THROW(writer.write_frame(f, std::span<const double>(observables, 1), state), FormatError);
  EXPECT_THROW(writer.write_frame(f, observables, {}), FormatError);
  writer.write_frame(f, observables, state);
  writer.close();
  EXPECT_THROW(writer.close(), FormatError);
  try {
    (void)TrajectoryWriter::create(dir / "no/such/dir/x.h5", sample_header(n));
    FAIL() << "expected FormatError";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("no/such/dir/x.h5"), std::string::npos);
  }
}

ResultSet sample_results() {
  ResultSet set;
  set.kind = "corr";
  set.provenance = {{"command_line", std::string("gran-analyze corr run.h5")},
                    {"inputs", std::string("run.h5")}};
  set.tables.push_back({"run0/correlation",
                        {{"L", 12.5}, {"frames", std::int64_t{4}}},
                        {{"r", "sigma", "bin centre", {0.5, 1.5}},
                         {"g", "1", "pair correlation, with a comma", {1.25, 0.1}}}});
  set.tables.push_back(
      {"run1/correlation", {}, {{"r", "sigma", "bin centre", {0.5}}, {"g", "1", "g", {2.0}}}});
  return set;
}

TEST(ResultWriter, HdfLayoutReadsBack) {
  TempDir dir;
  const auto path = dir / "corr.h5";
  write_results(path, sample_results());
  EXPECT_FALSE(std::filesystem::exists(dir / "corr.h5.tmp"));
  // The file is plain HDF5 that the trajectory reader refuses by name (it is not H5MD).
  try {
    const TrajectoryReader reader(path);
    FAIL() << "a result file is not a trajectory";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find(path.string() + ": /h5md: expected"), std::string::npos);
  }
}

std::string file_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(ResultWriter, CsvLayoutIsOneTablePerFile) {
  TempDir dir;
  const auto path = dir / "corr.csv";
  write_results(path, sample_results());
  const std::string main = file_text(path);
  EXPECT_EQ(main.rfind("# gran_result kind=corr schema_version=" + schema_version(), 0), 0u)
      << main;
  EXPECT_NE(main.find("# provenance inputs = run.h5\n"), std::string::npos);
  EXPECT_NE(main.find("# file corr.csv table run0/correlation\n"
                      "# file corr.run1.correlation.csv table run1/correlation\n"),
            std::string::npos)
      << main;
  EXPECT_NE(main.find("# table run0/correlation attribute L = 12.5\n"), std::string::npos);
  EXPECT_NE(main.find("# table run0/correlation column r unit=sigma : bin centre\n"),
            std::string::npos);
  // After the comment lines: the column names, then the rows, nothing else.
  EXPECT_NE(main.find("\nr,g\n0.5,1.25\n1.5,0.10000000000000001\n"), std::string::npos);
  EXPECT_EQ(main.find("run1"), main.find("run1.correlation.csv table run1/correlation"));

  const std::string other = file_text(dir / "corr.run1.correlation.csv");
  EXPECT_NE(other.find("# main corr.csv\n# table run1/correlation"), std::string::npos) << other;
  EXPECT_NE(other.find("\nr,g\n0.5,2\n"), std::string::npos) << other;
  EXPECT_EQ(other.find("provenance"), std::string::npos);
  // No temporary is left behind.
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()),
                          std::filesystem::directory_iterator()),
            2);
}

TEST(ResultWriter, CsvNonFiniteValuesAreReadableWords) {
  TempDir dir;
  ResultSet set = sample_results();
  set.tables.resize(1);
  set.tables[0].columns[1].values = {-std::numeric_limits<double>::quiet_NaN(),
                                     -std::numeric_limits<double>::infinity()};
  write_results(dir / "x.csv", set);
  EXPECT_NE(file_text(dir / "x.csv").find("\nr,g\n0.5,nan\n1.5,-inf\n"), std::string::npos);
}

TEST(ResultWriter, CsvRewriteRemovesTheTablesItNoLongerHas) {
  TempDir dir;
  const auto path = dir / "corr.csv";
  write_results(path, sample_results());
  std::ofstream(dir / "corr.mine.csv") << "a user's file\n";
  ResultSet one = sample_results();
  one.tables.resize(1);
  write_results(path, one);
  EXPECT_FALSE(std::filesystem::exists(dir / "corr.run1.correlation.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir / "corr.mine.csv"));
  EXPECT_EQ(file_text(path).find("run1"), std::string::npos);
}

TEST(ResultWriter, CsvRefusesTablesThatCannotBeFiles) {
  TempDir dir;
  ResultSet clash = sample_results();
  clash.tables[1].name = "run0.correlation";
  clash.tables.push_back(clash.tables[1]);
  clash.tables[1].name = "run0/correlation/x";
  clash.tables[2].name = "run0.correlation.x";
  try {
    write_results(dir / "x.csv", clash);
    FAIL() << "expected invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'run0.correlation.x' would be written to"),
              std::string::npos)
        << e.what();
  }
  ResultSet spaced = sample_results();
  spaced.tables[1].name = "run 1";
  EXPECT_THROW(write_results(dir / "x.csv", spaced), std::invalid_argument);
  ResultSet hashed = sample_results();
  hashed.tables[0].columns[0].name = "#r";
  EXPECT_THROW(write_results(dir / "x.csv", hashed), std::invalid_argument);
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

TEST(ResultWriter, RefusesBadInput) {
  TempDir dir;
  EXPECT_THROW(write_results(dir / "x.txt", sample_results()), std::invalid_argument);
  ResultSet uneven = sample_results();
  uneven.tables[0].columns[1].values.pop_back();
  try {
    write_results(dir / "x.h5", uneven);
    FAIL() << "expected invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("/run0/correlation/g: expected 2 values"),
              std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

}  // namespace
}  // namespace gran::formats
