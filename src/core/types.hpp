// Basic value types shared by every layer.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

namespace sphlub {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// A pair of sphere indices with i < j (half list).
struct IndexPair {
  std::int32_t i;
  std::int32_t j;
  friend bool operator==(const IndexPair&, const IndexPair&) = default;
  friend auto operator<=>(const IndexPair&, const IndexPair&) = default;
};

}  // namespace sphlub
