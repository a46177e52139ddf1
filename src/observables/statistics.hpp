// Small statistics helpers for analysing time series and fitting results: the sample mean, an
// ordinary least-squares straight line with the standard error of its slope, and the block average
// (Flyvbjerg & Petersen 1989, J. Chem. Phys. 91, 461) whose error bar accounts for correlations
// between successive samples of a time series.
#pragma once
#include <cstddef>
#include <vector>

namespace sphlub {

// Arithmetic mean; NaN for an empty vector.
double mean(const std::vector<double>& values);

// Standard error of the mean of independent values: the sample standard deviation (n - 1
// normalised, centred two-pass sum) over sqrt(n); NaN for fewer than two values.
double stderr_of_mean(const std::vector<double>& values);

struct LineFit {
  double slope;
  double intercept;
  double slope_stderr;  // standard error of the slope
  std::size_t n;        // number of points fitted
};

// Ordinary least squares y = slope x + intercept (centred two-pass sums):
//   slope = S_xy / S_xx, intercept = mean(y) - slope mean(x),
//   slope_stderr = sqrt( sum_i r_i^2 / ((n - 2) S_xx) ), r_i the residuals.
// n < 2, or all x equal: slope, intercept and slope_stderr are NaN. n == 2: the line is exact and
// slope_stderr is NaN (no residual degree of freedom). Throws std::invalid_argument if x and y
// differ in length.
LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y);

struct BlockAverage {
  double mean;          // mean of the block means
  double stderr_mean;   // standard deviation of the block means (n - 1 normalised) / sqrt(blocks)
  std::size_t blocks;   // number of blocks used
  std::size_t samples;  // number of samples (all are used)
};

// Splits the series into n_blocks contiguous blocks (block b holds samples
// [floor(b N / B), floor((b + 1) N / B)), so sizes differ by at most one and every sample is used)
// and treats the block means as independent. Valid when a block is much longer than the
// integrated autocorrelation time of the series.
// Fewer samples than blocks: blocks = samples. 0 samples: mean and stderr_mean NaN, blocks = 0.
// One block: stderr_mean NaN. Throws std::invalid_argument if n_blocks == 0.
BlockAverage block_average(const std::vector<double>& samples, std::size_t n_blocks = 10);

}  // namespace sphlub
