// Velocity structure factors (gran/analysis/structure_factor.hpp): counting of wave vectors,
// direct against gridded, analytic limits (independent Gaussian velocities, a transverse shear
// wave), the Hankel relations on an analytic pair of correlations, parameter validation.

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <fstream>
#include <map>
#include <numbers>
#include <random>
#include <set>
#include <stdexcept>
#include <string>

#include "gran/analysis/structure_factor.hpp"
#include "gran/analysis/structure_factor_hankel.hpp"
#include "gran/analysis/structure_factor_table.hpp"

namespace gran::analysis {
namespace {

constexpr double pi = std::numbers::pi;

formats::Frame random_frame(std::size_t n, Eigen::Vector2d box, double temperature, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, std::sqrt(temperature));
  formats::Frame frame;
  frame.box = box;
  for (std::size_t i = 0; i < n; ++i) {
    frame.position.emplace_back(box.x() * unit(rng), box.y() * unit(rng));
    frame.velocity.emplace_back(gauss(rng), gauss(rng));
  }
  return frame;
}

/// Like a gran frame at nu = 0.5: disks on a jittered lattice (no overlaps), a swirling flow
/// several times the thermal speed plus thermal noise, a drift of the whole frame.
formats::Frame gran_like_frame(Eigen::Vector2d box, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> jitter(-0.1, 0.1);
  formats::Frame frame;
  frame.box = box;
  const double spacing = std::sqrt(pi / 4.0 / 0.5);  // nu = 0.5 for unit disks
  const auto nx = static_cast<std::size_t>(box.x() / spacing);
  const auto ny = static_cast<std::size_t>(box.y() / spacing);
  const double ax = box.x() / static_cast<double>(nx);
  const double ay = box.y() / static_cast<double>(ny);
  const double qx = 2 * pi / box.x();
  const double qy = 2 * pi / box.y();
  for (std::size_t i = 0; i < nx; ++i) {
    for (std::size_t j = 0; j < ny; ++j) {
      const double x = (static_cast<double>(i) + 0.5) * ax + jitter(rng);
      const double y = (static_cast<double>(j) + 0.5) * ay + jitter(rng);
      frame.position.emplace_back(x, y);
      const Eigen::Vector2d swirl{std::sin(qy * y) + 0.5 * std::sin(3 * qy * y),
                                  std::cos(2 * qx * x)};
      frame.velocity.emplace_back(3.0 * swirl + Eigen::Vector2d{0.4 + gauss(rng), gauss(rng)});
    }
  }
  return frame;
}

TEST(StructureFactorCounting, HalfPlaneSumEqualsFullPlaneSum) {
  // Brute force over every wave vector of the full plane, k and -k separately.
  const Eigen::Vector2d box{7.0, 5.5};
  const formats::Frame f = random_frame(40, box, 1.0, 3);
  const double dk = 0.7;
  const double k_max = 6.0;
  const StructureSums sums = structure_sums_direct(box, f.position, f.velocity, dk, k_max);
  StructureSums brute(structure_bins(dk, k_max));
  for (int nx = -10; nx <= 10; ++nx) {
    for (int ny = -10; ny <= 10; ++ny) {
      const Eigen::Vector2d k{2 * pi * nx / box.x(), 2 * pi * ny / box.y()};
      if (k.norm() == 0.0 || k.norm() >= k_max) continue;
      const Eigen::Vector2d u = k / k.norm();
      std::complex<double> par = 0.0;
      std::complex<double> perp = 0.0;
      for (std::size_t j = 0; j < f.size(); ++j) {
        const std::complex<double> e = std::polar(1.0, k.dot(f.position[j]));
        par += u.dot(f.velocity[j]) * e;
        perp += (u.x() * f.velocity[j].y() - u.y() * f.velocity[j].x()) * e;
      }
      const auto b = static_cast<std::size_t>(k.norm() / dk);
      brute.par[b] += std::norm(par) / static_cast<double>(f.size());
      brute.perp[b] += std::norm(perp) / static_cast<double>(f.size());
      brute.wave_vectors[b] += 1.0;
    }
  }
  for (std::size_t b = 0; b < sums.bins(); ++b) {
    EXPECT_EQ(sums.wave_vectors[b], brute.wave_vectors[b]) << "bin " << b;
    EXPECT_NEAR(sums.par[b], brute.par[b], 1e-9 * (1.0 + brute.par[b])) << "bin " << b;
    EXPECT_NEAR(sums.perp[b], brute.perp[b], 1e-9 * (1.0 + brute.perp[b])) << "bin " << b;
  }
}

/// Per bin |gridded - direct| / direct for S_par and S_perp, worst over bins; tolerance 1e-3.
void expect_gridded_matches_direct(const formats::Frame& f, double dk, double k_max) {
  std::vector<Eigen::Vector2d> v(f.velocity);
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& x : v) mean += x;
  mean /= static_cast<double>(v.size());
  for (auto& x : v) x -= mean;
  const StructureSums direct = structure_sums_direct(f.box, f.position, v, dk, k_max);
  GriddedStructure grid(2.0, 6);
  const StructureSums gridded = grid.compute(f.box, f.position, v, dk, k_max);
  double worst = 0.0;
  std::size_t checked = 0;
  for (std::size_t b = 0; b < direct.bins(); ++b) {
    ASSERT_EQ(direct.wave_vectors[b], gridded.wave_vectors[b]) << "bin " << b;
    if (direct.wave_vectors[b] == 0.0) continue;
    for (const auto& [d, g] :
         {std::pair{direct.par[b], gridded.par[b]}, std::pair{direct.perp[b], gridded.perp[b]}}) {
      const double rel = std::abs(g - d) / d;
      worst = std::max(worst, rel);
      EXPECT_LT(rel, 1e-3) << "bin " << b << " (k = " << (static_cast<double>(b) + 0.5) * dk
                           << "): direct " << d << ", gridded " << g;
      ++checked;
    }
  }
  std::printf("gridded vs direct: %zu bin values, worst relative difference %.2e (grid %d x %d)\n",
              checked, worst, grid.grid_size().x(), grid.grid_size().y());
  EXPECT_GT(checked, 50u);
}

