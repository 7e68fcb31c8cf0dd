// Writes a small synthetic trajectory for the vortex/snapshot command-line and plot smoke
// tests: N disks at uniform random places in an L x L box, velocities = Gaussian noise (T = 1)
// plus a random divergence-free flow of a few long-wavelength modes, so that neighbours move
// alike and the co-moving field shows a vortex pair. Frames every 0.5 sigma/v0, each with new
// positions and modes (independent samples), fixed seed.
// Usage: write_vortex_trajectory OUT.h5 N L FRAMES

#include <cmath>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <random>
#include <string>

#include "gran/formats/observables.hpp"
#include "gran/formats/trajectory_writer.hpp"

namespace {

void write(int argc, char** argv);

}  // namespace

int main(int argc, char** argv) {
  if (argc != 5) {
    std::cerr << "usage: write_vortex_trajectory OUT.h5 N L FRAMES\n";
    return 2;
  }
  try {
    write(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "write_vortex_trajectory: error: " << e.what() << '\n';
    return 1;
  }
  return 0;
}

namespace {

void write(int /*argc*/, char** argv) {
  const std::filesystem::path out = argv[1];
  if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path());
  const auto n = static_cast<std::size_t>(std::stoul(argv[2]));
  const double box = std::stod(argv[3]);
  const auto frames = static_cast<std::size_t>(std::stoul(argv[4]));
  namespace obs = gran::formats::observables;
  gran::formats::TrajectoryHeader header;
  header.particle_count = n;
  for (const auto& spec : {obs::interval_duration, obs::interval_collisions}) {
    header.observables.push_back(
        {std::string(spec.name), std::string(spec.unit), std::string(spec.meaning)});
  }
  header.creator_version = "write_vortex_trajectory";
  auto writer = gran::formats::TrajectoryWriter::create(argv[1], header);
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> where(0.0, box);
  std::uniform_real_distribution<double> phase(0.0, 2.0 * std::numbers::pi);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (std::size_t f = 0; f < frames; ++f) {
    // psi = sum_m a sin(k_m . x + phi_m); u = (dpsi/dy, -dpsi/dx). Wave vectors fit the box.
    struct Mode {
      double kx, ky, phi;
    };
    std::vector<Mode> modes;
    for (int mx = -2; mx <= 2; ++mx) {
      for (int my = 0; my <= 2; ++my) {
        if (my == 0 && mx <= 0) continue;
        const double k = 2.0 * std::numbers::pi / box;
        modes.push_back({k * mx, k * my, phase(rng)});
      }
    }
    gran::formats::Frame frame;
    frame.step = static_cast<std::int64_t>(f);
    frame.time = 0.5 * static_cast<double>(f);
    frame.box = {box, box};
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector2d p{where(rng), where(rng)};
      Eigen::Vector2d u = Eigen::Vector2d::Zero();
      for (const Mode& m : modes) {
        const double amplitude = 0.6 / std::hypot(m.kx, m.ky);  // |u| ~ 0.6 per mode
        const double c = std::cos(m.kx * p.x() + m.ky * p.y() + m.phi);
        u += amplitude * c * Eigen::Vector2d(m.ky, -m.kx);
      }
      frame.position.push_back(p);
      frame.velocity.push_back(u + Eigen::Vector2d(gauss(rng), gauss(rng)));
    }
    const std::vector<double> values{f == 0 ? 0.0 : 0.5, f == 0 ? 0.0 : static_cast<double>(n)};
    writer.write_frame(frame, values);
  }
  writer.close();
  std::cout << "wrote " << argv[1] << ": N = " << n << ", L = " << box << ", " << frames
            << " frames\n";
}

}  // namespace
