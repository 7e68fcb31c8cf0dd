// gran-sim end to end: determinism, bit-for-bit --resume (also of a SIGKILLed run), clean stop
// on SIGTERM, and refusal of bad parameters before any work. Runs the real gran-sim binary.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "gran/formats/trajectory_reader.hpp"
#include "gran/formats/validation.hpp"
#include "sim_test_support.hpp"

namespace gran::sim {
namespace {

/// A small paper-restitution run (N = 600, nu = 0.5) that logs every 3rd collision.
std::vector<std::string> run_args(const std::string& interval = "0.5",
                                  const std::string& seed = "42") {
  return {"--particles", "600",  "--packing",        "0.5",    "--restitution", "paper",
          "--forcing",   "none", "--frame-interval", interval, "--equilibrate", "20",
          "--seed",      seed,   "--collision-log",  "3",      "--quiet"};
}

struct Result {
  int exit_code = -1;
  std::string error_output;
};

/// Runs gran-sim with `args`, waits, returns the exit code and stderr.
Result run_gran_sim(const std::vector<std::string>& args, const std::filesystem::path& err) {
  std::string command = GRAN_SIM_EXE;
  for (const auto& a : args) command += " '" + a + "'";
  command += " 2> '" + err.string() + "'";
  const int status = std::system(command.c_str());
  Result r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(err);
  std::stringstream s;
  s << in.rdbuf();
  r.error_output = s.str();
  return r;
}

std::vector<std::string> with(std::vector<std::string> args, const std::vector<std::string>& more) {
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

/// Starts gran-sim in the background; returns its pid.
pid_t spawn_gran_sim(const std::vector<std::string>& args) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> argv;
    std::string exe = GRAN_SIM_EXE;
    argv.push_back(exe.data());
    std::vector<std::string> copy = args;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(exe.c_str(), argv.data());
    ::_exit(127);
  }
  return pid;
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

/// Every frame, observable, collision record and checkpoint bit-identical.
void expect_same_trajectory(const std::filesystem::path& a, const std::filesystem::path& b) {
  const formats::TrajectoryReader ra(a), rb(b);
  ASSERT_EQ(ra.frame_count(), rb.frame_count());
  EXPECT_TRUE(same_bits(ra.times(), rb.times()));
  for (std::size_t f = 0; f < ra.frame_count(); ++f) {
    const formats::Frame fa = ra.read_frame(f), fb = rb.read_frame(f);
    ASSERT_TRUE(same_bits(fa.position, fb.position)) << "positions of frame " << f;
    ASSERT_TRUE(same_bits(fa.velocity, fb.velocity)) << "velocities of frame " << f;
    ASSERT_TRUE(same_bits(fa.image, fb.image)) << "images of frame " << f;
    ASSERT_TRUE(same_bits(ra.checkpoint(f), rb.checkpoint(f))) << "checkpoint of frame " << f;
  }
  ASSERT_EQ(ra.observable_names(), rb.observable_names());
  for (const auto& name : ra.observable_names()) {
    EXPECT_TRUE(same_bits(ra.observable(name), rb.observable(name))) << name;
  }
  const auto ca = ra.read_collisions(), cb = rb.read_collisions();
  ASSERT_EQ(ca.size(), cb.size());
  for (std::size_t k = 0; k < ca.size(); ++k) {
    ASSERT_EQ(std::memcmp(&ca[k], &cb[k], sizeof(formats::CollisionRecord)), 0) << "record " << k;
  }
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

TEST(GranSim, KilledRunIsReadableAndResumable) {
  test::TempDir dir;
  const auto killed = dir / "killed.h5";
  const pid_t pid =
      spawn_gran_sim(with(run_args("0.05"), {"--frames", "1000000", "-o", killed.string()}));
  ASSERT_GT(pid, 0);
  std::this_thread::sleep_for(std::chrono::seconds(2));
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  int status = 0;
  ::waitpid(pid, &status, 0);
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

TEST(GranSim, SigtermFinishesTheFrameAndExits143) {
  test::TempDir dir;
  const auto file = dir / "term.h5";
  const pid_t pid =
      spawn_gran_sim(with(run_args("0.05"), {"--frames", "1000000", "-o", file.string()}));
  ASSERT_GT(pid, 0);
  std::this_thread::sleep_for(std::chrono::seconds(2));
  ASSERT_EQ(::kill(pid, SIGTERM), 0);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGTERM);
  EXPECT_TRUE(formats::validate_trajectory(file).empty());
  EXPECT_GE(formats::TrajectoryReader(file).frame_count(), 1U);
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