TEST(StructureFactorGridded, MatchesDirectOnRandomConfiguration) {
  const Eigen::Vector2d box{50.0, 50.0};
  expect_gridded_matches_direct(random_frame(3000, box, 1.0, 11), default_dk(box), 2 * pi);
}

TEST(StructureFactorGridded, MatchesDirectOnGranLikeConfiguration) {
  // A rectangular box, lattice-like positions (Bragg peaks of the density near k = 5 / sigma)
  // and a flow that concentrates momentum at the smallest k.
  const Eigen::Vector2d box{60.0, 40.0};
  const formats::Frame f = gran_like_frame(box, 5);
  expect_gridded_matches_direct(f, default_dk(box), 2 * pi);
}

// Independent Gaussian velocities of variance T per component at independent uniform
// positions: for k != 0, F_a(k) = sum_j u_j^a e^{ik.r_j} (u = v - V) is a sum of N independent
// terms, so S_a(k) / T is exponentially distributed with mean 1 - 1/N (the -1/N from removing
// the mean velocity), independent between wave vectors other than k and -k and between par
// and perp. A bin with m = wave_vectors / 2 distinct pairs, averaged over F frames, then has
// mean 1 - 1/N and variance 1 / (m F). Test: chi^2 = sum over bins of par and perp of
// z^2, z = (S/T - 1 + 1/N) sqrt(m F), below the chi^2 quantile with P(exceed) = 1e-4
// (Wilson-Hilferty); and the reported block errors agree with the analytic ones within 15 %
// in root mean square (the error estimate of each bin scatters by ~1/sqrt(2 (F - 1)) = 16 %,
// over ~100 bins by ~2 %).
TEST(StructureFactorPhysics, GaussianVelocitiesGiveTemperatureAtEveryK) {
  const std::size_t n = 2000;
  const Eigen::Vector2d box{50.0, 50.0};
  const double temperature = 1.3;
  const std::size_t frames = 20;
  StructureFactorConfig params;
  params.dk = default_dk(box);
  StructureFactor sf(params);
  for (std::size_t f = 0; f < frames; ++f) {
    sf.accumulate(random_frame(n, box, temperature, 100 + static_cast<unsigned>(f)));
  }
  const StructureFactorResult r = sf.result(frames);
  double chi2 = 0.0;
  double error_ratio2 = 0.0;
  std::size_t dof = 0;
  const double expected = 1.0 - 1.0 / static_cast<double>(n);
  for (std::size_t b = 0; b < sf.bins(); ++b) {
    if (r.wave_vectors[b] == 0.0) continue;
    const double sigma = 1.0 / std::sqrt(0.5 * r.wave_vectors[b] * static_cast<double>(frames));
    for (const MeanError& me : {r.s_par_over_T[b], r.s_perp_over_T[b]}) {
      chi2 += std::pow((me.mean - expected) / sigma, 2);
      error_ratio2 += std::pow(me.error / sigma, 2);
      ++dof;
    }
    EXPECT_NEAR(r.s_par[b].mean / temperature, r.s_par_over_T[b].mean, 0.05) << "bin " << b;
  }
  const auto nu = static_cast<double>(dof);
  const double bound =
      nu * std::pow(1.0 - 2.0 / (9.0 * nu) + 3.719 * std::sqrt(2.0 / (9.0 * nu)), 3);
  const double rms_ratio = std::sqrt(error_ratio2 / nu);
  std::printf(
      "Gaussian velocities: chi^2 = %.1f for %zu values (bound %.1f), rms block error / "
      "analytic = %.3f, method %s\n",
      chi2, dof, bound, rms_ratio, sf.method_used().c_str());
  EXPECT_GT(dof, 90u);
  EXPECT_LT(chi2, bound);
  EXPECT_NEAR(rms_ratio, 1.0, 0.15);
}

