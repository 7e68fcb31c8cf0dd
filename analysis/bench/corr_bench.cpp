// Benchmark of gran-analyze corr's kernels at the paper's largest size, N = 112768 in a box of
// L = 420.8 sigma (nu = 0.5): seconds per frame of the full-box correlation (r_max = L/2) with
// the exact pair method and the FFT method, the automatic method, peak memory, and - in the
// same run - a straightforward numpy/scipy implementation (cKDTree pairs) on the same frame.
// Prints figures; asserts nothing.
//
// Usage: corr_bench [--python PYTHON] [--script corr_bench_numpy.py] [--skip-exact-full]
//                   [--rmax-small R] [--dr DR] [--grid H]

#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <string>

#include "gran/analysis/velocity_correlation.hpp"

namespace {

using gran::analysis::CorrelationMethod;
using gran::analysis::VelocityCorrelation;
using gran::analysis::VelocityCorrelationConfig;

double peak_rss_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

/// Disks on a jittered square lattice (no overlaps, fluid-like spacing) with a smooth swirling
/// velocity field plus thermal noise, so the correlation functions are not trivially zero.
gran::formats::Frame synthetic_frame(std::size_t n, double box, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> jitter(-0.1, 0.1);
  gran::formats::Frame frame;
  frame.box = {box, box};
  const auto side = static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(n))));
  const double a = box / static_cast<double>(side);
  const double k = 2.0 * M_PI / box;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = (static_cast<double>(i % side) + 0.5) * a + jitter(rng);
    const double y = (static_cast<double>(i / side) + 0.5) * a + jitter(rng);
    frame.position.emplace_back(x, y);
    const Eigen::Vector2d swirl{std::sin(k * y) + 0.5 * std::sin(3 * k * y), std::cos(2 * k * x)};
    frame.velocity.emplace_back(3.0 * swirl + Eigen::Vector2d{gauss(rng), gauss(rng)});
  }
  return frame;
}

double cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const auto seconds = [](const timeval& t) {
    return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
  };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

/// CPU seconds of this process per frame, printed next to the wall time because the machine
/// is shared (a busy machine inflates wall time, not CPU time).
double cpu_per_frame = 0.0;

double seconds_per_frame(const gran::formats::Frame& frame, VelocityCorrelationConfig params,
                         int repeats, std::string* method_used = nullptr, double* spacing = nullptr,
                         bool warm_up = true) {
  VelocityCorrelation corr(params);
  // Warm-up: allocates the grid and plans once, as for the first of many frames.
  if (warm_up) corr.accumulate(frame);
  const double cpu_start = cpu_seconds();
  const auto start = std::chrono::steady_clock::now();
  for (int r = 0; r < repeats; ++r) corr.accumulate(frame);
  const auto stop = std::chrono::steady_clock::now();
  cpu_per_frame = (cpu_seconds() - cpu_start) / repeats;
  if (method_used != nullptr) *method_used = corr.method_used();
  if (spacing != nullptr) *spacing = corr.grid_spacing_used();
  return std::chrono::duration<double>(stop - start).count() / repeats;
}

}  // namespace

int main(int argc, char** argv) {
  std::string python = "/usr/bin/python3";
  std::string script;
  bool exact_full = true;
  double r_small = 10.0;
  double grid = 0.0;
  double dr = 0.5;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--python" && a + 1 < argc) {
      python = argv[++a];
    } else if (arg == "--script" && a + 1 < argc) {
      script = argv[++a];
    } else if (arg == "--grid" && a + 1 < argc) {
      grid = std::stod(argv[++a]);
    } else if (arg == "--dr" && a + 1 < argc) {
      dr = std::stod(argv[++a]);
    } else if (arg == "--skip-exact-full") {
      exact_full = false;
    } else if (arg == "--rmax-small" && a + 1 < argc) {
      r_small = std::stod(argv[++a]);
    } else {
      std::cerr << "usage: corr_bench [--python PY] [--script corr_bench_numpy.py] "
                   "[--skip-exact-full] [--rmax-small R] [--dr DR] [--grid H]\n";
      return 2;
    }
  }
  const std::size_t n = 112768;
  const double box = 420.8;
  const gran::formats::Frame frame = synthetic_frame(n, box, 20261212);
  std::printf("corr benchmark: N = %zu, L = %.1f sigma, one synthetic frame\n", n, box);
  std::printf("peak RSS after making the frame: %.0f MiB\n", peak_rss_mib());

  VelocityCorrelationConfig params;
  params.dr = dr;
  params.r_max = box / 2;
  params.grid_spacing = grid;

  params.method = CorrelationMethod::fft;
  double spacing = 0.0;
  const double t_fft = seconds_per_frame(frame, params, 3, nullptr, &spacing);
  std::printf(
      "full box (r_max = L/2, dr = %.2f): fft   %.3f s/frame wall, %.3f s CPU (grid spacing "
      "%.3f sigma)  peak RSS %.0f MiB\n",
      params.dr, t_fft, cpu_per_frame, spacing, peak_rss_mib());
  params.method = CorrelationMethod::automatic;
  std::string used;
  const double t_auto = seconds_per_frame(frame, params, 3, &used);
  std::printf(
      "full box (r_max = L/2, dr = %.2f): auto  %.3f s/frame wall, %.3f s CPU (%s, exact below "
      "%.1f sigma)  peak RSS %.0f MiB\n",
      params.dr, t_auto, cpu_per_frame, used.c_str(), params.exact_below, peak_rss_mib());

  params.method = CorrelationMethod::exact;
  params.r_max = r_small;
  const double t_exact_small = seconds_per_frame(frame, params, 3, nullptr, nullptr, false);
  std::printf("r_max = %.1f sigma: exact %.3f s/frame wall, %.3f s CPU\n", r_small, t_exact_small,
              cpu_per_frame);
  params.method = CorrelationMethod::fft;
  const double t_fft_small = seconds_per_frame(frame, params, 1);
  std::printf("r_max = %.1f sigma: fft   %.3f s/frame wall, %.3f s CPU\n", r_small, t_fft_small,
              cpu_per_frame);
  if (exact_full) {
    params.method = CorrelationMethod::exact;
    params.r_max = box / 2;
    const double t_exact = seconds_per_frame(frame, params, 1, nullptr, nullptr, false);
    std::printf("full box (r_max = L/2): exact %.3f s/frame wall, %.3f s CPU  peak RSS %.0f MiB\n",
                t_exact, cpu_per_frame, peak_rss_mib());
  }
  std::fflush(stdout);

  if (!script.empty()) {
    // The same frame for the numpy/scipy implementation, as raw float64 x, y, vx, vy rows.
    const auto dir = std::filesystem::temp_directory_path() / "gran_corr_bench";
    std::filesystem::create_directories(dir);
    const auto path = dir / "frame.f64";
    {
      std::ofstream out(path, std::ios::binary);
      for (std::size_t i = 0; i < n; ++i) {
        const double row[4] = {frame.position[i].x(), frame.position[i].y(), frame.velocity[i].x(),
                               frame.velocity[i].y()};
        out.write(reinterpret_cast<const char*>(row), sizeof row);
      }
    }
    const std::string command = python + " " + script + " " + path.string() + " " +
                                std::to_string(box) + " " + std::to_string(r_small);
    std::printf("numpy/scipy: %s\n", command.c_str());
    std::fflush(stdout);
    const int status = std::system(command.c_str());
    std::filesystem::remove_all(dir);
    if (status != 0) std::printf("numpy/scipy implementation failed (status %d)\n", status);
  }
  return 0;
}
