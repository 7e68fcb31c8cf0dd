// gran-sim's parameters from the command line: no run overwritten by mistake, seeds and stops
// in range, --resume options checked against the stored run and its extensions said, and the
// `.partial` of a run killed before frame 0 cleaned up. Runs the real gran-sim binary.

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "gran/formats/trajectory_reader.hpp"
#include "gran_sim_process.hpp"
#include "sim_test_support.hpp"

namespace gran::sim {
namespace {

using test::read_text;
using test::Result;
using test::run_gran_sim;
using test::with;

/// A run of a second or less: N = 200, 4 frames.
std::vector<std::string> small_run(const std::filesystem::path& out,
                                   const std::string& seed = "11") {
  return {"--particles", "200", "--packing",       "0.5", "--equilibrate", "5",  "--seed",    seed,
          "--frames",    "4",   "--collision-log", "all", "--quiet",       "-o", out.string()};
}

std::string bytes_of(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::size_t frames_of(const std::filesystem::path& file) {
  return formats::TrajectoryReader(file).frame_count();
}

TEST(GranSimCli, AnExistingOutputIsRefusedUnlessOverwriteIsGiven) {
  test::TempDir dir;
  const auto file = dir / "run.h5";
  ASSERT_EQ(run_gran_sim(small_run(file), dir / "err").exit_code, 0);
  const std::string before = bytes_of(file);
  // Read-only or not, the file stays as it was.
  for (const bool read_only : {false, true}) {
    if (read_only) {
      ASSERT_EQ(::chmod(file.c_str(), 0444), 0);
    }
    const Result r = run_gran_sim(small_run(file, "12"), dir / "err");
    EXPECT_EQ(r.exit_code, 2) << r.error_output;
    EXPECT_NE(r.error_output.find("-o " + file.string() + ": the file exists"), std::string::npos)
        << r.error_output;
    EXPECT_NE(r.error_output.find("--overwrite"), std::string::npos) << r.error_output;
    EXPECT_EQ(bytes_of(file), before);
  }
  ASSERT_EQ(::chmod(file.c_str(), 0644), 0);
  const Result r = run_gran_sim(with(small_run(file, "12"), {"--overwrite"}), dir / "err");
  EXPECT_EQ(r.exit_code, 0) << r.error_output;
  EXPECT_NE(bytes_of(file), before);
  EXPECT_EQ(std::get<std::int64_t>(*formats::TrajectoryReader(file).parameter("seed")), 12);
}

TEST(GranSimCli, SeedsOutsideZeroTo2Pow63Minus1AreRefused) {
  test::TempDir dir;
  const auto file = dir / "run.h5";
  for (const std::string seed : {"-1", "99999999999999999999999", "9223372036854775808",
                                 "18446744073709551615", "0x10", "010", "1.5", ""}) {
    const Result r = run_gran_sim(small_run(file, seed), dir / "err");
    EXPECT_EQ(r.exit_code, 2) << seed << ": " << r.error_output;
    EXPECT_NE(r.error_output.find("--seed"), std::string::npos) << r.error_output;
    EXPECT_FALSE(std::filesystem::exists(file)) << seed;
  }
  const Result top = run_gran_sim(small_run(file, "9223372036854775807"), dir / "err");
  ASSERT_EQ(top.exit_code, 0) << top.error_output;
  EXPECT_EQ(std::get<std::int64_t>(*formats::TrajectoryReader(file).parameter("seed")),
            std::int64_t{9223372036854775807});
}

TEST(GranSimCli, ZeroStopsAreRefused) {
  test::TempDir dir;
  const auto file = dir / "run.h5";
  const std::vector<std::string> base = {"--particles", "200", "--quiet", "-o", file.string()};
  for (const std::string option : {"--frames", "--duration", "--collisions-per-particle"}) {
    for (const std::string value : {"0", "-3"}) {
      const Result r = run_gran_sim(with(base, {option, value}), dir / "err");
      EXPECT_EQ(r.exit_code, 2) << option << " " << value;
      EXPECT_NE(r.error_output.find(option + ": expected a positive number"), std::string::npos)
          << r.error_output;
      EXPECT_FALSE(std::filesystem::exists(file));
    }
  }
}

TEST(GranSimCli, ResumeRefusesOptionsThatContradictTheStoredRun) {
  test::TempDir dir;
  const auto file = dir / "run.h5";
  ASSERT_EQ(run_gran_sim(small_run(file), dir / "err").exit_code, 0);
  const std::string before = bytes_of(file);
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--particles", "300"},
       "--particles 300: the run in " + file.string() + " has --particles 200"},
      {{"--packing", "0.4"}, "--packing 0.4: the run in " + file.string() + " has --packing 0.5"},
      {{"--seed", "12"}, "--seed 12: the run in " + file.string() + " has --seed 11"},
      {{"--restitution", "elastic"}, "has --restitution paper"},
      {{"--forcing", "boltzmann", "--bath-temperature", "1"}, "has --forcing none"},
      {{"--frame-interval", "0.5"}, "has --frame-interval 1"},
      {{"--collision-log", "none"}, "has --collision-log all"},
      {{"-o", (dir / "other.h5").string()}, "-o " + (dir / "other.h5").string()},
      {{"--overwrite"}, "--overwrite"},
  };
  for (const auto& [options, expected] : cases) {
    const Result r = run_gran_sim(
        with({"--resume", file.string(), "--frames", "6", "--quiet"}, options), dir / "err");
    EXPECT_EQ(r.exit_code, 2) << options.front() << ": " << r.error_output;
    EXPECT_NE(r.error_output.find(expected), std::string::npos) << r.error_output;
    EXPECT_EQ(bytes_of(file), before) << options.front();
  }
  // Repeating stored values is no contradiction.
  const Result same = run_gran_sim({"--resume", file.string(), "--frames", "6", "--particles",
                                    "200", "--seed", "11", "-o", file.string(), "--quiet"},
                                   dir / "err");
  EXPECT_EQ(same.exit_code, 0) << same.error_output;
  EXPECT_EQ(frames_of(file), 6U);
}

TEST(GranSimCli, ResumeSaysWhatAnExtensionDoesAndRefusesAStopTheFileIsPast) {
  test::TempDir dir;
  const auto file = dir / "run.h5";
  ASSERT_EQ(run_gran_sim(small_run(file), dir / "err").exit_code, 0);
  const std::string before = bytes_of(file);

  // Past the stop: refused, the file untouched.
  const Result past = run_gran_sim({"--resume", file.string(), "--frames", "2"}, dir / "err");
  EXPECT_EQ(past.exit_code, 2) << past.error_output;
  EXPECT_NE(past.error_output.find("--frames 2: " + file.string() + " already holds 4 frames"),
            std::string::npos)
      << past.error_output;
  EXPECT_NE(past.error_output.find("give more than 4 frames"), std::string::npos);
  // At the stop: nothing to do, said even under --quiet.
  for (const std::vector<std::string>& stop :
       {std::vector<std::string>{"--frames", "4"}, std::vector<std::string>{}}) {
    const Result at = run_gran_sim(with({"--resume", file.string(), "--quiet"}, stop), dir / "err");
    EXPECT_EQ(at.exit_code, 0) << at.error_output;
    EXPECT_NE(at.error_output.find("nothing to do: " + file.string() +
                                   " already holds the 4 frames of --frames 4"),
              std::string::npos)
        << at.error_output;
  }
  EXPECT_EQ(bytes_of(file), before);

  // An extension: said, then done.
  const Result more = run_gran_sim({"--resume", file.string(), "--frames", "7"}, dir / "err");
  EXPECT_EQ(more.exit_code, 0) << more.error_output;
  EXPECT_NE(more.error_output.find("resuming " + file.string() +
                                   " after frame 3 (t = 3 sigma/v0) up to --frames 7: 3 more "
                                   "frames, to t = 6 sigma/v0; this extends the run, whose "
                                   "stop was --frames 4"),
            std::string::npos)
      << more.error_output;
  EXPECT_EQ(frames_of(file), 7U);
  // By duration: --duration 8 is frames 0 .. 8.
  const Result longer = run_gran_sim({"--resume", file.string(), "--duration", "8"}, dir / "err");
  EXPECT_EQ(longer.exit_code, 0) << longer.error_output;
  EXPECT_NE(longer.error_output.find("up to --duration 8 (9 frames): 2 more frames"),
            std::string::npos)
      << longer.error_output;
  EXPECT_EQ(frames_of(file), 9U);
}

TEST(GranSimCli, AnInterruptedExtensionContinuesToItsOwnStop) {
  // Extended to 10^6 frames and stopped: a plain --resume continues to that stop, not to the
  // fresh run's 4 frames.
  test::TempDir dir;
  const auto file = dir / "run.h5";
  ASSERT_EQ(run_gran_sim(small_run(file), dir / "err").exit_code, 0);
  auto stop_after = [&](const std::vector<std::string>& args, std::chrono::seconds wait) {
    const pid_t pid = test::spawn_gran_sim(args, dir / "err");
    std::this_thread::sleep_for(wait);
    ::kill(pid, SIGTERM);
    return test::wait_at_most(pid, std::chrono::seconds(60)).first;
  };
  int status = stop_after({"--resume", file.string(), "--frames", "1000000", "--quiet"},
                          std::chrono::seconds(2));
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 128 + SIGTERM) << read_text(dir / "err");
  const std::size_t frames = frames_of(file);
  status = stop_after({"--resume", file.string(), "--quiet"}, std::chrono::seconds(2));
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGTERM) << read_text(dir / "err");
  EXPECT_GT(frames_of(file), frames);
}

TEST(GranSimCli, APartialLeftBeforeFrameZeroIsRemovedAndSaid) {
  test::TempDir dir;
  const auto file = dir / "run.h5";
  std::filesystem::path partial = file;
  partial += ".partial";
  std::ofstream(partial) << "a half-made file";
  std::vector<std::string> args = small_run(file);
  args.erase(std::find(args.begin(), args.end(), "--quiet"));
  const Result r = run_gran_sim(args, dir / "err");
  EXPECT_EQ(r.exit_code, 0) << r.error_output;
  EXPECT_FALSE(std::filesystem::exists(partial));
  EXPECT_NE(r.error_output.find("removed " + partial.string() +
                                ", left by a gran-sim killed before frame 0"),
            std::string::npos)
      << r.error_output;
  EXPECT_EQ(frames_of(file), 4U);
}

}  // namespace
}  // namespace gran::sim
