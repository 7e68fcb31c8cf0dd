#pragma once
// The progress line that gran-sim and every gran-analyze command print on stderr while they
// work: redrawn in place on a terminal, one plain line every --progress SECONDS otherwise (a log
// file), nothing when switched off (--quiet). Standard output and result files never see it.

#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <string>

namespace gran::formats {

/// The default of --progress: seconds between plain progress lines.
inline constexpr double default_progress_seconds = 10.0;

/// What --progress SECONDS and --quiet set. The default is silent: a library call prints nothing
/// unless its caller asks (the commands switch it on unless --quiet).
struct ProgressOptions {
  bool enabled = false;
  /// Seconds between plain lines (stderr not a terminal), >= 0; 0: a line at every update. On a
  /// terminal the line is redrawn every min(interval_seconds, 1) s.
  double interval_seconds = default_progress_seconds;
};

/// What is wrong with a --progress value, or "" if nothing: a finite number of seconds >= 0.
[[nodiscard]] inline std::string progress_seconds_problem(double seconds) {
  if (std::isfinite(seconds) && seconds >= 0.0) return {};
  return "expected a number of seconds >= 0 (0: a line at every update)";
}

/// Prints progress lines on a stream when they are due. Updates are cheap when none is due (one
/// clock read), so a loop may offer one at every step.
class ProgressMeter {
 public:
  /// On stderr, redrawn in place if stderr is a terminal.
  ProgressMeter(const ProgressOptions& options, std::string prefix);
  /// On `out`, redrawn in place if `terminal`.
  ProgressMeter(const ProgressOptions& options, std::string prefix, std::FILE* out, bool terminal);
  ProgressMeter(const ProgressMeter&) = delete;
  ProgressMeter& operator=(const ProgressMeter&) = delete;
  /// Erases a redrawn line (the caller's last word follows on a clean line).
  ~ProgressMeter();

  /// Whether show() would print now: enabled, and the interval has passed since the start or
  /// the last line.
  [[nodiscard]] bool due() const;
  /// Prints prefix + line if due().
  void show(const std::string& line);
  /// Erases a redrawn line so that another message can be printed (nothing for plain lines).
  void clear();
  /// Wall seconds since the meter was made.
  [[nodiscard]] double elapsed_seconds() const;

 private:
  using Clock = std::chrono::steady_clock;
  std::string prefix_;
  std::FILE* out_;
  bool enabled_;
  bool terminal_;
  Clock::duration period_;
  Clock::time_point start_ = Clock::now();
  Clock::time_point last_ = start_;
  bool drawn_ = false;  ///< a redrawn line is on the terminal
};

/// "ETA 19 s", "ETA 3 min 10 s", "ETA 2 h 5 min"; "ETA ?" for a negative or non-finite time.
[[nodiscard]] std::string eta_text(double seconds);

/// "frame 40 of 100, 3.1 frames/s, ETA 19 s": `done` of `total` units (singular `unit`) after
/// `seconds` of wall time, the rest at the same rate.
[[nodiscard]] std::string count_progress(const std::string& unit, std::size_t done,
                                         std::size_t total, double seconds);

}  // namespace gran::formats
