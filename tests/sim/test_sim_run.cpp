// gran-sim end to end: determinism, bit-for-bit --resume (also of a SIGKILLed run), clean stop
// on SIGTERM, and refusal of bad parameters before any work. Runs the real gran-sim binary.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "gran/formats/trajectory_reader.hpp"
#include "gran/formats/validation.hpp"
#include "gran_sim_process.hpp"
#include "sim_test_support.hpp"

namespace gran::sim {
namespace {

using test::expect_same_trajectory;
using test::read_text;
using test::Result;
using test::run_gran_sim;
using test::same_bits;
using test::spawn_gran_sim;
using test::wait_at_most;
using test::with;

/// A small paper-restitution run (N = 600, nu = 0.5) that logs every 3rd collision.
std::vector<std::string> run_args(const std::string& interval = "0.5",
                                  const std::string& seed = "42") {
  return {"--particles", "600",  "--packing",        "0.5",    "--restitution", "paper",
          "--forcing",   "none", "--frame-interval", interval, "--equilibrate", "20",
          "--seed",      seed,   "--collision-log",  "3",      "--quiet"};
}

TEST(GranSim, SameSeedGivesBitIdenticalFiles) {
  test::TempDir dir;
  ASSERT_EQ(
      run_gran_sim(with(run_args(), {"--frames", "8", "-o", (dir / "a.h5").string()}), dir / "err")
          .exit_code,
      0);
  ASSERT_EQ(
      run_gran_sim(with(run_args(), {"--frames", "8", "-o", (dir / "b.h5").string()}), dir / "err")
          .exit_code,
      0);
  expect_same_trajectory(dir / "a.h5", dir / "b.h5");
  EXPECT_GT(formats::TrajectoryReader(dir / "a.h5").read_collisions().size(), 100U);
  EXPECT_TRUE(formats::validate_trajectory(dir / "a.h5").empty());
  // A different seed gives a different run (the comparison above can fail).
  ASSERT_EQ(
      run_gran_sim(with(run_args("0.5", "43"), {"--frames", "8", "-o", (dir / "c.h5").string()}),
                   dir / "err")
          .exit_code,
      0);
  EXPECT_FALSE(same_bits(formats::TrajectoryReader(dir / "a.h5").read_frame(7).position,
                         formats::TrajectoryReader(dir / "c.h5").read_frame(7).position));
}

TEST(GranSim, ResumeIsBitForBitTheUninterruptedRun) {
  test::TempDir dir;
  const auto whole = dir / "whole.h5", part = dir / "part.h5";
  ASSERT_EQ(run_gran_sim(with(run_args(), {"--frames", "12", "-o", whole.string()}), dir / "err")
                .exit_code,
            0);
  ASSERT_EQ(
      run_gran_sim(with(run_args(), {"--frames", "5", "-o", part.string()}), dir / "err").exit_code,
      0);
  const Result resumed =
      run_gran_sim({"--resume", part.string(), "--frames", "12", "--quiet"}, dir / "err");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.error_output;
  expect_same_trajectory(whole, part);
}

TEST(GranSim, ResumeRecordsWhoContinuedTheRunAndFromWhichFrame) {
  test::TempDir dir;
  const auto file = dir / "run.h5";
  ASSERT_EQ(
      run_gran_sim(with(run_args(), {"--frames", "3", "-o", file.string()}), dir / "err").exit_code,
      0);
  EXPECT_TRUE(formats::TrajectoryReader(file).parameters().count("resume/1/first_frame") == 0);
  ASSERT_EQ(
      run_gran_sim({"--resume", file.string(), "--frames", "5", "--quiet"}, dir / "err").exit_code,
      0);
  // Nothing left to do: no frames, so no record.
  ASSERT_EQ(run_gran_sim({"--resume", file.string(), "--quiet"}, dir / "err").exit_code, 0);
  ASSERT_EQ(
      run_gran_sim({"--resume", file.string(), "--frames", "7", "--quiet"}, dir / "err").exit_code,
      0);
  const formats::TrajectoryReader reader(file);
  EXPECT_EQ(reader.frame_count(), 7U);
  const formats::Parameters p = reader.parameters();
  const auto integer = [&p](const std::string& key) {
    return p.count(key) == 1 ? std::get<std::int64_t>(p.at(key)) : -1;
  };
  const auto text = [&p](const std::string& key) {
    return p.count(key) == 1 ? std::get<std::string>(p.at(key)) : std::string("(none)");
  };
  EXPECT_EQ(integer("resume/1/first_frame"), 3);
  EXPECT_EQ(integer("resume/1/stop/frames"), 5);
  EXPECT_EQ(integer("resume/2/first_frame"), 5);
  EXPECT_EQ(integer("resume/2/stop/frames"), 7);
  EXPECT_EQ(p.count("resume/3/first_frame"), 0U);
  EXPECT_NE(text("resume/2/command_line").find("--resume " + file.string() + " --frames 7"),
            std::string::npos)
      << text("resume/2/command_line");
  EXPECT_EQ(text("resume/1/software"),
            text("software/version") + " (" + text("software/git_commit") + ")");
  EXPECT_EQ(text("resume/1/date").size(), 20U) << text("resume/1/date");  // 2026-12-16T18:00:00Z
  EXPECT_TRUE(formats::validate_trajectory(file).empty());

  // Stopped by collisions per particle: a resume at the stop writes neither frames nor a
  // record; one to a later stop records it.
  const auto by_collisions = dir / "collisions.h5";
  ASSERT_EQ(run_gran_sim(
                with(run_args(), {"--collisions-per-particle", "2", "-o", by_collisions.string()}),
                dir / "err")
                .exit_code,
            0);
  const std::size_t frames = formats::TrajectoryReader(by_collisions).frame_count();
  ASSERT_EQ(run_gran_sim({"--resume", by_collisions.string(), "--quiet"}, dir / "err").exit_code,
            0);
  EXPECT_EQ(formats::TrajectoryReader(by_collisions).frame_count(), frames);
  EXPECT_EQ(formats::TrajectoryReader(by_collisions).parameters().count("resume/1/first_frame"),
            0U);
  ASSERT_EQ(run_gran_sim(
                {"--resume", by_collisions.string(), "--collisions-per-particle", "4", "--quiet"},
                dir / "err")
                .exit_code,
            0);
  const formats::Parameters q = formats::TrajectoryReader(by_collisions).parameters();
  EXPECT_EQ(std::get<std::int64_t>(q.at("resume/1/first_frame")),
            static_cast<std::int64_t>(frames));
  EXPECT_EQ(std::get<double>(q.at("resume/1/stop/collisions_per_particle")), 4.0);
}

/// Starts run_args("0.05") for a million frames, writing `file`, sends it `signal` two seconds
/// later and waits for it: its wait status in `status`.
void run_until_signal(const std::filesystem::path& file, int signal, int& status) {
  const pid_t pid =
      spawn_gran_sim(with(run_args("0.05"), {"--frames", "1000000", "-o", file.string()}));
  ASSERT_GT(pid, 0);
  std::this_thread::sleep_for(std::chrono::seconds(2));
  ASSERT_EQ(::kill(pid, signal), 0);
  ::waitpid(pid, &status, 0);
}

TEST(GranSim, KilledRunIsReadableAndResumable) {
  test::TempDir dir;
  const auto killed = dir / "killed.h5";
  int status = 0;
  ASSERT_NO_FATAL_FAILURE(run_until_signal(killed, SIGKILL, status));
  ASSERT_TRUE(WIFSIGNALED(status));

  std::size_t frames = 0;
  {
    const formats::TrajectoryReader reader(killed);
    frames = reader.frame_count();
    ASSERT_GE(frames, 1U);
    const formats::Frame last = reader.read_frame(frames - 1);
    ASSERT_EQ(last.size(), 600U);
    for (const auto& r : last.position) ASSERT_TRUE(r.allFinite());
  }
  // Resumed to a few frames more, it equals the run that was never killed.
  const std::string total = std::to_string(frames + 3);
  const Result resumed =
      run_gran_sim({"--resume", killed.string(), "--frames", total, "--quiet"}, dir / "err");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.error_output;
  const auto whole = dir / "whole.h5";
  ASSERT_EQ(
      run_gran_sim(with(run_args("0.05"), {"--frames", total, "-o", whole.string()}), dir / "err")
          .exit_code,
      0);
  expect_same_trajectory(whole, killed);
}

TEST(GranSim, SigtermClosesTheFileAndExits143) {
  test::TempDir dir;
  const auto file = dir / "term.h5";
  int status = 0;
  ASSERT_NO_FATAL_FAILURE(run_until_signal(file, SIGTERM, status));
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGTERM);
  EXPECT_TRUE(formats::validate_trajectory(file).empty());
  EXPECT_GE(formats::TrajectoryReader(file).frame_count(), 1U);
}

/// Every frame of `file` complete: N finite positions and velocities.
void expect_complete_frames(const std::filesystem::path& file, std::size_t n) {
  EXPECT_TRUE(formats::validate_trajectory(file).empty());
  const formats::TrajectoryReader reader(file);
  for (std::size_t f = 0; f < reader.frame_count(); ++f) {
    const formats::Frame frame = reader.read_frame(f);
    ASSERT_EQ(frame.position.size(), n) << "frame " << f;
    ASSERT_EQ(frame.velocity.size(), n) << "frame " << f;
    for (std::size_t i = 0; i < n; ++i) {
      ASSERT_TRUE(frame.position[i].allFinite() && frame.velocity[i].allFinite())
          << "frame " << f << " particle " << i;
    }
  }
}

/// A gas that collapses inelastically: constant e = 0.3 without forcing.
std::vector<std::string> collapse_args(const std::filesystem::path& file) {
  return {"--particles",   "400", "--packing", "0.5",  "--restitution", "constant",
          "--epsilon",     "0.3", "--forcing", "none", "--frames",      "1000",
          "--equilibrate", "10",  "--seed",    "3",    "--quiet",       "-o",
          file.string()};
}

TEST(GranSim, InelasticCollapseIsReportedWithExit4) {
  test::TempDir dir;
  const auto file = dir / "collapse.h5";
  const pid_t pid = spawn_gran_sim(collapse_args(file), dir / "err");
  ASSERT_GT(pid, 0);
  // Detection takes min(1000 N, 1e8) = 4e5 collisions after the clock stalls: well under a
  // second; 60 s only bounds a regression (before the fix this run never ended).
  const auto [status, seconds] = wait_at_most(pid, std::chrono::seconds(60));
  ASSERT_TRUE(WIFEXITED(status)) << "still running after " << seconds << " s";
  const std::string err = read_text(dir / "err");
  EXPECT_EQ(WEXITSTATUS(status), 4) << err;
  EXPECT_LT(seconds, 20.0);
  EXPECT_NE(err.find("inelastic collapse"), std::string::npos) << err;
  EXPECT_NE(err.find("--restitution constant --epsilon 0.3"), std::string::npos) << err;
  EXPECT_NE(err.find("--restitution paper"), std::string::npos) << err;
  expect_complete_frames(file, 400);
  const formats::TrajectoryReader reader(file);
  EXPECT_GE(reader.frame_count(), 1U);
  EXPECT_LT(reader.frame_count(), 1000U);
}

/// Sends SIGTERM to gran-sim `pid` after `delay` and expects it to exit with 128 + SIGTERM
/// within 30 s; `seconds` gets how long it took.
void expect_sigterm_exit(pid_t pid, std::chrono::seconds delay, double& seconds) {
  ASSERT_GT(pid, 0);
  std::this_thread::sleep_for(delay);
  ASSERT_EQ(::kill(pid, SIGTERM), 0);
  const auto [status, waited] = wait_at_most(pid, std::chrono::seconds(30));
  seconds = waited;
  ASSERT_TRUE(WIFEXITED(status)) << "still running " << waited << " s after SIGTERM";
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGTERM);
}