// v = (A sin(q y), 0), q = 2 pi / L, lab frame, N uniform random positions. The bin
// [q, 1.25 q) holds exactly the four wave vectors (+-q, 0), (0, +-q).
//  - k = (0, +-q): v is across k, F_perp = A sum_j sin(q y_j) e^{+-i q y_j}
//    = +-A (sum_j e^{2iqy_j} - N) / 2i, so S_perp = (A^2 / 4N) |N - Z|^2, Z = sum_j e^{2iqy_j}:
//    mean A^2 (N + 1) / 4, standard deviation A^2 sqrt(2N) / 4 (Re Z is Gaussian, variance N/2).
//    S_par = 0 there. At k = (+-q, 0), S_perp = 0 (v_y = 0).
//  - k = (+-q, 0): v is along k, F_par = A sum_j sin(q y_j) e^{+-i q x_j}, a sum of N
//    independent terms of mean 0 (x_j uniform): S_par is exponential with mean A^2 / 2.
// Over the bin: S_perp = A^2 (N + 1) / 8 with standard deviation A^2 sqrt(2N) / 8 per frame
// (k and -k coincide), S_par = A^2 / 4 times an Exp(1) per frame: the random-position noise.
// Tests over F = 40 frames: S_perp within 5 standard deviations (P = 6e-7); S_par / (A^2 / 4)
// between 0.4 and 2 (the mean of 40 Exp(1) values: by the Chernoff bound outside with
// P < (2/e)^40 + (0.4 e^0.6)^40 < 1e-5; the transverse signal, N / 2 times larger, must not
// leak into it). The gridded method must agree within 1e-3 as elsewhere.
TEST(StructureFactorPhysics, ShearWaveIsTransverse) {
  const std::size_t n = 4096;
  const double length = 64.0;
  const double amplitude = 0.5;
  const std::size_t frames = 40;
  const double q = 2 * pi / length;
  StructureFactorConfig params;
  params.dk = 0.25 * q;
  params.k_max = 2.0 * q;
  params.lab_frame = true;
  StructureFactor sf(params);
  StructureFactorConfig gridded_params = params;
  gridded_params.method = StructureFactorMethod::gridded;
  StructureFactor gridded(gridded_params);
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> unit(0.0, length);
  for (std::size_t f = 0; f < frames; ++f) {
    formats::Frame frame;
    frame.box = {length, length};
    for (std::size_t j = 0; j < n; ++j) {
      const Eigen::Vector2d r{unit(rng), unit(rng)};
      frame.position.push_back(r);
      frame.velocity.emplace_back(amplitude * std::sin(q * r.y()), 0.0);
    }
    sf.accumulate(frame);
    gridded.accumulate(frame);
  }
  const StructureFactorResult r = sf.result(10);
  const std::size_t bin = 4;
  ASSERT_NEAR(r.k_lower[bin], q, 1e-12);
  ASSERT_EQ(r.wave_vectors[bin], 4.0);
  const double a2 = amplitude * amplitude;
  const double nn = static_cast<double>(n);
  const double perp_expected = a2 * (nn + 1.0) / 8.0;
  const double perp_sigma = a2 * std::sqrt(2.0 * nn) / 8.0 / std::sqrt(static_cast<double>(frames));
  std::printf(
      "shear wave: S_perp = %.4f (expected N A^2/8 = %.4f +- %.4f), S_par = %.5f "
      "(expected A^2/4 = %.5f), method %s\n",
      r.s_perp[bin].mean, perp_expected, perp_sigma, r.s_par[bin].mean, a2 / 4.0,
      sf.method_used().c_str());
  EXPECT_NEAR(r.s_perp[bin].mean, perp_expected, 5.0 * perp_sigma);
  EXPECT_GT(r.s_par[bin].mean / (a2 / 4.0), 0.4);
  EXPECT_LT(r.s_par[bin].mean / (a2 / 4.0), 2.0);
  // The gridded method on the same frames (a grid of a few points per axis), where one
  // component is N / 2 times the other: the same within 1e-3.
  const StructureFactorResult g = gridded.result(10);
  EXPECT_EQ(gridded.method_used(), "gridded");
  EXPECT_NEAR(g.s_perp[bin].mean, r.s_perp[bin].mean, 1e-3 * r.s_perp[bin].mean);
  EXPECT_NEAR(g.s_par[bin].mean, r.s_par[bin].mean, 1e-3 * r.s_par[bin].mean);
}

