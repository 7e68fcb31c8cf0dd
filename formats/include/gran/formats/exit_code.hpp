#pragma once
// The exit codes of gran-sim and gran-analyze.

namespace gran::formats {

enum class ExitCode : int {
  ok = 0,
  internal_error = 1,         ///< a bug or an unexpected failure (e.g. an I/O error)
  usage = 2,                  ///< bad command line or parameter value, or a missing input file
  bad_data = 3,               ///< an input file does not hold what is needed, or fails validation
  collapse = 4,               ///< gran-sim: inelastic collapse (collisions without time advancing)
  interrupted_sigint = 130,   ///< stopped by SIGINT (128 + 2), its file closed cleanly
  interrupted_sigterm = 143,  ///< stopped by SIGTERM (128 + 15), its file closed cleanly
};

/// The value to return from main.
[[nodiscard]] constexpr int exit_status(ExitCode code) {
  return static_cast<int>(code);
}

}  // namespace gran::formats
