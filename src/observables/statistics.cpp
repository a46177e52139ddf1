#include "observables/statistics.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace sphlub {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

double mean(const std::vector<double>& values) {
  if (values.empty()) return kNaN;
  double sum = 0.0;
  for (double v : values) sum += v;
  return sum / static_cast<double>(values.size());
}

double stderr_of_mean(const std::vector<double>& values) {
  const std::size_t n = values.size();
  if (n < 2) return kNaN;
  const double m = mean(values);
  double ss = 0.0;
  for (double v : values) ss += (v - m) * (v - m);
  return std::sqrt(ss / static_cast<double>(n - 1) / static_cast<double>(n));
}

LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size()) {
    throw std::invalid_argument("fit_line: x and y differ in length (" + std::to_string(x.size()) +
                                " vs " + std::to_string(y.size()) + ")");
  }
  const std::size_t n = x.size();
  LineFit fit{kNaN, kNaN, kNaN, n};
  if (n < 2) return fit;

  // Centred sums: no cancellation when the data sit far from the origin.
  const double x_bar = mean(x);
  const double y_bar = mean(y);
  double s_xx = 0.0, s_xy = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    s_xx += (x[i] - x_bar) * (x[i] - x_bar);
    s_xy += (x[i] - x_bar) * (y[i] - y_bar);
  }
  if (!(s_xx > 0.0)) return fit;
  fit.slope = s_xy / s_xx;
  fit.intercept = y_bar - fit.slope * x_bar;
  if (n > 2) {
    double ssr = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double r = y[i] - (fit.intercept + fit.slope * x[i]);
      ssr += r * r;
    }
    fit.slope_stderr = std::sqrt(ssr / (static_cast<double>(n - 2) * s_xx));
  }
  return fit;
}

BlockAverage block_average(const std::vector<double>& samples, std::size_t n_blocks) {
  if (n_blocks == 0) throw std::invalid_argument("block_average: n_blocks must be >= 1");
  const std::size_t n = samples.size();
  BlockAverage result{kNaN, kNaN, 0, n};
  if (n == 0) return result;
  const std::size_t blocks = n_blocks < n ? n_blocks : n;
  result.blocks = blocks;

  std::vector<double> block_means(blocks);
  for (std::size_t b = 0; b < blocks; ++b) {
    const std::size_t begin = b * n / blocks;
    const std::size_t end = (b + 1) * n / blocks;
    double sum = 0.0;
    for (std::size_t i = begin; i < end; ++i) sum += samples[i];
    block_means[b] = sum / static_cast<double>(end - begin);
  }
  result.mean = mean(block_means);
  if (blocks > 1) {
    double ss = 0.0;
    for (double m : block_means) ss += (m - result.mean) * (m - result.mean);
    const double variance = ss / static_cast<double>(blocks - 1);
    result.stderr_mean = std::sqrt(variance / static_cast<double>(blocks));
  }
  return result;
}

}  // namespace sphlub
