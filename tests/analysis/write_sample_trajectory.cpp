// Writes a small synthetic trajectory for the command-line and plot smoke tests: random
// positions, a smooth shear-plus-noise velocity field (so the correlations are non-zero), the
// observables at T = 1.5 and an elastic collision log.
// Usage: write_sample_trajectory OUT.h5 BOX

#include <cmath>
#include <filesystem>
#include <iostream>
#include <random>
#include <string>

#include "analysis_files.hpp"
#include "collision_samples.hpp"
#include "corr_test_support.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: write_sample_trajectory OUT.h5 BOX\n";
    return 2;
  }
  using namespace gran::analysis;
  const double box = std::stod(argv[2]);
  const auto n = static_cast<std::size_t>(0.6 * box * box);
  std::mt19937_64 rng(static_cast<unsigned>(box * 1000));
  std::normal_distribution<double> g(0.0, 1.0);
  const double q = 2.0 * M_PI / box;
  std::vector<gran::formats::Frame> frames;
  for (int f = 0; f < 6; ++f) {
    gran::formats::Frame frame = test::random_positions(n, box, rng);
    for (std::size_t i = 0; i < n; ++i) {
      frame.velocity[i] = {std::sin(q * frame.position[i].y()) + g(rng), g(rng)};
    }
    frames.push_back(frame);
  }
  auto log = test::elastic_log(20000, 1.5, 5);
  for (std::size_t k = 0; k < log.size(); ++k) {
    log[k].time = 5.0 * (static_cast<double>(k) + 0.5) / static_cast<double>(log.size());
    log[k].j = 1;
  }
  const std::filesystem::path out = argv[1];
  if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path());
  test::write_trajectory(out, frames, 1.5, log, true);
  return 0;
}
