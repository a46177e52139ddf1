// The geometry of a scene: the box and, optionally, two plane walls normal to z at z = 0 and
// z = L_z (plane Couette: the bottom wall moves at -V_w e_x, the top wall at +V_w e_x; x and y
// periodic). All lengths in a, speeds in a F0/(eta0 a^2).
#pragma once
#include <cmath>

#include "core/box.hpp"
#include "core/spheres.hpp"

namespace sphlub {

struct Walls {
  bool enabled = false;
  double speed = 0.0;  // V_w: top wall at +V_w e_x, bottom wall at -V_w e_x

  // side 0 = bottom (z = 0), side 1 = top (z = L_z)
  Vec3 velocity(int side) const { return Vec3((side == 0 ? -speed : speed), 0.0, 0.0); }
};

struct Geometry {
  Box box;
  Walls walls;

  // Nominal shear rate 2 V_w / L_z of plane Couette flow (0 without walls).
  double nominal_shear_rate() const {
    return walls.enabled ? 2.0 * walls.speed / box.length.z() : 0.0;
  }
  // Gap between a sphere surface and wall `side` (negative if it penetrates).
  double wall_gap(const Vec3& x, double radius, int side) const {
    return side == 0 ? x.z() - radius : box.length.z() - x.z() - radius;
  }
};

// The geometry of sphere pair p if its surface gap is below `cut`: d = x_i - x_j (minimum
// image), r = |d|, gap = r - a_i - a_j. Pairs out of reach are rejected on r^2, before any sqrt
// (most pairs of a Verlet list), and so are coincident centres.
struct PairGap {
  Vec3 d;
  double r, gap;
};
inline bool pair_gap_below(const Box& box, const Spheres& s, IndexPair p, double cut,
                           PairGap& out) {
  out.d = box.min_image(s.x[p.i] - s.x[p.j]);
  const double reach = s.radius[p.i] + s.radius[p.j] + cut, r2 = out.d.squaredNorm();
  if (!(r2 < reach * reach) || r2 == 0.0) return false;
  out.r = std::sqrt(r2);
  out.gap = out.r - s.radius[p.i] - s.radius[p.j];
  return out.gap < cut;
}

}  // namespace sphlub
