// Line fit and block average (src/observables/statistics).
#include "observables/statistics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

namespace sphlub {
namespace {

TEST(Statistics, MeanOfValuesAndEmpty) {
  EXPECT_DOUBLE_EQ(mean({1.0, 2.0, 6.0}), 3.0);
  EXPECT_TRUE(std::isnan(mean({})));
}

TEST(Statistics, StderrOfMeanHandComputed) {
  // values 1, 2, 6: mean 3, squared deviations 4 + 1 + 9 = 14, sd^2 = 14 / 2, se = sqrt(7 / 3)
  EXPECT_DOUBLE_EQ(stderr_of_mean({1.0, 2.0, 6.0}), std::sqrt(7.0 / 3.0));
  // far from the origin the two-pass sum keeps its digits
  EXPECT_NEAR(stderr_of_mean({1e9 + 1.0, 1e9 + 2.0, 1e9 + 6.0}), std::sqrt(7.0 / 3.0), 1e-6);
  EXPECT_TRUE(std::isnan(stderr_of_mean({4.0})));
  EXPECT_TRUE(std::isnan(stderr_of_mean({})));
}

TEST(Statistics, FitLineRecoversExactLine) {
  const std::vector<double> x{-3.5, 0.0, 0.25, 1.0, 7.0, 12.5, 1e3};
  std::vector<double> y;
  for (double xi : x) y.push_back(3.0 * xi - 2.0);
  const LineFit fit = fit_line(x, y);
  EXPECT_EQ(fit.n, x.size());
  EXPECT_NEAR(fit.slope, 3.0, 1e-13);
  EXPECT_NEAR(fit.intercept, -2.0, 1e-11);
  EXPECT_LT(fit.slope_stderr, 1e-13);
}

TEST(Statistics, FitLineFarFromOrigin) {
  // Centred sums keep the slope accurate with a large common offset in x.
  const std::vector<double> x{1e8 + 0.0, 1e8 + 1.0, 1e8 + 2.0, 1e8 + 3.0};
  const std::vector<double> y{5.0, 7.0, 9.0, 11.0};
  EXPECT_NEAR(fit_line(x, y).slope, 2.0, 1e-9);
}

TEST(Statistics, FitLineStderrHandComputed) {
  // x = 0..3, y = 1, 3, 2, 5: x_bar = 1.5, y_bar = 2.75, S_xx = 5, S_xy = 5.5, so slope = 1.1 and
  // intercept = 1.1; residuals -0.1, 0.8, -1.3, 0.6 give SSR = 2.7 and
  // stderr = sqrt(2.7 / (2 * 5)) = sqrt(0.27).
  const LineFit fit = fit_line({0.0, 1.0, 2.0, 3.0}, {1.0, 3.0, 2.0, 5.0});
  EXPECT_NEAR(fit.slope, 1.1, 1e-14);
  EXPECT_NEAR(fit.intercept, 1.1, 1e-14);
  EXPECT_NEAR(fit.slope_stderr, std::sqrt(0.27), 1e-14);
  EXPECT_EQ(fit.n, 4u);
}

TEST(Statistics, FitLineDegenerateInputs) {
  EXPECT_TRUE(std::isnan(fit_line({}, {}).slope));
  EXPECT_TRUE(std::isnan(fit_line({1.0}, {2.0}).slope));
  EXPECT_TRUE(std::isnan(fit_line({1.0, 1.0, 1.0}, {2.0, 3.0, 4.0}).slope));  // all x equal
  const LineFit two = fit_line({0.0, 2.0}, {1.0, 5.0});
  EXPECT_DOUBLE_EQ(two.slope, 2.0);
  EXPECT_DOUBLE_EQ(two.intercept, 1.0);
  EXPECT_TRUE(std::isnan(two.slope_stderr));
  EXPECT_THROW(fit_line({1.0, 2.0}, {1.0}), std::invalid_argument);
}

TEST(Statistics, BlockAverageEdgeCases) {
  const BlockAverage empty = block_average({});
  EXPECT_TRUE(std::isnan(empty.mean));
  EXPECT_EQ(empty.blocks, 0u);
  EXPECT_EQ(empty.samples, 0u);

  const BlockAverage few = block_average({1.0, 2.0, 3.0}, 10);  // fewer samples than blocks
  EXPECT_EQ(few.blocks, 3u);
  EXPECT_EQ(few.samples, 3u);
  EXPECT_DOUBLE_EQ(few.mean, 2.0);
  EXPECT_NEAR(few.stderr_mean, 1.0 / std::sqrt(3.0), 1e-15);

  EXPECT_TRUE(std::isnan(block_average({4.0, 5.0}, 1).stderr_mean));
  EXPECT_THROW(block_average({1.0}, 0), std::invalid_argument);

  // Uneven split: 7 samples in 3 blocks of sizes 2, 2, 3; mean of the block means.
  const BlockAverage uneven = block_average({1.0, 1.0, 2.0, 2.0, 3.0, 3.0, 3.0}, 3);
  EXPECT_EQ(uneven.blocks, 3u);
  EXPECT_DOUBLE_EQ(uneven.mean, 2.0);
  EXPECT_NEAR(uneven.stderr_mean, 1.0 / std::sqrt(3.0), 1e-15);
}

// For iid samples the block means are iid with variance sigma^2 / (N / B), so
// (B - 1) stderr^2 / (sigma^2 / N) is chi^2 with B - 1 degrees of freedom. Averaging stderr^2 over
// M independent series gives an estimate of sigma^2 / N with relative standard deviation sqrt(2 /
// (M (B - 1))) = 0.024 for M = 400, B = 10; the test allows 5 of those.
TEST(Statistics, BlockAverageOfIidNoise) {
  constexpr std::size_t kSeries = 400, kSamples = 1000, kBlocks = 10;
  constexpr double kSigma = 2.5;
  std::mt19937_64 rng(20240611);
  std::normal_distribution<double> noise(1.0, kSigma);
  double sum_var = 0.0, sum_mean = 0.0;
  for (std::size_t m = 0; m < kSeries; ++m) {
    std::vector<double> x(kSamples);
    for (double& v : x) v = noise(rng);
    const BlockAverage b = block_average(x, kBlocks);
    EXPECT_EQ(b.blocks, kBlocks);
    EXPECT_NEAR(b.mean, mean(x), 1e-12);  // equal blocks: mean of block means = sample mean
    sum_var += b.stderr_mean * b.stderr_mean;
    sum_mean += b.mean;
  }
  const double expected_var = kSigma * kSigma / kSamples;
  const double rel_sd = std::sqrt(2.0 / (kSeries * (kBlocks - 1.0)));
  EXPECT_NEAR(sum_var / kSeries / expected_var, 1.0, 5.0 * rel_sd);
  // The grand mean has standard error sigma / sqrt(M N) = 0.004.
  EXPECT_NEAR(sum_mean / kSeries, 1.0, 5.0 * kSigma / std::sqrt(double(kSeries * kSamples)));
}

// AR(1) x_{t+1} = phi x_t + sqrt(1 - phi^2) e_t has unit variance and integrated autocorrelation
// time tau = (1 + phi)/(1 - phi) = 19 for phi = 0.9, so the true standard error of the mean is
// sqrt(tau) = 4.36 times the naive sigma/sqrt(N). With blocks of 4000 >> tau samples the block
// estimate must find that factor; its relative scatter is 1/sqrt(2 (B - 1)) = 0.10 for B = 50, the
// test allows 4 of those.
TEST(Statistics, BlockAverageOfCorrelatedSeriesExceedsNaive) {
  constexpr std::size_t kSamples = 200000, kBlocks = 50;
  constexpr double kPhi = 0.9;
  std::mt19937_64 rng(77);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<double> x(kSamples);
  double state = noise(rng);  // stationary start
  for (double& v : x) {
    v = state;
    state = kPhi * state + std::sqrt(1.0 - kPhi * kPhi) * noise(rng);
  }
  const double m = mean(x);
  double ss = 0.0;
  for (double v : x) ss += (v - m) * (v - m);
  const double naive = std::sqrt(ss / (kSamples - 1.0) / kSamples);
  const BlockAverage b = block_average(x, kBlocks);
  EXPECT_GT(b.stderr_mean, 2.0 * naive);
  const double tau = (1.0 + kPhi) / (1.0 - kPhi);
  EXPECT_NEAR(b.stderr_mean / naive / std::sqrt(tau), 1.0, 4.0 / std::sqrt(2.0 * (kBlocks - 1.0)));
}

}  // namespace
}  // namespace sphlub
