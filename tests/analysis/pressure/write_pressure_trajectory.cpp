// Writes a small synthetic trajectory whose per-interval observables describe a driven gas
// with known T, e, G and collision frequency (fixed-seed Gaussian scatter per interval), for
// the gran-analyze pressure command-line, schema and plot tests.
//
//   write_pressure_trajectory OUT.h5 L G SEED
// N = L^2 / 4 disks (nu = 0.196) in an L x L box, 200 frames 0.5 apart; T = 30 (+- 1 % per
// interval, the first 20 intervals at 2 T as a transient), e_eff = 0.7, omega = 7.

#include <cmath>
#include <cstdio>
#include <exception>
#include <random>
#include <string>
#include <vector>

#include "gran/formats/observables.hpp"
#include "gran/formats/trajectory_writer.hpp"

int main(int argc, char** argv) {
  namespace obs = gran::formats::observables;
  if (argc != 5) {
    std::fprintf(stderr, "usage: write_pressure_trajectory OUT.h5 L G SEED\n");
    return 2;
  }
  try {
    const double box = std::stod(argv[2]);
    const double g = std::stod(argv[3]);
    const auto particles = static_cast<std::size_t>(box * box / 4.0);
    gran::formats::TrajectoryHeader header;
    header.particle_count = particles;
    for (const auto& spec : obs::all) {
      header.observables.push_back(
          {std::string(spec.name), std::string(spec.unit), std::string(spec.meaning)});
    }
    header.parameters = {{"particles", static_cast<std::int64_t>(particles)}, {"box", box}};
    header.creator_version = "write_pressure_trajectory";
    auto writer = gran::formats::TrajectoryWriter::create(argv[1], header);
    gran::formats::Frame frame;
    frame.box = {box, box};
    for (std::size_t i = 0; i < particles; ++i) {
      const double x = static_cast<double>(i % 50) * box / 50.0;
      const double y =
          static_cast<double>(i / 50) * box / (static_cast<double>(particles / 50) + 1);
      frame.position.emplace_back(x, y);
      frame.velocity.emplace_back(0.0, 0.0);
    }
    std::mt19937_64 rng(std::stoull(argv[4]));
    std::normal_distribution<double> noise(0.0, 1.0);
    const double n = static_cast<double>(particles);
    for (int k = 0; k < 200; ++k) {
      frame.step = k;
      frame.time = 0.5 * k;
      const double dt = k == 0 ? 0.0 : 0.5;
      const double temperature = 30.0 * (k >= 1 && k <= 20 ? 2.0 : 1.0) * (1.0 + 0.01 * noise(rng));
      const double g_here = g * (1.0 + 0.01 * noise(rng));
      const double energy = n * temperature * dt;
      const double sum_u = 4.0 * energy * g_here;  // G = m sigma sum u / (4 energy)
      std::vector<double> values;
      for (const auto& spec : obs::all) {
        const std::string_view name = spec.name;
        double v = 0.0;
        if (name == obs::temperature.name) v = temperature;
        if (name == obs::interval_duration.name) v = dt;
        if (name == obs::interval_collisions.name) v = std::round(7.0 * n * dt / 2.0);
        if (name == obs::interval_sum_approach_speed.name) v = sum_u;
        if (name == obs::interval_sum_restitution_approach_speed.name) v = 0.7 * sum_u;
        if (name == obs::interval_sum_virial.name) v = 1.7 * sum_u / 2.0;
        if (name == obs::interval_thermal_energy_integral.name) v = energy;
        values.push_back(v);
      }
      writer.write_frame(frame, values);
    }
    writer.close();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "write_pressure_trajectory: %s\n", e.what());
    return 1;
  }
  return 0;
}