TEST(GranSim, SigtermInsideALongFrameStopsAtOnce) {
  // An elastic gas (its temperature stays 1) whose frame 1 needs 1e5 sigma/v0, i.e. about 1e9
  // collisions (minutes): only the in-frame check can stop this run in time.
  test::TempDir dir;
  const auto file = dir / "long.h5";
  const pid_t pid =
      spawn_gran_sim({"--particles", "600", "--packing", "0.5", "--restitution", "elastic",
                      "--forcing", "none", "--frame-interval", "1e5", "--equilibrate", "20",
                      "--frames", "3", "--quiet", "-o", file.string()},
                     dir / "err");
  double seconds = 0.0;
  ASSERT_NO_FATAL_FAILURE(expect_sigterm_exit(pid, std::chrono::seconds(2), seconds));
  // The check runs every 2^18 events (well under 0.1 s here); 2 s allows for a loaded machine.
  EXPECT_LT(seconds, 2.0);
  expect_complete_frames(file, 600);
  EXPECT_EQ(formats::TrajectoryReader(file).frame_count(), 1U);  // frame 1 was discarded
  EXPECT_NE(read_text(dir / "err").find("--resume " + file.string()), std::string::npos);
}

TEST(GranSim, SigtermBeforeFrameZeroSaysNoFileWasWritten) {
  test::TempDir dir;
  const auto file = dir / "never.h5";
  // Equilibration for 1e9 collisions per particle: interrupted long before frame 0.
  const pid_t pid =
      spawn_gran_sim({"--particles", "600", "--packing", "0.5", "--restitution", "paper",
                      "--forcing", "none", "--equilibrate", "1e9", "--quiet", "-o", file.string()},
                     dir / "err");
  double seconds = 0.0;
  ASSERT_NO_FATAL_FAILURE(expect_sigterm_exit(pid, std::chrono::seconds(1), seconds));
  EXPECT_FALSE(std::filesystem::exists(file));
  const std::string err = read_text(dir / "err");
  EXPECT_NE(err.find("no file was written"), std::string::npos) << err;
  EXPECT_EQ(err.find("--resume"), std::string::npos) << err;
}

