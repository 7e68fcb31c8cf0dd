// A writer killed with SIGKILL at a random moment leaves a file that opens and holds every
// frame it had completed (write_frame returned), and that reopen() can continue.
// The writer is tests/formats/crash_writer.cpp, run as a child process.

#include <gtest/gtest.h>
#include <hdf5.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "../common/temp_dir.hpp"
#include "gran/formats/trajectory_reader.hpp"
#include "gran/formats/trajectory_writer.hpp"
#include "sample_trajectory.hpp"

extern char** environ;
// HDF5's checksum of metadata blocks (Jenkins' lookup3), which libhdf5 exports but does not
// declare in its public headers; the test uses it to rewrite a superblock field consistently.
extern "C" std::uint32_t H5_checksum_metadata(const void* data, std::size_t len,
                                              std::uint32_t initval);

namespace gran::formats {
namespace {

constexpr std::size_t n = 300;  // about 10 kB of particle data per frame

struct Child {
  pid_t pid = -1;
  int out = -1;  // read end of the child's stdout
};

Child spawn_writer(const std::vector<std::string>& args) {
  int fds[2];
  EXPECT_EQ(pipe(fds), 0);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_addclose(&actions, fds[0]);
  std::vector<char*> argv;
  std::string program = GRAN_CRASH_WRITER;
  argv.push_back(program.data());
  std::vector<std::string> copy = args;
  for (std::string& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  Child child;
  EXPECT_EQ(posix_spawn(&child.pid, program.c_str(), &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  close(fds[1]);
  child.out = fds[0];
  return child;
}

/// Reads the child's output until it has reported at least `frames` frames (or ended).
/// Returns everything read so far.
std::string read_until(int fd, std::size_t frames, std::string text) {
  const auto reported = [&] {
    const std::size_t at = text.rfind("frame ");
    const std::size_t end = text.find('\n', at);
    if (at == std::string::npos || end == std::string::npos) return std::size_t{0};
    return static_cast<std::size_t>(std::stoul(text.substr(at + 6, end - at - 6)));
  };
  char buffer[4096];
  while (reported() < frames) {
    const ssize_t got = read(fd, buffer, sizeof buffer);
    if (got <= 0) break;
    text.append(buffer, static_cast<std::size_t>(got));
  }
  return text;
}

/// Last complete "frame K" line in `text`.
std::size_t last_reported(const std::string& text) {
  std::size_t end = text.rfind('\n');
  if (end == std::string::npos) return 0;
  const std::size_t start = text.rfind("frame ", end);
  if (start == std::string::npos) return 0;
  return static_cast<std::size_t>(std::stoul(text.substr(start + 6, end - start - 6)));
}

/// Runs the writer, kills it after its first frame plus `delay`, returns the frames it reported.
std::size_t run_and_kill(const std::vector<std::string>& args, std::size_t first_frames,
                         std::chrono::milliseconds delay) {
  Child child = spawn_writer(args);
  std::string text = read_until(child.out, first_frames, "");
  std::this_thread::sleep_for(delay);
  kill(child.pid, SIGKILL);
  int status = 0;
  waitpid(child.pid, &status, 0);
  EXPECT_TRUE(WIFSIGNALED(status)) << "the writer ended before it was killed: " << text;
  char buffer[4096];
  for (ssize_t got; (got = read(child.out, buffer, sizeof buffer)) > 0;) {
    text.append(buffer, static_cast<std::size_t>(got));
  }
  close(child.out);
  return last_reported(text);
}

/// Every frame of the file equals what crash_writer writes for that index.
void expect_frames_intact(const std::filesystem::path& path, std::size_t reported) {
  const TrajectoryReader reader(path);
  std::string warnings;
  for (const std::string& w : reader.info().warnings) warnings += w + "\n";
  SCOPED_TRACE("reader warnings: " + warnings);
  // A kill after write_frame returned but before "frame K" was printed leaves one more frame.
  EXPECT_GE(reader.frame_count(), reported);
  EXPECT_LE(reader.frame_count(), reported + 1);
  const std::vector<double> energy = reader.observable("kinetic_energy");
  for (std::size_t k = 0; k < reader.frame_count(); ++k) {
    const Frame frame = reader.read_frame(k);
    const Frame expected = testing::sample_frame(n, 25.0, static_cast<std::int64_t>(k),
                                                 0.5 * static_cast<double>(k) + 0.125,
                                                 static_cast<std::uint32_t>(k + 1));
    ASSERT_EQ(frame.time, expected.time) << k;
    ASSERT_EQ(frame.position, expected.position) << k;
    ASSERT_EQ(frame.velocity, expected.velocity) << k;
    ASSERT_EQ(energy[k], static_cast<double>(k));
    ASSERT_EQ(reader.checkpoint(k), (std::vector<std::uint64_t>{k, k * k, k + 7}));
  }
  // crash_writer logs 5 collisions before each frame; complete frames keep theirs.
  EXPECT_GE(reader.info().collision_count, 5 * reader.frame_count());
}

TEST(CrashSafety, KilledWriterLeavesEveryCompletedFrame) {
  test_support::TempDir dir;
  std::mt19937 rng(20261212);  // fixed seed: the kill moments are reproducible up to timing
  std::uniform_int_distribution<int> delay_ms(0, 150);
  // GRAN_CRASH_KILLS=2000 turns this into the stress measurement quoted in data-schema/on-disk.md.
  const char* kills = std::getenv("GRAN_CRASH_KILLS");
  const int runs = kills != nullptr ? std::atoi(kills) : 6;
  for (int run = 0; run < runs; ++run) {
    const auto path = dir / ("killed" + std::to_string(run) + ".h5md");
    const auto delay = std::chrono::milliseconds(delay_ms(rng));
    const std::size_t reported =
        run_and_kill({path.string(), std::to_string(n), "100000000"}, 1, delay);
    SCOPED_TRACE("run " + std::to_string(run) + ", killed after " + std::to_string(delay.count()) +
                 " ms, " + std::to_string(reported) + " frames");
    ASSERT_GE(reported, 1U);
    expect_frames_intact(path, reported);
    std::filesystem::remove(path);
  }
}

TEST(CrashSafety, KilledFileCanBeReopenedAndKilledAgain) {
  test_support::TempDir dir;
  const auto path = dir / "resumed.h5md";
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> delay_ms(0, 100);
  std::size_t reported = run_and_kill({path.string(), std::to_string(n), "100000000"}, 1,
                                      std::chrono::milliseconds(delay_ms(rng)));
  for (int round = 0; round < 3; ++round) {
    const std::size_t keep = TrajectoryReader(path).frame_count();
    ASSERT_GE(keep, reported);
    reported = run_and_kill(
        {path.string(), std::to_string(n), "100000000", "--reopen", std::to_string(keep)}, keep + 1,
        std::chrono::milliseconds(delay_ms(rng)));
    SCOPED_TRACE("round " + std::to_string(round) + ": kept " + std::to_string(keep) +
                 ", reported " + std::to_string(reported));
    expect_frames_intact(path, reported);
  }
}

TEST(CrashSafety, StaleEndOfAllocationIsReadAndRepairedOnReopen) {
  // A writer killed inside H5Fflush could leave the superblock's end of allocation (EOA) below
  // metadata already rewritten, before the driver ordered its writes (seen in kill tests:
  // "addr overflow ... eoa = ..."); files of that time are still read and resumed. Made here
  // deterministically: 6 frames, then the EOA of the version-2 superblock (8 bytes at offset 28,
  // covered by the superblock's checksum at offset 44) set to where the last frame's position
  // chunk starts. Plain read-only HDF5 then fails on the positions; TrajectoryReader reads all
  // 6 frames, and reopen() continues the file.
  test_support::TempDir dir;
  const auto path = dir / "stale.h5md";
  {
    TrajectoryWriter writer = TrajectoryWriter::create(path, testing::sample_header(n));
    for (std::size_t k = 0; k < 6; ++k) testing::write_crash_frame(writer, n, k);
    writer.close();
  }
  // The last frame's position chunk: the new EOA ends just before it.
  haddr_t chunk = HADDR_UNDEF;
  {
    const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    const hid_t d = H5Dopen2(file, "/particles/disks/position/value", H5P_DEFAULT);
    const hsize_t offset[3] = {5, 0, 0};
    unsigned filter_mask = 0;
    hsize_t bytes = 0;
    H5Dget_chunk_info_by_coord(d, offset, &filter_mask, &chunk, &bytes);
    H5Dclose(d);
    H5Fclose(file);
  }
  ASSERT_NE(chunk, HADDR_UNDEF);
  const std::uint64_t size = std::filesystem::file_size(path);
  {
    std::FILE* f = std::fopen(path.c_str(), "r+b");
    ASSERT_NE(f, nullptr);
    unsigned char superblock[48];
    ASSERT_EQ(std::fread(superblock, 1, sizeof superblock, f), sizeof superblock);
    ASSERT_EQ(superblock[8], 2) << "expected superblock version 2";
    std::uint64_t eoa = 0;
    std::memcpy(&eoa, superblock + 28, sizeof eoa);
    ASSERT_EQ(eoa, size) << "expected the EOA at offset 28";
    eoa = chunk;
    std::memcpy(superblock + 28, &eoa, sizeof eoa);
    const std::uint32_t checksum = H5_checksum_metadata(superblock, 44, 0);
    std::memcpy(superblock + 44, &checksum, sizeof checksum);
    ASSERT_EQ(std::fseek(f, 0, SEEK_SET), 0);
    ASSERT_EQ(std::fwrite(superblock, 1, sizeof superblock, f), sizeof superblock);
    std::fclose(f);
  }
  {
    // The damage is real: HDF5's default read-only open cannot read the last frame.
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    bool readable = false;
    if (file >= 0) {
      const hid_t d = H5Dopen2(file, "/particles/disks/position/value", H5P_DEFAULT);
      if (d >= 0) {
        std::vector<double> all(6 * 2 * n);
        readable = H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, all.data()) >= 0;
        H5Dclose(d);
      }
      H5Fclose(file);
    }
    ASSERT_FALSE(readable) << "the shortened EOA did not hide anything; the test proves nothing";
  }
  expect_frames_intact(path, 6);
  EXPECT_EQ(TrajectoryReader(path).frame_count(), 6U);
  {
    TrajectoryWriter writer = TrajectoryWriter::reopen(path, 6);
    for (std::size_t k = 6; k < 9; ++k) testing::write_crash_frame(writer, n, k);
    writer.close();
  }
  expect_frames_intact(path, 9);
  EXPECT_EQ(TrajectoryReader(path).frame_count(), 9U);
}

}  // namespace
}  // namespace gran::formats
