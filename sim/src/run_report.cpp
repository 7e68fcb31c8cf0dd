#include "gran/sim/run_report.hpp"

#include <cstdio>

#include "gran/formats/progress.hpp"
#include "gran/sim/run_estimate.hpp"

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

namespace {

/// "10.8 MB", "512 kB", "1.23 GB" (powers of 1000).
std::string bytes_text(double bytes) {
  const char* units[] = {"B", "kB", "MB", "GB", "TB"};
  int u = 0;
  while (bytes >= 1000.0 && u < 4) {
    bytes /= 1000.0;
    ++u;
  }
  char text[32];
  std::snprintf(text, sizeof text, "%.3g %s", bytes, units[u]);
  return text;
}

/// "0.31 s", "12 s", "3 min 10 s", "2 h 5 min" (eta_text without its "ETA ").
std::string duration_text(double seconds) {
  if (seconds >= 0.0 && seconds < 10.0) {
    char text[32];
    std::snprintf(text, sizeof text, "%.2g s", seconds);
    return text;
  }
  return formats::eta_text(seconds).substr(4);
}

}  // namespace

std::string estimate_report(const RunEstimate& e) {
  char line[320];
  std::string out;
  std::snprintf(line, sizeof line,
                "estimate for N = %lld, L = %.6g sigma, from a trial of %.2g s of wall time "
                "(%lld collisions from the lattice start%s; T = %.4g m v0^2 at its end)\n",
                static_cast<long long>(e.size.particles), e.size.box, e.trial_seconds,
                static_cast<long long>(e.trial_collisions),
                e.trial_is_whole_run ? ", the whole run" : "", e.temperature);
  out += line;
  std::snprintf(line, sizeof line,
                "  collisions: %lld before frame 0 (--equilibrate), about %.3g since frame 0 in "
                "%lld frames (%.3g per sigma/v0)\n",
                static_cast<long long>(e.equilibration_collisions), e.collisions,
                static_cast<long long>(e.frames), e.collision_rate);
  out += line;
  std::snprintf(line, sizeof line, "  wall time: about %s on this machine\n",
                duration_text(e.wall_seconds).c_str());
  out += line;
  if (e.calibration_runs > 0) {
    std::snprintf(line, sizeof line,
                  "  before that, the calibration of --target-temperature: 1 to %d runs of %.3g "
                  "collisions, about %s each\n",
                  e.calibration_runs, e.calibration_run_collisions,
                  duration_text(e.calibration_run_seconds).c_str());
    out += line;
  }
  for (std::size_t k = 0; k < e.files.size(); ++k) {
    const RunEstimate::File& f = e.files[k];
    std::string log = f.collision_log;
    if (f.collision_log == "auto") log += " = " + std::to_string(f.stride);
    char rows[64] = "";
    if (f.stride > 0) std::snprintf(rows, sizeof rows, ", %.3g collision rows", f.collision_rows);
    std::snprintf(line, sizeof line, "  file with --collision-log %s: about %s%s%s\n", log.c_str(),
                  bytes_text(f.bytes).c_str(), rows, k == e.requested ? " (this run)" : "");
    out += line;
  }
  return out;
}

}  // namespace gran::sim
