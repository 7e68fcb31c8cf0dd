#pragma once
// The exception types of gran::formats: a file does not hold what we need (FormatError), or the
// system refused to write one (WriteError).

#include <cstddef>
#include <stdexcept>
#include <string>

namespace gran::formats {

/// Thrown for every data problem in a file being read or written. The message always has the
/// form `file: /hdf5/path: expected X, found Y` (or `file: /hdf5/path: <what went wrong>`), so a
/// user can find the offending object with h5dump.
class FormatError : public std::runtime_error {
 public:
  FormatError(const std::string& file, const std::string& hdf5_path, const std::string& what)
      : std::runtime_error(file + ": " + hdf5_path + ": " + what) {}
};

/// Thrown when the system refuses a write to a file being written (a full disk, an exhausted
/// quota, an I/O error): nothing is wrong with any input. The message has the form
/// `file: expected to write X to disk, found <the system's reason>; <what the file keeps>`.
class WriteError : public std::runtime_error {
 public:
  WriteError(const std::string& file, const std::string& what, std::size_t frames_kept)
      : std::runtime_error(file + ": " + what),
        file_(file),
        what_(what),
        frames_kept_(frames_kept) {}

  [[nodiscard]] const std::string& file() const { return file_; }
  /// The message without the file name.
  [[nodiscard]] const std::string& reason() const { return what_; }
  /// Complete frames the file holds after the failure (0: no file is left).
  [[nodiscard]] std::size_t frames_kept() const { return frames_kept_; }

 private:
  std::string file_;
  std::string what_;
  std::size_t frames_kept_;
};

}  // namespace gran::formats
