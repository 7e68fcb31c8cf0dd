#pragma once
// Encoding a movie with ffmpeg (Debian's ffmpeg package): raw RGB frames go down a pipe to an
// ffmpeg child process, which writes a temporary file next to the output; the file is renamed
// to the output only when ffmpeg has finished without error.
//  - .mp4: H.264 (libx264, CRF 18, yuv420p), the picture padded with white to even width and
//    height as yuv420p requires;
//  - .gif: a 256-colour palette made for each frame (palettegen stats_mode=single), no
//    dithering (the pictures are flat colours).

#include <sys/types.h>

#include <csignal>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <span>
#include <string>

#include "gran/formats/removed_on_signal.hpp"

namespace gran::analysis::detail {

enum class MovieFormat { mp4, gif };

/// The format named by `path`'s extension (.mp4 or .gif, any case); throws
/// std::invalid_argument naming -o and the extension otherwise.
[[nodiscard]] MovieFormat movie_format(const std::filesystem::path& path);

/// The ffmpeg program found on PATH; throws std::invalid_argument naming ffmpeg if there is
/// none.
[[nodiscard]] std::filesystem::path find_ffmpeg();

/// One running ffmpeg encoding frames of width x height pixels at `fps` frames per second.
/// Destroyed before finish(): ffmpeg is killed and the temporary file removed.
class MovieEncoder {
 public:
  /// Starts `ffmpeg`. Throws std::runtime_error if it cannot be started.
  MovieEncoder(const std::filesystem::path& ffmpeg, const std::filesystem::path& output,
               MovieFormat format, int width, int height, double fps);
  MovieEncoder(const MovieEncoder&) = delete;
  MovieEncoder& operator=(const MovieEncoder&) = delete;
  ~MovieEncoder();

  /// Sends one frame, 3 * width * height bytes (R, G, B per pixel, rows from the top). Throws
  /// std::runtime_error with the end of ffmpeg's messages if ffmpeg has stopped.
  void write(std::span<const std::uint8_t> rgb);
  /// Ends the input, waits for ffmpeg and renames its file to the output. Throws
  /// std::runtime_error with the end of ffmpeg's messages if ffmpeg failed.
  void finish();

 private:
  /// Closes the pipe and waits for ffmpeg; returns its wait status.
  int wait_for_ffmpeg();
  [[nodiscard]] std::string failure(int status) const;

  std::filesystem::path output_;
  std::filesystem::path temporary_;
  formats::RemovedOnSignal temporary_on_signal_;  ///< ffmpeg's unfinished file
  std::size_t frame_bytes_;
  std::FILE* messages_ = nullptr;  ///< ffmpeg's stdout and stderr (an unnamed temporary file)
  int pipe_ = -1;                  ///< write end of ffmpeg's stdin
  pid_t child_ = -1;
  struct sigaction old_sigpipe_ {};
};

}  // namespace gran::analysis::detail
