// Orthorhombic simulation box [0, L_x) x [0, L_y) x [0, L_z), each direction periodic or bounded.
// Lengths in units of the sphere radius a.
#pragma once
#include <array>
#include <cmath>
#include <cstdint>

#include "core/types.hpp"

namespace sphlub {

struct Box {
  Vec3 length{1.0, 1.0, 1.0};
  std::array<bool, 3> periodic{true, true, true};

  double volume() const { return length.prod(); }

  // Minimum-image separation vector in the periodic directions.
  // Identical to d - L nearbyint(d / L) component-wise; the rounding (a library call without
  // SSE4.1) is skipped where |d| <= L/2, where it is zero (hot path of every pair loop).
  Vec3 min_image(Vec3 d) const {
    for (int k = 0; k < 3; ++k) {
      if (periodic[k] && std::abs(d[k]) > 0.5 * length[k])
        d[k] -= length[k] * std::nearbyint(d[k] / length[k]);
    }
    return d;
  }

  // Wraps like wrap(x) and adds the number of box lengths crossed to `image` (the periodic image
  // counter: the unwrapped position is x + image * L).
  Vec3 wrap(Vec3 x, std::array<std::int32_t, 3>& image) const {
    for (int k = 0; k < 3; ++k) {
      if (periodic[k]) {
        const double f = std::floor(x[k] / length[k]);
        x[k] -= length[k] * f;
        image[k] += static_cast<std::int32_t>(f);
        if (x[k] >= length[k]) {
          x[k] = 0.0;
          image[k] += 1;
        }
      }
    }
    return x;
  }

  // Wraps a position back into the primary cell in the periodic directions.
  Vec3 wrap(Vec3 x) const {
    for (int k = 0; k < 3; ++k) {
      if (periodic[k]) {
        x[k] -= length[k] * std::floor(x[k] / length[k]);
        if (x[k] >= length[k]) x[k] = 0.0;  // guard the round-off case x = L
      }
    }
    return x;
  }
};

}  // namespace sphlub