TEST(GranSim, RefusesBadParametersBeforeAnyWork) {
  test::TempDir dir;
  const auto out = (dir / "never.h5").string();
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--particles", "-5", "--packing", "0.5", "-o", out}, "--particles"},
      {{"--particles", "100", "--packing", "0.95", "-o", out}, "--packing"},
      {{"--particles", "100", "--packing", "0.5", "--epsilon", "1.5", "-o", out}, "--epsilon"},
      {{"--particles", "100", "--packing", "0.5", "--restitution", "constant", "--epsilon", "-0.1",
        "-o", out},
       "--epsilon"},
      {{"--box", "2", "--packing", "0.5", "-o", out}, "--box"},
      {{"--particles", "100", "--box", "20", "-o", out}, "--particles / --box"},
      {{"--particles", "100", "--frame-interval", "0", "-o", out}, "--frame-interval"},
      {{"--particles", "100", "--frames", "5", "--duration", "3", "-o", out}, "--duration"},
      {{"--particles", "100", "--collision-log", "sometimes", "-o", out}, "--collision-log"},
      {{"--particles", "100", "-o", (dir / "no" / "such" / "dir" / "x.h5").string()}, "-o"},
      {{"--particles", "100", "--restitution", "plastic", "-o", out}, "--restitution"},
  };
  for (const auto& [args, option] : cases) {
    const Result r = run_gran_sim(args, dir / "err");
    EXPECT_EQ(r.exit_code, 2) << option << ": " << r.error_output;
    EXPECT_NE(r.error_output.find(option), std::string::npos) << r.error_output;
    EXPECT_FALSE(std::filesystem::exists(out)) << option;
  }
  // A file that is not a gran-sim trajectory cannot be resumed: exit 3, named.
  std::ofstream(dir / "junk.h5") << "not hdf5";
  const Result r = run_gran_sim({"--resume", (dir / "junk.h5").string()}, dir / "err");
  EXPECT_EQ(r.exit_code, 3) << r.error_output;
  EXPECT_NE(r.error_output.find("junk.h5"), std::string::npos) << r.error_output;
}

}  // namespace
}  // namespace gran::sim