// Gaussian correlations C_par + C_perp = 2 c e^{-r^2 / 2l^2} and C_par - C_perp =
// 2 c (r/l)^2 e^{-r^2 / 2l^2} at uniform pair density (g = 1, pairs per bin N n pi (r_u^2 -
// r_l^2) / 2). With int_0^inf r^{nu+1} e^{-r^2/2l^2} J_nu(k r) dr = k^nu l^{2 nu + 2}
// e^{-k^2 l^2 / 2}:
//   S_par  = T + 2 pi n c l^2 e^{-k^2 l^2 / 2} (1 - k^2 l^2),
//   S_perp = T + 2 pi n c l^2 e^{-k^2 l^2 / 2} (1 + k^2 l^2).
// Bins of 0.05 sigma out to 12 l: the tail beyond is below e^{-72}; the midpoint values per
// bin err by (dr / l)^2 / 24 ~ 3e-5 relative; tolerance 1e-4 of the pair term's scale.
TEST(StructureFactorHankel, GaussianCorrelationsTransformAnalytically) {
  const std::size_t n = 1000;
  const double density = 0.6;
  const double ell = 1.5;
  const double c = 0.2;
  const double temperature = 1.1;
  const double dr = 0.05;
  std::vector<double> lo, hi, pairs, par, perp;
  for (double r = 0.0; r < 12 * ell; r += dr) {
    const double mid = r + 0.5 * dr;
    const double g = c * std::exp(-mid * mid / (2 * ell * ell));
    const double d = c * (mid / ell) * (mid / ell) * std::exp(-mid * mid / (2 * ell * ell));
    lo.push_back(r);
    hi.push_back(r + dr);
    pairs.push_back(0.5 * static_cast<double>(n) * density * pi * ((r + dr) * (r + dr) - r * r));
    par.push_back(g + d);
    perp.push_back(g - d);
  }
  const std::vector<double> k{0.05, 0.3, 0.7, 1.0, 1.6, 2.5};
  const auto s = structure_from_correlation(lo, hi, pairs, par, perp, n, temperature, k);
  const double scale = 2 * pi * density * c * ell * ell;
  for (std::size_t q = 0; q < k.size(); ++q) {
    const double x = k[q] * ell;
    const double common = scale * std::exp(-0.5 * x * x);
    EXPECT_NEAR(s.s_par[q], temperature + common * (1 - x * x), 1e-4 * scale) << "k " << k[q];
    EXPECT_NEAR(s.s_perp[q], temperature + common * (1 + x * x), 1e-4 * scale) << "k " << k[q];
  }
  EXPECT_THROW(structure_from_correlation(lo, hi, pairs, par, {}, n, temperature, k),
               std::invalid_argument);
}

