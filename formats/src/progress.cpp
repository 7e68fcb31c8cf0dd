#include "gran/formats/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <utility>

namespace gran::formats {

namespace {

/// Erases the terminal line the cursor is on.
constexpr const char* erase_line = "\r\x1b[K";

}  // namespace

ProgressMeter::ProgressMeter(const ProgressOptions& options, std::string prefix)
    : ProgressMeter(options, std::move(prefix), stderr, ::isatty(STDERR_FILENO) != 0) {}

ProgressMeter::ProgressMeter(const ProgressOptions& options, std::string prefix, std::FILE* out,
                             bool terminal)
    : prefix_(std::move(prefix)),
      out_(out),
      enabled_(options.enabled),
      terminal_(terminal),
      // At most 1e9 s (over 30 years, i.e. never): more would overflow the clock's count.
      period_(std::chrono::duration_cast<Clock::duration>(
          std::chrono::duration<double>(terminal ? std::min(options.interval_seconds, 1.0)
                                                 : std::min(options.interval_seconds, 1e9)))) {}

ProgressMeter::~ProgressMeter() {
  clear();
}

bool ProgressMeter::due() const {
  return enabled_ && Clock::now() - last_ >= period_;
}

void ProgressMeter::show(const std::string& line) {
  if (!due()) return;
  last_ = Clock::now();
  if (terminal_) {
    std::fprintf(out_, "%s%s%s", erase_line, prefix_.c_str(), line.c_str());
    drawn_ = true;
  } else {
    std::fprintf(out_, "%s%s\n", prefix_.c_str(), line.c_str());
  }
  std::fflush(out_);
}

void ProgressMeter::clear() {
  if (!drawn_) return;
  std::fputs(erase_line, out_);
  std::fflush(out_);
  drawn_ = false;
}

double ProgressMeter::elapsed_seconds() const {
  return std::chrono::duration<double>(Clock::now() - start_).count();
}

std::string eta_text(double seconds) {
  if (!(seconds >= 0.0) || !std::isfinite(seconds)) return "ETA ?";
  const auto s = static_cast<long long>(std::llround(seconds));
  char text[64];
  if (s < 60) {
    std::snprintf(text, sizeof text, "ETA %lld s", s);
  } else if (s < 3600) {
    std::snprintf(text, sizeof text, "ETA %lld min %lld s", s / 60, s % 60);
  } else {
    std::snprintf(text, sizeof text, "ETA %lld h %lld min", s / 3600, s / 60 % 60);
  }
  return text;
}

std::string count_progress(const std::string& unit, std::size_t done, std::size_t total,
                           double seconds) {
  const double rate = seconds > 0.0 ? static_cast<double>(done) / seconds : 0.0;
  const double left =
      rate > 0.0 ? static_cast<double>(total > done ? total - done : 0) / rate : -1.0;
  char text[160];
  std::snprintf(text, sizeof text, "%s %zu of %zu, %.3g %ss/s, ", unit.c_str(), done, total, rate,
                unit.c_str());
  return text + eta_text(left);
}

}  // namespace gran::formats
