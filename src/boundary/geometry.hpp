// The geometry of a scene: the box and, optionally, two plane walls normal to z at z = 0 and
// z = L_z (plane Couette: the bottom wall moves at -V_w e_x, the top wall at +V_w e_x; x and y
// periodic). All lengths in a, speeds in a F0/(eta0 a^2).
#pragma once
#include <cmath>
#include <vector>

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
  // The separation x_i - x_j of two points as the boundaries define it: the minimum image along
  // the periodic directions. Every pair separation of the spheres' physics and measurements goes
  // through here (and relative_velocity below), so that Lees-Edwards periodic shear (an image
  // across z shifted along x by the accumulated strain and moving at gdot L_z) is a change in
  // this struct and its tests (ARCHITECTURE.md "Lees-Edwards").
  Vec3 separation(const Vec3& xi, const Vec3& xj) const { return box.min_image(xi - xj); }
  // The relative velocity v_i - v_j of spheres i and j, seen across the image separation()
  // picks: with walls and plain periodic images the velocities' difference (Lees-Edwards adds
  // the image's shear velocity here).
  Vec3 relative_velocity(const std::vector<Vec3>& v, int i, int j) const { return v[i] - v[j]; }
  Vec3 relative_velocity(const Spheres& s, int i, int j) const {
    return relative_velocity(s.v, i, j);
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
inline bool pair_gap_below(const Geometry& geo, const Spheres& s, IndexPair p, double cut,
                           PairGap& out) {
  out.d = geo.separation(s.x[p.i], s.x[p.j]);
  const double reach = s.radius[p.i] + s.radius[p.j] + cut, r2 = out.d.squaredNorm();
  if (!(r2 < reach * reach) || r2 == 0.0) return false;
  out.r = std::sqrt(r2);
  out.gap = out.r - s.radius[p.i] - s.radius[p.j];
  return out.gap < cut;
}

}  // namespace sphlub