// data-schema/results/structure.tsv against structure_factor_table: every column and every
// computation attribute of the table is listed with its unit, and every listed dataset is a
// column; the attributes describing the input file are the driver's.
TEST(StructureFactorTable, MatchesTheDocumentedSchema) {
  std::ifstream in(std::string(GRAN_SOURCE_DIR) + "/data-schema/results/structure.tsv");
  ASSERT_TRUE(in.good());
  std::map<std::string, std::string> datasets;    // name -> unit
  std::map<std::string, std::string> attributes;  // name -> unit
  std::string line;
  const std::string table_path = "/{run}/structure";
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> f;
    for (std::size_t from = 0, tab = 0; tab != std::string::npos; from = tab + 1) {
      tab = line.find('\t', from);
      f.push_back(line.substr(from, tab == std::string::npos ? tab : tab - from));
    }
    ASSERT_EQ(f.size(), 7u) << line;
    if (f[0].rfind(table_path + "/", 0) == 0 && f[1] == "dataset") {
      datasets[f[0].substr(table_path.size() + 1)] = f[4];
    } else if (f[0].rfind(table_path + "@", 0) == 0) {
      attributes[f[0].substr(table_path.size() + 1)] = f[4];
    }
  }
  StructureFactorConfig params;
  params.dk = default_dk({20.0, 20.0});
  params.method = StructureFactorMethod::gridded;
  StructureFactor sf(params);
  for (unsigned f = 0; f < 4; ++f) sf.accumulate(random_frame(300, {20.0, 20.0}, 1.0, 40 + f));
  const formats::ResultTable table = structure_factor_table(sf, 2);
  std::set<std::string> columns;
  for (const auto& c : table.columns) {
    columns.insert(c.name);
    ASSERT_TRUE(datasets.count(c.name)) << c.name << " is not in structure.tsv";
    EXPECT_EQ(datasets.at(c.name), c.unit) << c.name;
    // Every bin but the first, [0, 2 pi / L), which holds no wave vector and is left out.
    EXPECT_EQ(c.values.size(), sf.bins() - 1) << c.name;
  }
  for (const auto& [name, unit] : datasets) EXPECT_TRUE(columns.count(name)) << name;
  const std::set<std::string> from_driver{
      "source_file", "particles",  "box_x",      "box_y",     "frames_used", "frame_selection",
      "first_frame", "last_frame", "first_time", "last_time", "seeds"};
  for (const auto& [name, value] : table.attributes) {
    EXPECT_TRUE(attributes.count(name)) << name << " is not in structure.tsv";
  }
  for (const auto& [name, unit] : attributes) {
    EXPECT_TRUE(from_driver.count(name) + table.attributes.count(name) == 1) << name;
  }
  EXPECT_EQ(std::get<std::string>(table.attributes.at("method")), "gridded");
  EXPECT_GT(std::get<std::int64_t>(table.attributes.at("grid_x")), 0);
}

