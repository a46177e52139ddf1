// The geometry of a scene: the box and, optionally, two plane walls normal to z at z = 0 and
// z = L_z (plane Couette: the bottom wall moves at -V_w e_x, the top wall at +V_w e_x; x and y
// periodic). All lengths in a, speeds in a F0/(eta0 a^2).
#pragma once
#include "core/box.hpp"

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

}  // namespace sphlub
