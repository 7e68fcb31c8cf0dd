// gran-analyze pressure on trajectory files written in the test with formats::TrajectoryWriter:
// observables with known P, T, G, the window selection, several runs and the fit, output files,
// and files that lack what the analysis needs.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "gran/analysis/pressure_run.hpp"
#include "gran/formats/error.hpp"
#include "gran/formats/observables.hpp"
#include "gran/formats/trajectory_reader.hpp"
#include "gran/formats/trajectory_writer.hpp"

namespace gran::analysis {
namespace {

namespace fs = std::filesystem;
namespace obs = formats::observables;

class TempDir {
 public:
  TempDir() {
    path_ = fs::temp_directory_path() /
            ("gran-pressure-test-" + std::to_string(std::random_device{}()) + "-" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] fs::path operator/(const std::string& name) const { return path_ / name; }

 private:
  fs::path path_;
};

// A run of N disks in an L x L box with frames every dt. Per interval the gas has temperature
// T, restitution e, G and collision frequency omega (so every ratio is exact); `transient`
// intervals at the start have temperature transient_temperature instead; `g_noise` adds a
// fixed-seed Gaussian scatter to G per interval (to give the fit non-zero error bars).
struct SyntheticRun {
  std::size_t particles = 64;
  double box = 16.0;
  double dt = 0.5;
  std::size_t frames = 101;
  double temperature = 2.0;
  double restitution = 0.75;
  double g = 1.3;
  double omega = 5.0;
  std::size_t transient = 0;
  double transient_temperature = 8.0;
  double g_noise = 0.0;
  std::uint64_t seed = 1;
  std::vector<std::string> omit;  ///< observables left out of the file
  double virial_sign = 1.0;       ///< -1 writes a negative virial sum (bad data)

