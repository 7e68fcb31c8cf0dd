// Benchmark of the velocity structure factors at the paper's largest size, N = 112768 in a
// box of L = 420.8 sigma (nu = 0.5), k_max = 2 pi / sigma: seconds per frame of the gridded
// method over the whole range, of the direct sum over a subset of small k, and - in the same
// run, alternating round by round - of a plain numpy direct sum over the same subset
// (structure_bench_numpy.py). Prints the figures, the seconds per wave vector of each and
// their ratios, and how far the methods differ on the subset's bins. Asserts nothing.
//
// Usage: structure_bench [--python PYTHON] [--script structure_bench_numpy.py] [--rounds R]
//                        [--subset-kmax K] [--oversampling S] [--window W]

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "gran/analysis/structure_factor.hpp"

namespace {

using gran::analysis::StructureFactor;
using gran::analysis::StructureFactorConfig;
using gran::analysis::StructureFactorMethod;
using gran::analysis::StructureSums;

constexpr double pi = std::numbers::pi;

/// Disks on a jittered square lattice filled row by row (nu = 0.5 for N = 112768 in L =
/// 420.8), velocities a few long transverse and longitudinal waves plus thermal noise.
gran::formats::Frame bench_frame(std::size_t n, double box, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> thermal(0.0, 1.0);
  std::uniform_real_distribution<double> shift(-0.12, 0.12);
  const auto columns = static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(n))));
  const double spacing = box / static_cast<double>(columns);
  const double q = 2.0 * pi / box;
  const auto site = [&](std::size_t index) {
    return spacing * (static_cast<double>(index) + 0.5) + shift(rng);
  };
  gran::formats::Frame frame;
  frame.box = {box, box};
  frame.position.resize(n);
  frame.velocity.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    auto& r = frame.position[i];
    r = {site(i % columns), site(i / columns)};
    frame.velocity[i] = {2.0 * std::sin(q * r.y()) + std::cos(3.0 * q * r.x()) + thermal(rng),
                         std::sin(2.0 * q * r.x() + 1.0) + thermal(rng)};
  }
  return frame;
}

double cpu_seconds() {
  return static_cast<double>(std::clock()) / CLOCKS_PER_SEC;
}

struct Timing {
  double wall = 0.0;  ///< s
  double cpu = 0.0;   ///< s
  StructureSums sums;
};

Timing time_frame(StructureFactor& sf, const gran::formats::Frame& frame) {
  const double cpu_start = cpu_seconds();
  const auto start = std::chrono::steady_clock::now();
  sf.accumulate(frame);
  const auto stop = std::chrono::steady_clock::now();
  return {std::chrono::duration<double>(stop - start).count(), cpu_seconds() - cpu_start,
          sf.per_frame().back()};
}

std::size_t half_plane_count(const StructureSums& sums) {
  double total = 0.0;
  for (double c : sums.wave_vectors) total += c;
  return static_cast<std::size_t>(total / 2.0);
}

/// Largest relative difference between two results over the bins of `subset` (bins beyond
/// subset.bins() are ignored).
double worst_difference(const StructureSums& subset, const StructureSums& other) {
  double worst = 0.0;
  for (std::size_t b = 0; b < subset.bins(); ++b) {
    if (subset.wave_vectors[b] == 0.0) continue;
    worst = std::max(worst, std::abs(other.par[b] - subset.par[b]) / subset.par[b]);
    worst = std::max(worst, std::abs(other.perp[b] - subset.perp[b]) / subset.perp[b]);
  }
  return worst;
}

}  // namespace