void expect_invalid(const StructureFactorConfig& params, const std::string& needle) {
  try {
    StructureFactor sf(params);
    FAIL() << "expected std::invalid_argument mentioning " << needle;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(StructureFactorConfig, BadValuesNameTheParameter) {
  StructureFactorConfig p;
  p.dk = 0.1;
  StructureFactorConfig bad = p;
  bad.dk = 0.0;
  expect_invalid(bad, "--dk");
  bad = p;
  bad.dk = std::nan("");
  expect_invalid(bad, "--dk");
  bad = p;
  bad.k_max = -1.0;
  expect_invalid(bad, "--kmax");
  bad = p;
  bad.dk = 1e-9;
  expect_invalid(bad, "--dk: 1e-09 makes more than 1e6 bins");
  bad = p;
  bad.oversampling = 1.0;
  expect_invalid(bad, "oversampling must be in [1.5, 4], found 1");
  bad = p;
  bad.window_width = 3;
  expect_invalid(bad, "window width must be 4 .. 12 grid points, found 3");
  try {
    parse_structure_factor_method("fft");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "--method: expected one of auto, direct, gridded, found 'fft'");
  }
  EXPECT_EQ(parse_structure_factor_method("gridded"), StructureFactorMethod::gridded);
  EXPECT_EQ(to_string(StructureFactorMethod::automatic), "auto");
}

TEST(StructureFactorConfig, BadFramesAreRejected) {
  StructureFactorConfig p;
  p.dk = 0.5;
  StructureFactor sf(p);
  formats::Frame f = random_frame(10, {10.0, 10.0}, 1.0, 1);
  formats::Frame no_velocity = f;
  no_velocity.velocity.clear();
  EXPECT_THROW(
      {
        try {
          sf.accumulate(no_velocity);
        } catch (const std::invalid_argument& e) {
          EXPECT_STREQ(e.what(), "structure factor: the frame has no velocities");
          throw;
        }
      },
      std::invalid_argument);
  formats::Frame short_velocity = f;
  short_velocity.velocity.pop_back();
  EXPECT_THROW(sf.accumulate(short_velocity), std::invalid_argument);
  formats::Frame bad_box = f;
  bad_box.box = {0.0, 10.0};
  EXPECT_THROW(sf.accumulate(bad_box), std::invalid_argument);
  // A damaged foreign file's box: k_max L / 2 pi = 1e15 rows of wave vectors, refused by every
  // method before anything is allocated.
  formats::Frame vast_box = f;
  vast_box.box = {1e15, 1e15};
  for (const StructureFactorMethod method :
       {StructureFactorMethod::automatic, StructureFactorMethod::direct,
        StructureFactorMethod::gridded}) {
    StructureFactorConfig c = p;
    c.method = method;
    StructureFactor vast(c);
    try {
      vast.accumulate(vast_box);
      ADD_FAILURE() << "expected a box of 1e15 sigma to be refused";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("--kmax: 6.28319 needs 1e+15 rows"), std::string::npos)
          << e.what();
    }
  }
  StructureFactorConfig huge = p;
  huge.k_max = 5e5;  // 2 x 2 x 5e5 / 2 pi x 10 sigma = 3.2e6 points per axis: 3e14 bytes
  huge.method = StructureFactorMethod::gridded;
  StructureFactor too_fine(huge);
  try {
    too_fine.accumulate(f);
    FAIL() << "expected the grid size to be refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--kmax 500000: the gridded method's grid"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("this process may allocate"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(sf.frames(), 0u);
  EXPECT_THROW(static_cast<void>(sf.result(1)), std::invalid_argument);
  sf.accumulate(f);
  EXPECT_EQ(sf.frames(), 1u);
  sf.reset();
  EXPECT_EQ(sf.frames(), 0u);
}

}  // namespace
}  // namespace gran::analysis
