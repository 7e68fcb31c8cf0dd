// fit_log2 and FitRange on synthetic G(L).

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "gran/analysis/fit_range.hpp"
#include "gran/analysis/log_fit.hpp"

namespace gran::analysis {
namespace {

const std::vector<double> paper_boxes{52.6, 105.2, 210.4, 420.8};

TEST(LogFit, ExactLineIsRecovered) {
  std::vector<double> g;
  for (double box : paper_boxes) g.push_back(1.3 - 0.04 * std::log2(box / 52.6));
  const std::vector<double> error{0.01, 0.02, 0.01, 0.03};
  const LogFit fit = fit_log2(paper_boxes, g, error, 52.6);
  EXPECT_NEAR(fit.a, 1.3, 1e-12);
  EXPECT_NEAR(fit.b, -0.04, 1e-12);
  EXPECT_NEAR(fit.chi_squared, 0.0, 1e-20);
  EXPECT_EQ(fit.points, 4u);
  EXPECT_EQ(fit.degrees_of_freedom, 2u);
  EXPECT_NEAR(fit(105.2), 1.26, 1e-12);
  EXPECT_NEAR(fit(52.6 * 8.0), 1.3 - 0.12, 1e-12);
}

TEST(LogFit, TwoPointErrorsByHand) {
  // x = 0, 1 with equal errors s: a = y0, b = y1 - y0, var a = s^2, var b = 2 s^2,
  // cov = -s^2. No degrees of freedom: chi^2 per dof is undefined.
  const std::vector<double> box{10.0, 20.0};
  const std::vector<double> g{1.0, 1.5};
  const std::vector<double> error{0.1, 0.1};
  const LogFit fit = fit_log2(box, g, error, 10.0);
  EXPECT_NEAR(fit.a, 1.0, 1e-12);
  EXPECT_NEAR(fit.b, 0.5, 1e-12);
  EXPECT_NEAR(fit.a_error, 0.1, 1e-12);
  EXPECT_NEAR(fit.b_error, 0.1 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(fit.covariance_ab, -0.01, 1e-12);
  EXPECT_EQ(fit.degrees_of_freedom, 0u);
  EXPECT_TRUE(std::isnan(fit.chi_squared_per_dof));
}

TEST(LogFit, L0ShiftsOnlyTheIntercept) {
  // Same data, L0 = 2 L0': a' = a + b, b' = b.
  const std::vector<double> box{10.0, 20.0, 40.0};
  const std::vector<double> g{1.0, 1.1, 1.3};
  const std::vector<double> error{0.1, 0.05, 0.1};
  const LogFit fit = fit_log2(box, g, error, 10.0);
  const LogFit shifted = fit_log2(box, g, error, 20.0);
  EXPECT_NEAR(shifted.a, fit.a + fit.b, 1e-12);
  EXPECT_NEAR(shifted.b, fit.b, 1e-12);
  EXPECT_NEAR(shifted.chi_squared, fit.chi_squared, 1e-12);
}

TEST(LogFit, NoisyDataRecoveredWithinErrors) {
  // 400 replicas of 8 boxes (L = 50 * 2^(k/2)) with Gaussian noise of known, unequal widths
  // around G = 1.3 - 0.04 log2(L/50). If the fit and its errors are right: a lies within one
  // error bar of the truth in 68.3 % of the replicas (binomial sd 2.3 %; accept 0.60-0.77),
  // b likewise, and the mean chi^2/dof is 1 (sd of the mean sqrt(2/6/400) = 0.029; accept
  // 0.88-1.12). Every replica must also be within 5 error bars.
  std::mt19937_64 rng(424242);
  std::vector<double> box;
  std::vector<double> error;
  for (int k = 0; k < 8; ++k) {
    box.push_back(50.0 * std::pow(2.0, k / 2.0));
    error.push_back(0.005 * (1.0 + k % 3));
  }
  constexpr int replicas = 400;
  int a_inside = 0;
  int b_inside = 0;
  double chi2_sum = 0.0;
  for (int r = 0; r < replicas; ++r) {
    std::vector<double> g;
    for (std::size_t i = 0; i < box.size(); ++i) {
      std::normal_distribution<double> noise(0.0, error[i]);
      g.push_back(1.3 - 0.04 * std::log2(box[i] / 50.0) + noise(rng));
    }
    const LogFit fit = fit_log2(box, g, error, 50.0);
    ASSERT_LT(std::abs(fit.a - 1.3), 5.0 * fit.a_error);
    ASSERT_LT(std::abs(fit.b + 0.04), 5.0 * fit.b_error);
    a_inside += std::abs(fit.a - 1.3) < fit.a_error;
    b_inside += std::abs(fit.b + 0.04) < fit.b_error;
    chi2_sum += fit.chi_squared_per_dof;
  }
  EXPECT_GT(a_inside, 0.60 * replicas);
  EXPECT_LT(a_inside, 0.77 * replicas);
  EXPECT_GT(b_inside, 0.60 * replicas);
  EXPECT_LT(b_inside, 0.77 * replicas);
  EXPECT_NEAR(chi2_sum / replicas, 1.0, 0.12);
}

void expect_fit_error(const std::vector<double>& box, const std::vector<double>& g,
                      const std::vector<double>& error, const std::string& needle) {
  try {
    (void)fit_log2(box, g, error, 50.0);
    FAIL() << "expected std::invalid_argument containing '" << needle << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--fit"), std::string::npos) << e.what();
  }
}

TEST(LogFit, DegenerateInputIsRefused) {
  expect_fit_error({52.6}, {1.3}, {0.01}, "at least two runs");
  expect_fit_error({}, {}, {}, "at least two runs");
  expect_fit_error({52.6, 52.6, 52.6}, {1.3, 1.31, 1.29}, {0.01, 0.01, 0.01}, "same L");
  expect_fit_error({52.6, 105.2}, {1.3, 1.2}, {0.01, 0.0}, "error bar");
  expect_fit_error({52.6, 105.2}, {1.3, 1.2}, {0.01, std::nan("")}, "error bar");
  expect_fit_error({52.6, -1.0}, {1.3, 1.2}, {0.01, 0.01}, "positive");
  const std::vector<double> ones(4, 1.0);
  EXPECT_THROW((void)fit_log2(paper_boxes, ones, ones, 0.0), std::invalid_argument);
}

TEST(FitRange, SelectsRunsSortedByBox) {
  const std::vector<double> box{210.4, 52.6, 420.8, 105.2};
  using V = std::vector<std::size_t>;
  EXPECT_EQ(FitRange::parse("all").select(box), (V{1, 3, 0, 2}));
  EXPECT_EQ(FitRange::parse("largest=3").select(box), (V{3, 0, 2}));
  EXPECT_EQ(FitRange::parse("smallest=2").select(box), (V{1, 3}));
  EXPECT_EQ(FitRange::parse("100:").select(box), (V{3, 0, 2}));
  EXPECT_EQ(FitRange::parse(":210.4").select(box), (V{1, 3, 0}));
  EXPECT_EQ(FitRange::parse("60:300").select(box), (V{3, 0}));
  EXPECT_EQ(FitRange::parse(":").select(box), (V{1, 3, 0, 2}));
  EXPECT_TRUE(FitRange::parse("500:600").select(box).empty());
  EXPECT_EQ(FitRange::parse("largest=3").to_string(), "largest=3");
  EXPECT_THROW((void)FitRange::parse("largest=5").select(box), std::invalid_argument);
}

TEST(FitRange, MalformedSpecificationsNameTheOption) {
  for (const char* text : {"", "some", "3:1", "1:2:3", "a:b", "largest=", "largest=0",
                           "smallest=-1", "largest=2x", "100"}) {
    try {
      (void)FitRange::parse(text);
      FAIL() << "accepted '" << text << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("--fit-range"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace gran::analysis
