#pragma once
// Shared helpers of the gran::sim tests: temporary directories, block averages, KS tests.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <random>
#include <string>
#include <vector>

namespace gran::sim::test {

/// A fresh directory under the system temp dir, removed at the end of the test.
class TempDir {
 public:
  /// `name` defaults to the running test's suite and name (give one in SetUpTestSuite).
  explicit TempDir(std::string name = {}) {
    if (name.empty()) {
      const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
      name = std::string(info->test_suite_name()) + "_" + info->name();
    }
    path_ = std::filesystem::temp_directory_path() /
            ("gran_sim_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] std::filesystem::path operator/(const std::string& name) const {
    return path_ / name;
  }

 private:
  std::filesystem::path path_;
};

struct MeanError {
  double mean = 0.0;
  double error = 0.0;  ///< standard error from the spread of block means
};

/// Block average of a per-frame series: `blocks` contiguous blocks treated as independent.
inline MeanError block_average(const std::vector<double>& values, std::size_t blocks) {
  const std::size_t per = values.size() / blocks;
  std::vector<double> means(blocks, 0.0);
  for (std::size_t b = 0; b < blocks; ++b) {
    for (std::size_t k = 0; k < per; ++k) means[b] += values[b * per + k];
    means[b] /= static_cast<double>(per);
  }
  MeanError out;
  for (const double m : means) out.mean += m;
  out.mean /= static_cast<double>(blocks);
  double var = 0.0;
  for (const double m : means) var += (m - out.mean) * (m - out.mean);
  var /= static_cast<double>(blocks - 1);
  out.error = std::sqrt(var / static_cast<double>(blocks));
  return out;
}

/// Kolmogorov-Smirnov statistic sqrt(n) D of `samples` against the CDF `cdf`.
inline double ks_statistic(std::vector<double> samples, const std::function<double(double)>& cdf) {
  std::sort(samples.begin(), samples.end());
  const auto n = static_cast<double>(samples.size());
  double d = 0.0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const double f = cdf(samples[i]);
    d = std::max({d, f - static_cast<double>(i) / n, static_cast<double>(i + 1) / n - f});
  }
  return std::sqrt(n) * d;
}

/// sqrt(n) D above this rejects at the 0.1 % level (asymptotic Kolmogorov distribution).
inline constexpr double ks_critical_0_1_percent = 1.949;

}  // namespace gran::sim::test