  void write(const fs::path& path) const {
    formats::TrajectoryHeader header;
    header.particle_count = particles;
    for (const auto& spec : obs::all) {
      if (std::find(omit.begin(), omit.end(), std::string(spec.name)) != omit.end()) continue;
      header.observables.push_back(
          {std::string(spec.name), std::string(spec.unit), std::string(spec.meaning)});
    }
    header.parameters = {{"particles", static_cast<std::int64_t>(particles)}, {"box", box}};
    header.creator_version = "pressure test";
    auto writer = formats::TrajectoryWriter::create(path, header);
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> noise(0.0, 1.0);
    formats::Frame frame;
    frame.box = {box, box};
    for (std::size_t i = 0; i < particles; ++i) {
      frame.position.emplace_back(std::fmod(1.3 * static_cast<double>(i), box),
                                  std::fmod(0.7 * static_cast<double>(i * i), box));
      frame.velocity.emplace_back(0.0, 0.0);
    }
    for (std::size_t k = 0; k < frames; ++k) {
      frame.step = static_cast<std::int64_t>(k);
      frame.time = 3.0 + dt * static_cast<double>(k);  // the first frame need not be at t = 0
      const double duration = k == 0 ? 0.0 : dt;
      const double t = (k >= 1 && k <= transient) ? transient_temperature : temperature;
      const double g_here = g + (g_noise > 0.0 ? g_noise * noise(rng) : 0.0);
      const double n = static_cast<double>(particles);
      const double energy = n * t * duration;
      const double sum_u = 4.0 * energy * g_here;  // G = m sigma sum u / (4 energy), m = sigma = 1
      std::vector<double> values;
      for (const auto& spec : obs::all) {
        const std::string name(spec.name);
        if (std::find(omit.begin(), omit.end(), name) != omit.end()) continue;
        double v = 0.0;
        if (name == obs::interval_duration.name) v = duration;
        if (name == obs::interval_collisions.name) v = omega * n * duration / 2.0;
        if (name == obs::interval_sum_approach_speed.name) v = sum_u;
        if (name == obs::interval_sum_restitution_approach_speed.name) v = restitution * sum_u;
        if (name == obs::interval_sum_virial.name) {
          v = virial_sign * (1.0 + restitution) * sum_u / 2.0;
        }
        if (name == obs::interval_thermal_energy_integral.name) v = energy;
        if (name == obs::temperature.name) v = t;
        values.push_back(v);
      }
      writer.write_frame(frame, values);
    }
    writer.close();
  }
};

template <class Exception>
std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Exception& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an exception";
  return {};
}

/// The FormatError message of analyze_pressure_file on `file`, checked to name the file.
std::string format_error_of(const fs::path& file) {
  const std::string what =
      message_of<formats::FormatError>([&] { (void)analyze_pressure_file(file, 0.0, 10); });
  EXPECT_NE(what.find(file.filename().string()), std::string::npos) << what;
  return what;
}

TEST(PressureFile, ExactAnswersFromTheFile) {
  TempDir dir;
  const SyntheticRun spec;
  spec.write(dir / "run.h5");
  const PressureRun run = analyze_pressure_file(dir / "run.h5", 0.0, 10);
  const double n = 64.0 / 256.0;
  const double z = 1.0 + (1.0 + spec.restitution) * spec.g;
  constexpr double tol = 1e-12;
  EXPECT_EQ(run.system.particles, 64u);
  EXPECT_DOUBLE_EQ(run.box_edge, 16.0);
  EXPECT_NEAR(run.packing_fraction, 64.0 * std::numbers::pi / (4.0 * 256.0), tol);
  EXPECT_EQ(run.seeds.front().first_frame, 0u);
  EXPECT_EQ(run.result.intervals, 100u);
  EXPECT_NEAR(run.result.duration, 50.0, 1e-9);
  EXPECT_NEAR(run.result.temperature.mean, 2.0, tol);
  EXPECT_NEAR(run.result.pressure.mean, n * 2.0 * z, tol);
  EXPECT_NEAR(run.result.compressibility.mean, z, tol);
  EXPECT_NEAR(run.result.restitution.mean, 0.75, tol);
  EXPECT_NEAR(run.result.g.mean, 1.3, tol);
  EXPECT_NEAR(run.result.g_approach.mean, 1.3, tol);
  EXPECT_NEAR(run.result.collision_frequency.mean, 5.0, tol);
  EXPECT_NEAR(run.result.g_frequency.mean,
              std::sqrt(std::numbers::pi) * 5.0 / (8.0 * std::sqrt(2.0)), tol);
  EXPECT_NEAR(run.result.g.error, 0.0, tol);
  EXPECT_EQ(run.result.blocks.size(), 10u);
}

TEST(PressureFile, SkipDiscardsTheTransient) {
  TempDir dir;
  SyntheticRun spec;
  spec.frames = 201;
  spec.transient = 10;  // intervals of frames 1..10, t = 3 .. 8
  spec.write(dir / "run.h5");

  // --skip 5 (from the first frame at t = 3): the window starts at frame 10, whose own
  // interval is left out, so only steady intervals remain: exact values.
  const PressureRun skipped = analyze_pressure_file(dir / "run.h5", 5.0, 10);
  EXPECT_EQ(skipped.seeds.front().first_frame, 10u);
  EXPECT_FALSE(skipped.seeds.front().skip_automatic);
  EXPECT_DOUBLE_EQ(skipped.seeds.front().window_start, 8.0);
  EXPECT_EQ(skipped.result.intervals, 190u);
  EXPECT_NEAR(skipped.result.temperature.mean, 2.0, 1e-12);

  // Keeping everything: the time average includes the 10 hot intervals.
  const PressureRun all = analyze_pressure_file(dir / "run.h5", 0.0, 10);
  EXPECT_NEAR(all.result.temperature.mean, (10 * 8.0 + 190 * 2.0) / 200.0, 1e-12);

  // Automatic: the start 0 fails (first block hot), 1/20 of 200 intervals = frame 10 passes.
  const PressureRun automatic = analyze_pressure_file(dir / "run.h5", std::nullopt, 10);
  EXPECT_TRUE(automatic.seeds.front().skip_automatic);
  EXPECT_EQ(automatic.seeds.front().first_frame, 10u);
  EXPECT_NEAR(automatic.result.temperature.mean, 2.0, 1e-12);
  EXPECT_NEAR(automatic.result.g.mean, 1.3, 1e-12);

  const std::string beyond = message_of<std::invalid_argument>(
      [&] { (void)analyze_pressure_file(dir / "run.h5", 1000.0, 10); });
  EXPECT_NE(beyond.find("--skip"), std::string::npos) << beyond;
  EXPECT_NE(beyond.find("run.h5"), std::string::npos) << beyond;
  const std::string few = message_of<std::invalid_argument>(
      [&] { (void)analyze_pressure_file(dir / "run.h5", 97.0, 10); });  // 4 intervals left
  EXPECT_NE(few.find("--blocks"), std::string::npos) << few;
}

/// T, P and G over the frame intervals (first, last] of `file`, summed straight from its
/// per-frame observables with the formulas of data-schema/results/pressure.md (m = sigma = 1).
struct DirectPressure {
  double temperature, pressure, g;
};
DirectPressure direct_pressure(const fs::path& file, std::size_t first, std::size_t last) {
  const formats::TrajectoryReader reader(file);
  auto sum = [&](const obs::Spec& spec) {
    const std::vector<double> v = reader.observable(std::string(spec.name));
    double total = 0.0;
    for (std::size_t k = first + 1; k <= last; ++k) total += v[k];
    return total;
  };
  const double n_particles = static_cast<double>(reader.info().particle_count);
  const double area = reader.info().first_box.x() * reader.info().first_box.y();
  const double t = sum(obs::interval_duration);
  const double temperature = sum(obs::interval_thermal_energy_integral) / (n_particles * t);
  const double pressure =
      n_particles / area * temperature + sum(obs::interval_sum_virial) / (2.0 * area * t);
  const double z = pressure / (n_particles / area * temperature);
  const double e =
      sum(obs::interval_sum_restitution_approach_speed) / sum(obs::interval_sum_approach_speed);
  return {temperature, pressure, (z - 1.0) / (1.0 + e)};
}

TEST(PressureFile, FramesSelectTheWindow) {
  TempDir dir;
  SyntheticRun spec;
  spec.frames = 201;
  spec.transient = 10;  // intervals of frames 1..10 are hot: a window reaching them shows it
  spec.g_noise = 0.05;  // G and the virial differ from interval to interval
  spec.write(dir / "run.h5");
  const fs::path file = dir / "run.h5";
  // Sums of the same intervals in another order: equal to rounding (1e-12 relative).
  auto expect_direct = [&](const PressureRun& run, std::size_t first, std::size_t last) {
    const DirectPressure direct = direct_pressure(file, first, last);
    EXPECT_EQ(run.seeds.front().first_frame, first);
    EXPECT_EQ(run.seeds.front().last_frame, last);
    EXPECT_FALSE(run.seeds.front().skip_automatic);
    EXPECT_NEAR(run.result.temperature.mean, direct.temperature, 1e-12 * direct.temperature);
    EXPECT_NEAR(run.result.pressure.mean, direct.pressure, 1e-12 * direct.pressure);
    EXPECT_NEAR(run.result.g.mean, direct.g, 1e-12 * direct.g);
  };

  // 5:60 is frames 5 .. 59: the intervals of frames 6 .. 59, five of them hot.
  const PressureRun early =
      analyze_pressure_file(file, std::nullopt, 10, FrameRange::parse("5:60"));
  EXPECT_EQ(early.result.intervals, 54u);
  EXPECT_EQ(early.seeds.front().frame_selection, "5:60:1");
  EXPECT_GT(early.result.temperature.mean, 2.0 + 0.1);  // no transient detected or skipped
  expect_direct(early, 5, 59);

  // Negative indices count from the end, as in every command: the last 50 frames.
  const PressureRun tail = analyze_pressure_file(file, std::nullopt, 10, FrameRange::parse("-50:"));
  EXPECT_EQ(tail.result.intervals, 49u);
  expect_direct(tail, 151, 200);

  // A step: frames 30, 40, ..., 130, one sample per 10 frame intervals; the same time as
  // 30:131, so the same means, from 10 samples instead of 100.
  const PressureRun stepped =
      analyze_pressure_file(file, std::nullopt, 5, FrameRange::parse("30:131:10"));
  EXPECT_EQ(stepped.result.intervals, 10u);
  expect_direct(stepped, 30, 130);
  const PressureRun unstepped =
      analyze_pressure_file(file, std::nullopt, 5, FrameRange::parse("30:131"));
  EXPECT_EQ(unstepped.result.intervals, 100u);
  EXPECT_NEAR(stepped.result.g.mean, unstepped.result.g.mean, 1e-12);

  // The same run written only up to frame 130 (the same values frame by frame): an open stop
  // ends the window at the file's last frame.
  SyntheticRun cut = spec;
  cut.frames = 131;
  cut.write(dir / "cut.h5");
  const PressureRun whole_cut =
      analyze_pressure_file(dir / "cut.h5", std::nullopt, 10, FrameRange::parse("30:"));
  EXPECT_NEAR(whole_cut.result.g.mean, unstepped.result.g.mean, 1e-12);
  EXPECT_NEAR(whole_cut.result.pressure.mean, unstepped.result.pressure.mean, 1e-12);

  // One frame is no interval; frames outside the file and too few samples for the blocks
  // are refused, naming the file and the option.
  for (const char* bad : {"5:6", "150:300", "0:8"}) {
    const std::string what = message_of<std::invalid_argument>(
        [&] { (void)analyze_pressure_file(file, std::nullopt, 10, FrameRange::parse(bad)); });
    EXPECT_NE(what.find("run.h5"), std::string::npos) << what;
    EXPECT_NE(what.find(std::string(bad) == "0:8" ? "--blocks" : "--frames"), std::string::npos)
        << what;
  }
  PressureConfig both;
  both.inputs = {file};
  both.skip = 5.0;
  both.frames = "10:";
  const std::string what = message_of<std::invalid_argument>([&] { (void)compute_pressure(both); });
  EXPECT_NE(what.find("--skip"), std::string::npos) << what;
}

TEST(PressureFile, MissingObservableNamesTheDataset) {
  TempDir dir;
  SyntheticRun spec;
  spec.omit = {std::string(obs::interval_sum_virial.name)};
  spec.write(dir / "novirial.h5");
  const std::string what = format_error_of(dir / "novirial.h5");
  EXPECT_NE(what.find("/observables/interval_sum_virial"), std::string::npos) << what;
}

TEST(PressureFile, BadValuesNameTheDataset) {
  TempDir dir;
  SyntheticRun spec;
  spec.virial_sign = -1.0;
  spec.write(dir / "negative.h5");
  const std::string what = format_error_of(dir / "negative.h5");
  EXPECT_NE(what.find("/observables/interval_sum_virial"), std::string::npos) << what;
  EXPECT_NE(what.find("frame 1"), std::string::npos) << what;
}

TEST(PressureFile, DurationsMustMatchTheFrameTimes) {
  // Frames one time unit apart whose declared interval durations are half that.
  TempDir dir;
  formats::TrajectoryHeader header;
  header.particle_count = 4;
  header.observables.push_back({std::string(obs::interval_duration.name), "sigma/v0", "d"});
  for (const auto& s : {obs::interval_collisions, obs::interval_sum_approach_speed,
                        obs::interval_sum_restitution_approach_speed, obs::interval_sum_virial,
                        obs::interval_thermal_energy_integral}) {
    header.observables.push_back({std::string(s.name), std::string(s.unit), "x"});
  }
  {
    auto writer = formats::TrajectoryWriter::create(dir / "mismatch.h5", header);
    formats::Frame frame;
    frame.box = {10.0, 10.0};
    frame.position = {{1, 1}, {3, 3}, {5, 5}, {7, 7}};
    frame.velocity = {{0, 0}, {0, 0}, {0, 0}, {0, 0}};
    for (int k = 0; k < 30; ++k) {
      frame.step = k;
      frame.time = 1.0 * k;
      const double d = k == 0 ? 0.0 : 0.5;  // half the frame spacing
      writer.write_frame(frame, std::vector<double>{d, 1.0, 1.0, 1.0, 1.0, 1.0});
    }
  }
  const std::string what = format_error_of(dir / "mismatch.h5");
  EXPECT_NE(what.find("/observables/interval_duration"), std::string::npos) << what;
}

TEST(PressureRunCommand, SeveralRunsFitAndOutputFiles) {
  TempDir dir;
  // Three box sizes with G = 1.3 - 0.04 log2(L / 16) plus noise of 0.01 per interval: 400
  // intervals give an error of about 0.0005 per run; the fitted line must pass within 5 of
  // those (and its own errors) of the truth.
  std::vector<fs::path> inputs;
  const std::vector<double> boxes{16.0, 32.0, 64.0};
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    SyntheticRun spec;
    spec.box = boxes[i];
    spec.particles = static_cast<std::size_t>(boxes[i] * boxes[i] / 4.0);
    spec.frames = 401;
    spec.g = 1.3 - 0.04 * std::log2(boxes[i] / 16.0);
    spec.g_noise = 0.01;
    spec.seed = 100 + i;
    inputs.push_back(dir / ("L" + std::to_string(i) + ".h5"));
    spec.write(inputs.back());
  }
  PressureConfig options;
  options.inputs = {inputs[2], inputs[0], inputs[1]};  // order of the files does not matter
  options.skip = 0.0;
  options.fit = true;
  options.fit_ranges = {"all", "largest=2"};
  options.output = dir / "pressure.h5";
  std::ostringstream out;
  const PressureReport report = run_pressure(options, out);
  ASSERT_EQ(report.runs.size(), 3u);
  ASSERT_EQ(report.fits.size(), 2u);
  const LogFit& all = report.fits[0].fit;
  EXPECT_EQ(report.fits[0].runs, (std::vector<std::size_t>{1, 2, 0}));
  EXPECT_EQ(report.fits[1].runs, (std::vector<std::size_t>{2, 0}));
  EXPECT_DOUBLE_EQ(all.l0, 16.0);
  EXPECT_LT(std::abs(all.a - 1.3), 5.0 * all.a_error);
  EXPECT_LT(std::abs(all.b + 0.04), 5.0 * all.b_error);
  EXPECT_GT(all.a_error, 1e-5);
  EXPECT_LT(all.a_error, 5e-3);
  EXPECT_TRUE(fs::exists(options.output));
  const std::string text = out.str();
  for (const char* needle : {"1.3 - 0.04 log2(L/L0)", "1.295 - 0.038 log2(L/L0)", "fit 'all'",
                             "fit 'largest=2'", "L0 = 16"}) {
    EXPECT_NE(text.find(needle), std::string::npos) << needle << "\n" << text;
  }

