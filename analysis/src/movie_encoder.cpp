#include "movie_encoder.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <vector>

#include "gran/formats/child_process.hpp"
#include "number_text.hpp"

namespace gran::analysis::detail {
namespace {

bool is_executable_file(const std::filesystem::path& path) {
  struct stat info {};
  return ::stat(path.c_str(), &info) == 0 && S_ISREG(info.st_mode) &&
         ::access(path.c_str(), X_OK) == 0;
}

/// ffmpeg's arguments after the program name: raw RGB from stdin into `temporary`.
std::vector<std::string> ffmpeg_arguments(MovieFormat format, int width, int height, double fps,
                                          const std::filesystem::path& temporary) {
  std::vector<std::string> args{
      "-hide_banner", "-nostats",
      "-loglevel",    "error",
      "-f",           "rawvideo",
      "-pix_fmt",     "rgb24",
      "-video_size",  std::to_string(width) + "x" + std::to_string(height),
      "-framerate",   number_text(fps),
      "-i",           "pipe:0"};
  const std::vector<std::string> encoding =
      format == MovieFormat::mp4
          ? std::vector<std::string>{"-vf",       "pad=ceil(iw/2)*2:ceil(ih/2)*2:0:0:white",
                                     "-c:v",      "libx264",
                                     "-preset",   "medium",
                                     "-crf",      "18",
                                     "-pix_fmt",  "yuv420p",
                                     "-movflags", "+faststart",
                                     "-f",        "mp4"}
          : std::vector<std::string>{"-vf",
                                     "split[a][b];[a]palettegen=stats_mode=single[p];"
                                     "[b][p]paletteuse=new=1:dither=none",
                                     "-f", "gif"};
  args.insert(args.end(), encoding.begin(), encoding.end());
  args.push_back("-y");
  // file: and an absolute path, so that no output name reads as an option or a protocol.
  args.push_back("file:" + std::filesystem::absolute(temporary).string());
  return args;
}

}  // namespace

MovieFormat movie_format(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".mp4") return MovieFormat::mp4;
  if (ext == ".gif") return MovieFormat::gif;
  throw std::invalid_argument("-o " + path.string() +
                              ": expected a .mp4 or .gif file name, found extension '" +
                              path.extension().string() + "'");
}

std::filesystem::path find_ffmpeg() {
  const char* path = std::getenv("PATH");
  const std::string_view dirs = path != nullptr ? path : "/usr/local/bin:/usr/bin:/bin";
  std::size_t begin = 0;
  while (begin <= dirs.size()) {
    const std::size_t end = std::min(dirs.find(':', begin), dirs.size());
    const std::string_view dir = dirs.substr(begin, end - begin);
    const std::filesystem::path candidate =
        std::filesystem::path(dir.empty() ? "." : std::string(dir)) / "ffmpeg";
    if (is_executable_file(candidate)) return candidate;
    begin = end + 1;
  }
  throw std::invalid_argument(
      "ffmpeg: not found on PATH; gran-analyze movie encodes with it (Debian package ffmpeg)");
}

MovieEncoder::MovieEncoder(const std::filesystem::path& ffmpeg, const std::filesystem::path& output,
                           MovieFormat format, int width, int height, double fps)
    : output_(output),
      temporary_(output.string() + ".tmp-" + std::to_string(::getpid())),
      temporary_on_signal_({temporary_}),
      frame_bytes_(3 * static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) {
  const std::vector<std::string> args = ffmpeg_arguments(format, width, height, fps, temporary_);
  std::vector<std::string> argv{ffmpeg.string()};
  argv.insert(argv.end(), args.begin(), args.end());

  messages_ = std::tmpfile();
  int fds[2];
  if (messages_ == nullptr || ::pipe2(fds, O_CLOEXEC) != 0) {
    const std::string why = std::strerror(errno);
    if (messages_ != nullptr) std::fclose(messages_);
    throw std::runtime_error("movie: cannot start ffmpeg: " + why);
  }
  // ffmpeg dies with this process, so that a killed gran-analyze leaves no encoder running.
  const int messages = ::fileno(messages_);
  try {
    child_ = formats::start_child(argv, fds[0], messages, messages);
  } catch (const std::system_error& e) {
    ::close(fds[0]);
    ::close(fds[1]);
    std::fclose(messages_);
    throw std::runtime_error(std::string("movie: cannot start ffmpeg: ") + e.what());
  }
  ::close(fds[0]);
  pipe_ = fds[1];
  // A write to a pipe ffmpeg has closed must fail with EPIPE, not kill this process.
  struct sigaction ignore {};
  ignore.sa_handler = SIG_IGN;
  ::sigaction(SIGPIPE, &ignore, &old_sigpipe_);
}

MovieEncoder::~MovieEncoder() {
  if (child_ > 0) {
    ::kill(child_, SIGKILL);
    wait_for_ffmpeg();
  }
  std::error_code ignored;
  std::filesystem::remove(temporary_, ignored);
  if (messages_ != nullptr) std::fclose(messages_);
  ::sigaction(SIGPIPE, &old_sigpipe_, nullptr);
}

int MovieEncoder::wait_for_ffmpeg() {
  if (pipe_ >= 0) ::close(pipe_);
  pipe_ = -1;
  int status = 0;
  while (::waitpid(child_, &status, 0) < 0 && errno == EINTR) {
  }
  child_ = -1;
  return status;
}

std::string MovieEncoder::failure(int status) const {
  // The last lines ffmpeg wrote (at most about 2000 characters).
  std::string text;
  std::fflush(messages_);
  const off_t size = ::lseek(::fileno(messages_), 0, SEEK_END);
  const off_t keep = std::min<off_t>(size, 2000);
  text.resize(static_cast<std::size_t>(std::max<off_t>(keep, 0)));
  if (keep > 0 && ::pread(::fileno(messages_), text.data(), text.size(), size - keep) != keep) {
    text.clear();
  }
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.pop_back();
  const std::string how = WIFEXITED(status) ? "exit status " + std::to_string(WEXITSTATUS(status))
                                            : "signal " + std::to_string(WTERMSIG(status));
  return "ffmpeg failed (" + how + ") while writing " + output_.string() + "; nothing written" +
         (text.empty() ? std::string{} : "; ffmpeg said:\n" + text);
}

void MovieEncoder::write(std::span<const std::uint8_t> rgb) {
  if (rgb.size() != frame_bytes_) {
    throw std::logic_error("movie: a frame of " + std::to_string(rgb.size()) + " bytes, expected " +
                           std::to_string(frame_bytes_));
  }
  const std::uint8_t* data = rgb.data();
  std::size_t left = rgb.size();
  while (left > 0) {
    const ssize_t written = ::write(pipe_, data, left);
    if (written < 0 && errno == EINTR) continue;
    if (written <= 0) throw std::runtime_error(failure(wait_for_ffmpeg()));
    data += written;
    left -= static_cast<std::size_t>(written);
  }
}

void MovieEncoder::finish() {
  const int status = wait_for_ffmpeg();
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) throw std::runtime_error(failure(status));
  std::error_code error;
  std::filesystem::rename(temporary_, output_, error);
  if (error) {
    throw std::runtime_error(output_.string() +
                             ": cannot rename the finished movie into place: " + error.message());
  }
}

}  // namespace gran::analysis::detail
