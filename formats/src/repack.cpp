// repack_trajectory: h5repack on a copy without the view's virtual datasets, then the view
// rebuilt by the writer's own layout code (trajectory_writer_layout.cpp).

#include "gran/formats/repack.hpp"

#include <fcntl.h>
#include <sys/statvfs.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <system_error>

#include "gran/formats/child_process.hpp"
#include "gran/formats/error.hpp"
#include "gran/formats/output_lock.hpp"
#include "gran/formats/removed_on_signal.hpp"
#include "gran/formats/trajectory_reader.hpp"
#include "gran/formats/validation.hpp"
#include "hdf5_io.hpp"
#include "layout.hpp"
#include "trajectory_writer_layout.hpp"

namespace gran::formats {

namespace {

namespace fs = std::filesystem;

const char* const view_series[] = {"/position/value", "/velocity/value", "/box/edges/value"};

/// The h5repack of the HDF5 gran was built with (found at configure time), else the first on
/// PATH.
std::string h5repack_program() {
  const std::string configured = GRAN_H5REPACK_PROGRAM;
  std::error_code ec;
  if (!configured.empty() && fs::exists(configured, ec)) return configured;
  return "h5repack";
}

/// h5repack's options whose value is the next argument (h5repack --help).
bool takes_value(const std::string& option) {
  static const char* const options[] = {"-c", "-d", "-s", "-m", "-e", "-u", "-b", "-M", "-t",
                                        "-a", "-q", "-z", "-f", "-l", "-P", "-T", "-G"};
  for (const char* o : options) {
    if (option == o) return true;
  }
  return false;
}

/// Refuses file names and what gran fixes among h5repack's options; throws
/// std::invalid_argument.
void check_options(const std::vector<std::string>& options) {
  for (std::size_t k = 0; k < options.size(); ++k) {
    const std::string& option = options[k];
    const bool sets_strategy = option.rfind("-S", 0) == 0 || option.rfind("--fs_strategy", 0) == 0;
    if (sets_strategy) {
      throw std::invalid_argument(
          "h5repack option '" + option +
          "': repack sets the free-space strategy itself (-S NONE, as gran-sim's files have, "
          "which their crash safety needs)");
    }
    if (option == "-i" || option == "-o" || option.rfind("--infile", 0) == 0 ||
        option.rfind("--outfile", 0) == 0 || option.empty() || option.front() != '-') {
      throw std::invalid_argument("h5repack option '" + option +
                                  "': expected options only; the input and output are repack's "
                                  "own FILE and -o");
    }
    if (takes_value(option)) ++k;  // its value, e.g. GZIP=9 after -f
  }
}

struct ProcessResult {
  int status = 0;  ///< as from waitpid
  std::string output;
};

/// Runs `argv` (searched on PATH) with stdout and stderr captured; throws std::invalid_argument
/// if the program cannot be started. The child dies with this process (a repack stopped by a
/// signal leaves no h5repack writing on).
ProcessResult run(const std::vector<std::string>& argv) {
  std::array<int, 2> pipe_fds{};
  if (::pipe2(pipe_fds.data(), O_CLOEXEC) != 0) {
    throw std::system_error(errno, std::generic_category(), "pipe for " + argv.front());
  }
  pid_t pid = -1;
  try {
    pid = start_child(argv, -1, pipe_fds[1], pipe_fds[1]);
  } catch (...) {
    ::close(pipe_fds[0]);
    ::close(pipe_fds[1]);
    throw;
  }
  ::close(pipe_fds[1]);
  ProcessResult result;
  std::array<char, 4096> buffer{};
  for (;;) {
    const ssize_t got = ::read(pipe_fds[0], buffer.data(), buffer.size());
    if (got > 0) {
      result.output.append(buffer.data(), static_cast<std::size_t>(got));
    } else if (got == 0 || errno != EINTR) {
      break;
    }
  }
  ::close(pipe_fds[0]);
  while (::waitpid(pid, &result.status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(result.status) && WEXITSTATUS(result.status) == 127 &&
      result.output.rfind("cannot run: ", 0) == 0) {
    throw std::invalid_argument("expected to run " + argv.front() +
                                ", found: " + result.output.substr(12) +
                                " (h5repack is in Debian's package hdf5-tools)");
  }
  return result;
}

/// The last lines of a program's output, for a message.
std::string tail(const std::string& text) {
  constexpr std::size_t keep = 600;
  std::string t = text.size() > keep ? "..." + text.substr(text.size() - keep) : text;
  while (!t.empty() && (t.back() == '\n' || t.back() == ' ')) t.pop_back();
  return t.empty() ? "(no output)" : t;
}

std::string joined(const std::vector<std::string>& words) {
  std::string s;
  for (const std::string& w : words) s += (s.empty() ? "" : " ") + w;
  return s;
}

fs::path parent_of(const fs::path& path) {
  return path.has_parent_path() ? path.parent_path() : fs::path(".");
}

/// Throws std::invalid_argument unless `output` may be written: not the input, not a symbolic
/// link, not an existing file unless `overwrite`, in an existing directory.
void check_output(const RepackRequest& request) {
  std::error_code ec;
  if (request.output.empty() || !request.output.has_filename()) {
    throw std::invalid_argument("-o '" + request.output.string() + "': expected a file name");
  }
  if (fs::is_directory(request.output, ec)) {
    throw std::invalid_argument("-o " + request.output.string() +
                                ": expected a file name, found a directory");
  }
  if (fs::is_symlink(fs::symlink_status(request.output, ec))) {
    throw std::invalid_argument("-o " + request.output.string() +
                                ": expected a file name, found a symbolic link; give its target");
  }
  if (fs::exists(request.output, ec)) {
    if (fs::equivalent(request.input, request.output, ec)) {
      throw std::invalid_argument("-o " + request.output.string() +
                                  ": expected a new file, found the input itself");
    }
    if (!request.overwrite) {
      throw std::invalid_argument("-o " + request.output.string() +
                                  ": the file exists; --overwrite replaces it");
    }
  }
  const fs::path directory = parent_of(request.output);
  if (!fs::is_directory(directory, ec)) {
    throw std::invalid_argument("-o " + request.output.string() +
                                ": expected an existing directory '" + directory.string() +
                                "', found none");
  }
}

/// Throws FormatError naming the first problem (and their count) of `path`.
void require_valid(const fs::path& path, const std::string& what, const ProgressOptions& progress) {
  const std::vector<ValidationProblem> problems = validate_trajectory(path, progress);
  if (problems.empty()) return;
  throw FormatError(path.string(), problems.front().hdf5_path,
                    what + ": " + problems.front().message + " (" +
                        std::to_string(problems.size()) +
                        " problem(s); gran-analyze validate lists them)");
}

/// Removes a file that exists only while repack runs, also when repack fails.
class Scratch {
 public:
  explicit Scratch(fs::path path) : path_(std::move(path)) { remove(); }
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;
  ~Scratch() { remove(); }
  [[nodiscard]] const fs::path& path() const { return path_; }
  void remove() noexcept {
    std::error_code ec;
    fs::remove(path_, ec);
  }

 private:
  fs::path path_;
};

/// The input's copy without the view's value datasets, for h5repack to read.
void write_copy_without_view(const fs::path& input, const fs::path& copy) {
  fs::copy_file(input, copy, fs::copy_options::overwrite_existing);
  const detail::Handle file = detail::open_file(copy, true);
  for (const char* series : view_series) {
    const std::string target = std::string(layout::view) + series;
    if (detail::exists(file.get(), target) &&
        H5Ldelete(file.get(), target.c_str(), H5P_DEFAULT) < 0) {
      detail::fail(file.get(), target, "expected to leave the view's dataset out, found refusal");
    }
  }
}

/// Throws std::invalid_argument unless the output's file system has room for the copy h5repack
/// reads and a result as large as the input (h5repack fails obscurely on a full disk).
void require_space(const RepackRequest& request, std::uintmax_t input_bytes) {
  struct statvfs info {};
  if (::statvfs(parent_of(request.output).c_str(), &info) != 0) return;
  const auto available = static_cast<double>(info.f_bavail) * static_cast<double>(info.f_frsize);
  const double needed = 2.0 * static_cast<double>(input_bytes);
  if (available < needed) {
    throw std::invalid_argument(
        "-o " + request.output.string() + ": expected room for two copies of the input (" +
        std::to_string(static_cast<long long>(needed / 1e6)) + " MB: the copy h5repack reads and " +
        "its result), found " + std::to_string(static_cast<long long>(available / 1e6)) +
        " MB free on that file system");
  }
}

/// The per-frame series a resume cannot append to: not chunked, or not extendible.
std::vector<std::string> unextendible_series(const fs::path& path) {
  std::vector<std::string> found;
  const detail::Handle file = detail::open_file(path, false);
  for (const char* series : {"position/value", "velocity/value", "image/value", "position/step",
                             "position/time", "box/edges/value"}) {
    const std::string name = std::string(layout::primary) + "/" + series;
    if (!detail::exists(file.get(), name)) continue;
    const detail::Handle dataset = detail::open_dataset(file.get(), name);
    const detail::Handle dcpl = detail::plist_handle(H5Dget_create_plist(dataset.get()));
    const detail::Handle space = detail::space_handle(H5Dget_space(dataset.get()));
    hsize_t dims[H5S_MAX_RANK] = {};
    hsize_t max_dims[H5S_MAX_RANK] = {};
    const bool extendible = space && H5Sget_simple_extent_dims(space.get(), dims, max_dims) > 0 &&
                            max_dims[0] == H5S_UNLIMITED;
    if ((dcpl && H5Pget_layout(dcpl.get()) != H5D_CHUNKED) || !extendible) found.push_back(name);
  }
  return found;
}

/// The lock of `path`; a writer holding it is refused (std::invalid_argument, naming `option`).
OutputLock lock(const fs::path& path, const std::string& option) {
  try {
    return OutputLock::acquire(path);
  } catch (const OutputBusy& busy) {
    throw std::invalid_argument(option + " " + path.string() + ": a gran-sim (" +
                                busy.holder().describe() + ") is writing it and holds its lock " +
                                busy.lock_file().string() + "; repack it when that run has ended");
  }
}

}  // namespace

RepackSummary repack_trajectory(const RepackRequest& request) {
  check_options(request.h5repack_options);
  check_output(request);
  // No gran-sim may resume the input meanwhile. In a directory this process cannot write
  // (an archive), no writer can take the lock either.
  std::optional<OutputLock> input_lock;
  if (::access(parent_of(request.input).c_str(), W_OK) == 0) {
    input_lock.emplace(lock(request.input, "FILE"));
  }
  const OutputLock output_lock = lock(request.output, "-o");

  RepackSummary summary;
  std::size_t particles = 0;
  {
    const TrajectoryReader reader(request.input);
    if (reader.info().schema_version.empty()) {
      throw FormatError(request.input.string(), std::string(layout::module_group),
                        "expected a gran trajectory, found H5MD of another producer (it has "
                        "no view of gran's: h5repack it directly)");
    }
    summary.frames = reader.frame_count();
    particles = reader.info().particle_count;
  }
  require_valid(request.input, "expected a valid trajectory to repack", request.progress);

  const Scratch copy(fs::path(request.output.string() + ".unpacked.partial"));
  const Scratch packed(fs::path(request.output.string() + ".partial"));
  const RemovedOnSignal removed_on_signal({copy.path(), packed.path()});
  require_space(request, fs::file_size(request.input));
  write_copy_without_view(request.input, copy.path());

  std::vector<std::string> argv{h5repack_program(), "-S", "NONE"};
  argv.insert(argv.end(), request.h5repack_options.begin(), request.h5repack_options.end());
  argv.push_back(copy.path().string());
  argv.push_back(packed.path().string());
  const ProcessResult done = run(argv);
  const std::string recipe = "h5repack " + joined(request.h5repack_options);
  if (WIFSIGNALED(done.status)) {
    throw std::runtime_error(recipe + ": expected to finish, found it stopped by signal " +
                             std::to_string(WTERMSIG(done.status)) + " (" +
                             strsignal(WTERMSIG(done.status)) + "): " + tail(done.output));
  }
  std::error_code ec;
  if (WEXITSTATUS(done.status) != 0 || !fs::exists(packed.path(), ec)) {
    throw std::invalid_argument(recipe + ": expected to repack the file, found exit " +
                                std::to_string(WEXITSTATUS(done.status)) + ": " +
                                tail(done.output));
  }

  {
    const detail::Handle file = detail::open_file(packed.path(), true);
    (void)writer_layout::restore_view(file.get(), particles);
  }
  require_valid(packed.path(), "expected the repacked file to be valid", request.progress);
  if (const std::size_t frames = TrajectoryReader(packed.path()).frame_count();
      frames != summary.frames) {
    throw FormatError(packed.path().string(), std::string(layout::primary),
                      "expected the input's " + std::to_string(summary.frames) +
                          " frames after repacking, found " + std::to_string(frames));
  }
  summary.unextendible_series = unextendible_series(packed.path());
  fs::rename(packed.path(), request.output);
  summary.input_bytes = fs::file_size(request.input);
  summary.output_bytes = fs::file_size(request.output);
  return summary;
}

}  // namespace gran::formats