  options.output = dir / "pressure.csv";
  (void)run_pressure(options, out);
  // One table per file: runs in pressure.csv, the others beside it.
  std::string csv_text;
  for (const char* file : {"pressure.csv", "pressure.fit.csv", "pressure.run0.blocking.csv"}) {
    std::ifstream csv(dir / file);
    EXPECT_TRUE(csv) << file;
    csv_text.append(std::istreambuf_iterator<char>(csv), std::istreambuf_iterator<char>());
  }
  EXPECT_NE(csv_text.find("\nrun,L,Lx,Ly,N,nu"), std::string::npos);
  EXPECT_NE(csv_text.find("G_error"), std::string::npos);
  EXPECT_NE(csv_text.find("# file pressure.fit.csv table fit"), std::string::npos);
  EXPECT_NE(csv_text.find("chi2_per_dof"), std::string::npos);

  // L0 by hand moves only the intercept.
  options.l0 = 32.0;
  const PressureReport shifted = run_pressure(options, out);
  EXPECT_NEAR(shifted.fits[0].fit.a, all.a + all.b, 1e-12);

  // Independent noise over 400 intervals: every error bar passes the blocking check, and the
  // result says so. The tables of the check are in the file.
  for (const PressureRun& run : report.runs) EXPECT_TRUE(run.result.unconverged.empty());
  EXPECT_EQ(text.find("have not converged"), std::string::npos) << text;
  for (const char* needle :
       {"errors_converged", "G_error_converged", "run0/blocking", "G_converged", "Lee, Conduit"}) {
    EXPECT_NE(csv_text.find(needle), std::string::npos) << needle;
  }
  // 10 intervals in 10 blocks cannot pass it (blocks of one interval, B = 1, never do): the
  // warning names the quantities and the fit that uses the run says that its chi2 is inflated.
  SyntheticRun short_run;
  short_run.box = 24.0;
  short_run.particles = 144;
  short_run.frames = 11;
  short_run.g = 1.3 - 0.04 * std::log2(24.0 / 16.0);
  short_run.g_noise = 0.01;
  short_run.seed = 7;
  short_run.write(dir / "short.h5");
  options.inputs = {inputs[0], dir / "short.h5"};
  options.fit_ranges = {"all"};
  options.l0.reset();
  options.output = dir / "short.csv";
  std::ostringstream short_out;
  const PressureReport flagged = run_pressure(options, short_out);
  EXPECT_TRUE(flagged.runs[0].result.unconverged.empty());
  const auto& names = flagged.runs[1].result.unconverged;
  EXPECT_NE(std::find(names.begin(), names.end(), "G"), names.end());
  for (const char* needle : {"warning: the error bars of", "G", "run1/blocking",
                             "the G errors of 1 of these runs have not converged"}) {
    EXPECT_NE(short_out.str().find(needle), std::string::npos) << needle << '\n' << short_out.str();
  }
}

// Liu's equation of state against Kolafa & Rottner at nu = 0.5 (the value the simulation tests
// pin): the two fits to simulations agree to 3e-4 there, so 5e-4 is the tolerance; and the
// exact low-density limit Z = 1 + 2 nu + ..., checked at nu = 1e-4 to 1e-6.
TEST(PressureReference, LiuAgreesWithKolafaRottnerAndTheVirialLimit) {
  namespace ref = pressure_reference;
  EXPECT_NEAR(ref::elastic_z_at(0.5) / ref::elastic_z - 1.0, 0.0, 5e-4);
  EXPECT_NEAR(ref::elastic_g_at(0.5) / ref::elastic_g - 1.0, 0.0, 5e-4);
  EXPECT_NEAR((ref::elastic_z_at(1e-4) - 1.0) / 1e-4, 2.0, 1e-3);
  EXPECT_DOUBLE_EQ(ref::elastic_z_at(0.0), 1.0);
  EXPECT_LT(ref::elastic_g_at(0.4), ref::elastic_g_at(0.5));
}

TEST(PressureReference, NoneBeyondTheHardDiskFluid) {
  namespace ref = pressure_reference;
  EXPECT_TRUE(std::isfinite(ref::elastic_z_at(ref::fluid_limit)));
  EXPECT_TRUE(std::isnan(ref::elastic_z_at(0.72)));
  EXPECT_TRUE(std::isnan(ref::elastic_g_at(0.9)));
  EXPECT_TRUE(std::isnan(ref::elastic_z_at(-0.1)));
}

// A run at nu = 0.4 is compared with elastic disks at nu = 0.4, never with the nu = 0.5 value.
TEST(PressureRunCommand, ElasticReferenceIsAtTheRunsPackingFraction) {
  TempDir dir;
  SyntheticRun spec;
  spec.box = 20.0;
  spec.particles = 200;  // nu = 200 pi / (4 * 400) = 0.3927
  spec.write(dir / "nu04.h5");
  PressureConfig options;
  options.inputs = {dir / "nu04.h5"};
  options.skip = 0.0;
  options.output = dir / "pressure.csv";
  std::ostringstream out;
  (void)run_pressure(options, out);
  const double nu = 200.0 * std::numbers::pi / 1600.0;
  char expected[128];
  std::snprintf(expected, sizeof expected,
                "elastic hard disks at nu = %.4f (Liu's equation of state): G = %.5f", nu,
                pressure_reference::elastic_g_at(nu));
  const std::string text = out.str();
  EXPECT_NE(text.find(expected), std::string::npos) << text;
  EXPECT_EQ(text.find("nu = 0.5"), std::string::npos) << text;
  EXPECT_EQ(text.find("1.55318"), std::string::npos) << text;
  std::ifstream csv(options.output);
  std::string csv_text((std::istreambuf_iterator<char>(csv)), std::istreambuf_iterator<char>());
  EXPECT_NE(csv_text.find("G_elastic"), std::string::npos);
}

TEST(PressureRunCommand, DegenerateFitsAndBadOptionsAreRefused) {
  TempDir dir;
  SyntheticRun spec;
  spec.g_noise = 0.01;
  spec.write(dir / "a.h5");
  spec.seed = 2;
  spec.write(dir / "b.h5");
  PressureConfig options;
  options.skip = 0.0;
  options.fit = true;
  options.output = dir / "out.h5";

  options.inputs = {dir / "a.h5"};
  std::ostringstream out;
  std::string what = message_of<std::invalid_argument>([&] { (void)run_pressure(options, out); });
  EXPECT_NE(what.find("at least two runs"), std::string::npos) << what;

  options.inputs = {dir / "a.h5", dir / "b.h5"};  // same L twice
  what = message_of<std::invalid_argument>([&] { (void)run_pressure(options, out); });
  EXPECT_NE(what.find("same L"), std::string::npos) << what;
  EXPECT_FALSE(fs::exists(options.output));  // nothing written on failure

  options.fit_ranges = {"largest=two"};
  what = message_of<std::invalid_argument>([&] { (void)run_pressure(options, out); });
  EXPECT_NE(what.find("--fit-range"), std::string::npos) << what;

  options.fit_ranges.clear();
  options.fit = false;
  options.output = dir / "out.txt";
  what = message_of<std::invalid_argument>([&] { (void)run_pressure(options, out); });
  EXPECT_NE(what.find("out.txt"), std::string::npos) << what;
}

}  // namespace
}  // namespace gran::analysis
