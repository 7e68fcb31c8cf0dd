// One writer per output: the lock of an output name (formats::OutputLock) and how gran-sim
// respects it in a fresh run, --overwrite and --resume; a symbolic link as -o. Runs the real
// gran-sim binary, as test_sim_run's cases.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <climits>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <thread>
#include <variant>
#include <vector>

#include "gran/formats/output_lock.hpp"
#include "gran/formats/parameter_keys.hpp"
#include "gran/formats/trajectory_reader.hpp"
#include "gran/formats/validation.hpp"
#include "gran_sim_process.hpp"
#include "sim_test_support.hpp"

namespace gran::sim {
namespace {

using formats::OutputBusy;
using formats::OutputLock;
using test::read_text;
using test::Result;
using test::run_gran_sim;
using test::with;

std::string this_host() {
  char name[HOST_NAME_MAX + 1] = {};
  ::gethostname(name, sizeof name - 1);
  return name;
}

std::filesystem::path lock_of(const std::filesystem::path& file) {
  std::filesystem::path lock = file;
  lock += ".lock";
  return lock;
}

std::vector<std::string> small_run(const std::filesystem::path& out) {
  return {"--particles", "200", "--packing", "0.5", "--equilibrate", "5", "--seed", "11",
          "--frames",    "4",   "--quiet",   "-o",  out.string()};
}

bool has(const Result& r, const std::string& text) {
  return r.error_output.find(text) != std::string::npos;
}

TEST(OutputLock, ASecondLockOfTheSameOutputNamesTheHolderUntilTheFirstIsReleased) {
  test::TempDir dir;
  const auto file = dir / "run.h5md";
  std::optional<OutputLock> first(OutputLock::acquire(file));
  EXPECT_TRUE(first->enforced()) << first->why_not();
  EXPECT_EQ(first->lock_file(), lock_of(file));
  EXPECT_TRUE(std::filesystem::exists(lock_of(file)));
  // In the same process too: the lock belongs to the open file, not to the process.
  try {
    (void)OutputLock::acquire(file);
    ADD_FAILURE() << "a second lock of " << file << " was granted";
  } catch (const OutputBusy& busy) {
    EXPECT_EQ(busy.holder().pid, static_cast<long>(::getpid()));
    EXPECT_EQ(busy.holder().host, this_host());
    EXPECT_EQ(busy.lock_file(), lock_of(file));
  }
  first.reset();
  EXPECT_FALSE(std::filesystem::exists(lock_of(file))) << "the lock file is left behind";
  const OutputLock again = OutputLock::acquire(file);
  EXPECT_TRUE(again.enforced());
}

TEST(OutputLock, ALockFileLeftByAKilledWriterIsTakenOver) {
  test::TempDir dir;
  const auto file = dir / "run.h5md";
  std::ofstream(lock_of(file)) << "999999 elsewhere\n";  // what a SIGKILLed writer leaves
  const OutputLock lock = OutputLock::acquire(file);
  EXPECT_TRUE(lock.enforced());
  EXPECT_EQ(read_text(lock_of(file)), std::to_string(::getpid()) + " " + this_host() + "\n");
}

TEST(OutputLock, ALinkAndItsTargetShareOneLock) {
  test::TempDir dir;
  const auto target = dir / "run.h5md";
  const auto link = dir / "link.h5md";
  std::filesystem::create_symlink(target.filename(), link);
  const OutputLock lock = OutputLock::acquire(target);
  EXPECT_THROW((void)OutputLock::acquire(link), OutputBusy);
}

TEST(GranSimOutput, ARunRefusesAnOutputAnotherWriterHoldsLockedAndWritesNothing) {
  test::TempDir dir;
  const auto file = dir / "run.h5md";
  const auto other = dir / "other.h5md";
  ASSERT_EQ(run_gran_sim(small_run(other), dir / "err").exit_code, 0);
  const std::string before = read_text(other);
  // The holder is this test: the refusal must name its pid and host.
  const std::string holder = "process " + std::to_string(::getpid()) + " on host " + this_host();
  {
    const OutputLock fresh = OutputLock::acquire(file);
    const OutputLock existing = OutputLock::acquire(other);
    const Result r = run_gran_sim(small_run(file), dir / "err");
    EXPECT_EQ(r.exit_code, 2) << r.error_output;
    EXPECT_TRUE(has(r, "-o " + file.string() + ": another gran-sim (" + holder + ") is writing " +
                           file.string() + " and holds its lock " + lock_of(file).string()))
        << r.error_output;
    EXPECT_TRUE(has(r, "kill -INT " + std::to_string(::getpid()))) << r.error_output;
    EXPECT_FALSE(std::filesystem::exists(file));
    std::filesystem::path partial = file;
    partial += ".partial";
    EXPECT_FALSE(std::filesystem::exists(partial));

    const Result overwrite = run_gran_sim(with(small_run(other), {"--overwrite"}), dir / "err");
    EXPECT_EQ(overwrite.exit_code, 2) << overwrite.error_output;
    EXPECT_TRUE(has(overwrite, "another gran-sim (" + holder + ")")) << overwrite.error_output;
    EXPECT_TRUE(has(overwrite, "--overwrite does not replace a file being written"))
        << overwrite.error_output;

    const Result resume =
        run_gran_sim({"--resume", other.string(), "--frames", "6", "--quiet"}, dir / "err");
    EXPECT_EQ(resume.exit_code, 2) << resume.error_output;
    EXPECT_TRUE(has(resume, "--resume " + other.string() + ": another gran-sim (" + holder + ")"))
        << resume.error_output;
    EXPECT_EQ(read_text(other), before) << "a refused run changed " << other;
  }
  // Released: the same commands run, and leave no lock file.
  EXPECT_EQ(run_gran_sim(small_run(file), dir / "err").exit_code, 0);
  EXPECT_EQ(
      run_gran_sim({"--resume", other.string(), "--frames", "6", "--quiet"}, dir / "err").exit_code,
      0);
  EXPECT_FALSE(std::filesystem::exists(lock_of(file)));
  EXPECT_FALSE(std::filesystem::exists(lock_of(other)));
}

TEST(GranSimOutput, ASecondGranSimOnARunningOutputIsRefusedAndTheFirstRunIsIntact) {
  test::TempDir dir;
  const auto file = dir / "run.h5md";
  const auto args = [&](const std::string& seed) {
    return std::vector<std::string>{"--particles",   "400", "--frames",   "100000",
                                    "--equilibrate", "1",   "--seed",     seed,
                                    "--quiet",       "-o",  file.string()};
  };
  const pid_t first = test::spawn_gran_sim(args("5"), dir / "first.err");
  ASSERT_GT(first, 0);
  // The lock is taken before anything else: wait until it names the first gran-sim.
  const std::string record = std::to_string(first) + " " + this_host() + "\n";
  const auto start = std::chrono::steady_clock::now();
  while (read_text(lock_of(file)) != record &&
         std::chrono::steady_clock::now() - start < std::chrono::seconds(60)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_EQ(read_text(lock_of(file)), record);
  const std::string holder =
      "another gran-sim (process " + std::to_string(first) + " on host " + this_host() + ")";
  for (const std::vector<std::string>& second : {args("6"), with(args("6"), {"--overwrite"})}) {
    const Result r = run_gran_sim(second, dir / "err");
    EXPECT_EQ(r.exit_code, 2) << r.error_output;
    EXPECT_TRUE(has(r, holder)) << r.error_output;
  }
  ASSERT_EQ(::kill(first, SIGINT), 0);
  const auto [status, seconds] = test::wait_at_most(first, std::chrono::seconds(60));
  ASSERT_TRUE(WIFEXITED(status)) << "still running " << seconds << " s after SIGINT";
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGINT) << read_text(dir / "first.err");
  // The first run's file, whole: its seed, every frame readable.
  EXPECT_TRUE(formats::validate_trajectory(file).empty());
  const formats::TrajectoryReader reader(file);
  const auto seed = reader.parameter(std::string(formats::parameter_keys::seed));
  ASSERT_TRUE(seed && std::holds_alternative<std::int64_t>(*seed));
  EXPECT_EQ(std::get<std::int64_t>(*seed), 5);
  EXPECT_FALSE(std::filesystem::exists(lock_of(file)));
}

TEST(GranSimOutput, ASymbolicLinkAsOutputIsRefusedNamingItsTarget) {
  test::TempDir dir;
  const auto dangling = dir / "dangling.h5md";
  std::filesystem::create_symlink("nowhere.h5md", dangling);
  const Result r = run_gran_sim(small_run(dangling), dir / "err");
  EXPECT_EQ(r.exit_code, 2) << r.error_output;
  EXPECT_TRUE(has(
      r, "-o " + dangling.string() + ": is a symbolic link to nowhere.h5md, which does not exist"))
      << r.error_output;
  EXPECT_TRUE(has(r, "give -o " + (dir / "nowhere.h5md").string())) << r.error_output;
  EXPECT_TRUE(std::filesystem::is_symlink(std::filesystem::symlink_status(dangling)));
  EXPECT_FALSE(std::filesystem::exists(dir / "nowhere.h5md"));

  // A link to an existing run: refused with --overwrite too, the run left as it was.
  const auto target = dir / "run.h5md";
  ASSERT_EQ(run_gran_sim(small_run(target), dir / "err").exit_code, 0);
  const std::string before = read_text(target);
  const auto link = dir / "link.h5md";
  std::filesystem::create_symlink(target, link);
  const Result live = run_gran_sim(with(small_run(link), {"--overwrite"}), dir / "err");
  EXPECT_EQ(live.exit_code, 2) << live.error_output;
  EXPECT_TRUE(
      has(live, "-o " + link.string() + ": is a symbolic link to " + target.string() + "; "))
      << live.error_output;
  EXPECT_TRUE(std::filesystem::is_symlink(std::filesystem::symlink_status(link)));
  EXPECT_EQ(read_text(target), before);
  // Resuming through the link continues the run in its target.
  const Result resumed =
      run_gran_sim({"--resume", link.string(), "--frames", "6", "--quiet"}, dir / "err");
  EXPECT_EQ(resumed.exit_code, 0) << resumed.error_output;
  EXPECT_EQ(formats::TrajectoryReader(target).frame_count(), 6U);
}

}  // namespace
}  // namespace gran::sim
