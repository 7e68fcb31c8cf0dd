#include "gran/sim/run_report.hpp"

#include <cstdio>

#include "gran/formats/progress.hpp"

namespace gran::sim {

std::string progress_line(const Progress& p) {
  char text[160];
  if (p.equilibrating) {
    std::snprintf(text, sizeof text, "equilibrating: %lld collisions, %.3g collisions/s, ",
                  static_cast<long long>(p.collisions), p.collisions_per_second);
    return text + formats::eta_text(p.eta_seconds);
  }
  char of[32] = "";
  if (p.frames_total > 0)
    std::snprintf(of, sizeof of, "/%lld", static_cast<long long>(p.frames_total));
  std::snprintf(text, sizeof text, "frame %lld%s, t = %.6g, %.3g collisions/s, ",
                static_cast<long long>(p.frame), of, p.time, p.collisions_per_second);
  return text + formats::eta_text(p.eta_seconds);
}

bool finished(const RunSummary& summary) {
  return summary.collapse.empty() && summary.interrupted_by == 0;
}

std::string outcome_line(const RunSummary& summary, const std::string& file) {
  const std::string frames = std::to_string(summary.frames_written);
  if (!summary.nothing_to_do.empty()) return summary.nothing_to_do;
  if (!summary.collapse.empty()) {
    return "error: " + summary.collapse + "; " +
           (summary.frames_written == 0 ? "no file was written"
                                        : frames + " finished frames kept in " + file);
  }
  const std::string signal = "stopped by signal " + std::to_string(summary.interrupted_by);
  if (summary.interrupted_by != 0 && summary.frames_written == 0) {
    return signal + " before frame 0 was written; no file was written";
  }
  if (summary.interrupted_by != 0) {
    return signal + " after " + frames + " frames; continue with --resume " + file;
  }
  char text[256];
  std::snprintf(text, sizeof text,
                "done: %lld frames in %s, %lld collisions since frame 0; %.1f s of wall time, "
                "%.3g collisions/s while recording",
                static_cast<long long>(summary.frames_written), file.c_str(),
                static_cast<long long>(summary.collisions), summary.wall_seconds,
                summary.collisions_per_second);
  return text;
}

}  // namespace gran::sim