int main(int argc, char** argv) {
  std::string python = "/usr/bin/python3";
  std::string script;
  int rounds = 3;
  double subset_modes = 16.0;  // subset k_max in units of 2 pi / L
  StructureFactorConfig params;
  const std::map<std::string, std::function<void(const std::string&)>> options{
      {"--python", [&](const std::string& v) { python = v; }},
      {"--script", [&](const std::string& v) { script = v; }},
      {"--rounds", [&](const std::string& v) { rounds = std::stoi(v); }},
      {"--subset-kmax", [&](const std::string& v) { subset_modes = std::stod(v); }},
      {"--oversampling", [&](const std::string& v) { params.oversampling = std::stod(v); }},
      {"--window", [&](const std::string& v) { params.window_width = std::stoi(v); }},
  };
  for (int a = 1; a < argc; a += 2) {
    const auto option = options.find(argv[a]);
    if (option == options.end() || a + 1 >= argc) {
      std::cerr << "usage: structure_bench [--python PY] [--script structure_bench_numpy.py] "
                   "[--rounds R] [--subset-kmax MODES] [--oversampling S] [--window W]\n";
      return 2;
    }
    option->second(argv[a + 1]);
  }
  const std::size_t n = 112768;
  const double box = 420.8;
  const gran::formats::Frame frame = bench_frame(n, box, 20261216);
  params.dk = gran::analysis::default_dk(frame.box);
  params.lab_frame = true;  // every method sees the same velocities, the numpy one included
  params.method = StructureFactorMethod::gridded;
  StructureFactor gridded(params);
  StructureFactorConfig subset_params = params;
  subset_params.k_max = subset_modes * params.dk;
  subset_params.method = StructureFactorMethod::direct;
  StructureFactor direct(subset_params);

  gridded.accumulate(frame);  // warm-up: grids, plan and window transforms, as for frame 1
  const std::size_t full_k = half_plane_count(gridded.per_frame().back());
  std::printf(
      "structure benchmark: N = %zu, L = %.1f sigma, k_max = %.4f / sigma (%zu half-plane "
      "wave vectors), grid %d x %d, window %d, oversampling %.2f\n",
      n, box, params.k_max, full_k, gridded.grid_size().x(), gridded.grid_size().y(),
      params.window_width, params.oversampling);

  const auto dir =
      std::filesystem::temp_directory_path() / ("gran_structure_bench_" + std::to_string(getpid()));
  if (!script.empty()) {
    // The frame as float64 rows x, y, vx, vy.
    std::vector<double> rows;
    rows.reserve(4 * n);
    for (std::size_t i = 0; i < n; ++i) {
      rows.insert(rows.end(), {frame.position[i].x(), frame.position[i].y(), frame.velocity[i].x(),
                               frame.velocity[i].y()});
    }
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "frame.f64", std::ios::binary)
        .write(reinterpret_cast<const char*>(rows.data()),
               static_cast<std::streamsize>(rows.size() * sizeof(double)));
  }
  for (int round = 0; round < rounds; ++round) {
    const Timing g = time_frame(gridded, frame);
    const Timing d = time_frame(direct, frame);
    const std::size_t subset_k = half_plane_count(d.sums);
    const double g_per_k = g.cpu / static_cast<double>(full_k);
    const double d_per_k = d.cpu / static_cast<double>(subset_k);
    std::printf(
        "round %d: gridded, all k:      %.3f s/frame wall, %.3f s CPU, %.3g s CPU per "
        "wave vector\n",
        round + 1, g.wall, g.cpu, g_per_k);
    std::printf(
        "round %d: direct, k < %.4f: %.3f s/frame wall, %.3f s CPU, %.3g s CPU per wave "
        "vector (%zu wave vectors); gridded differs by at most %.2e there\n",
        round + 1, subset_params.k_max, d.wall, d.cpu, d_per_k, subset_k,
        worst_difference(d.sums, g.sums));
    if (script.empty()) continue;
    const auto result = dir / "numpy.txt";
    char numbers[128];
    std::snprintf(numbers, sizeof numbers, "%.17g %.17g %.17g %.17g", box, box, subset_params.dk,
                  subset_params.k_max);
    // One thread, like the C++ methods.
    const std::string command = "OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 " + python + " " +
                                script + " " + (dir / "frame.f64").string() + " " + numbers + " " +
                                result.string();
    if (std::system(command.c_str()) != 0) {
      std::printf("numpy reference failed: %s\n", command.c_str());
      break;
    }
    std::ifstream in(result);
    double wall = 0.0;
    double cpu = 0.0;
    std::size_t count = 0;
    in >> wall >> cpu >> count;
    StructureSums numpy(d.sums.bins());
    for (std::size_t b = 0; b < numpy.bins(); ++b) {
      in >> numpy.par[b] >> numpy.perp[b] >> numpy.wave_vectors[b];
    }
    const double np_per_k = cpu / static_cast<double>(count);
    std::printf(
        "round %d: numpy direct, same k: %.3f s wall, %.3f s CPU, %.3g s CPU per wave "
        "vector (%zu wave vectors); differs from direct by at most %.2e\n",
        round + 1, wall, cpu, np_per_k, count, worst_difference(d.sums, numpy));
    std::printf("round %d: per wave vector, numpy / gridded = %.0f, numpy / direct = %.2f\n",
                round + 1, np_per_k / g_per_k, np_per_k / d_per_k);
    std::fflush(stdout);
  }
  if (!script.empty()) std::filesystem::remove_all(dir);
  return 0;
}
