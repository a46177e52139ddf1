#include "reference/brute_force_pairs.hpp"

#include <cstdint>

namespace sphlub {

std::vector<IndexPair> brute_force_pairs(const Box& box, const std::vector<Vec3>& x, double rc) {
  std::vector<IndexPair> pairs;
  const std::int32_t n = static_cast<std::int32_t>(x.size());
  // i ascending, then j ascending: the output is sorted by construction.
  for (std::int32_t i = 0; i < n; ++i) {
    for (std::int32_t j = i + 1; j < n; ++j) {
      const Vec3 d = box.min_image(x[j] - x[i]);
      if (d.squaredNorm() < rc * rc) pairs.push_back({i, j});
    }
  }
  return pairs;
}

}  // namespace sphlub
