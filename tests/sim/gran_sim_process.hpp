#pragma once
// Running the gran-sim binary from a test (GRAN_SIM_EXE): in the foreground with its exit code
// and stderr, or in the background to signal it; and comparing two of its trajectories bit for
// bit.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "gran/formats/trajectory_reader.hpp"

namespace gran::sim::test {

struct Result {
  int exit_code = -1;
  std::string error_output;
};

/// Runs gran-sim with `args`, waits, returns the exit code and stderr.
inline Result run_gran_sim(const std::vector<std::string>& args, const std::filesystem::path& err) {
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

inline std::vector<std::string> with(std::vector<std::string> args,
                                     const std::vector<std::string>& more) {
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

/// Starts gran-sim in the background (stderr to `err` if given); returns its pid.
inline pid_t spawn_gran_sim(const std::vector<std::string>& args,
                            const std::filesystem::path& err = {}) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (!err.empty()) {
      const int fd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd < 0 || ::dup2(fd, STDERR_FILENO) < 0) ::_exit(126);
    }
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
inline bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

/// Every frame, observable, collision record and checkpoint bit-identical.
inline void expect_same_trajectory(const std::filesystem::path& a, const std::filesystem::path& b) {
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

inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Waits for `pid` at most `limit`; kills it (SIGKILL) if it is still running then, so a
/// regression fails the test instead of hanging it. Returns the wait status and the time taken.
inline std::pair<int, double> wait_at_most(pid_t pid, std::chrono::seconds limit) {
  const auto start = std::chrono::steady_clock::now();
  int status = 0;
  while (::waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() - start > limit) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return {status, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()};
}

}  // namespace gran::sim::test
