#include "effects/repulsion.hpp"

#include <limits>

namespace sphlub {

void Repulsion::compute(const Geometry& geo, const Spheres& s, const std::vector<IndexPair>& pairs,
                        ForceComponent& out) const {
  const double s_cut = gap_cutoff();
  for (const IndexPair& p : pairs) {
    const Vec3 d = geo.separation(s.x[p.i], s.x[p.j]);
    const double r = d.norm();
    const double gap = r - s.radius[p.i] - s.radius[p.j];
    if (!(gap < s_cut) || r == 0.0) continue;
    const Vec3 f = (force(gap) / r) * d;  // pushes i away from j
    out.force[p.i] += f;
    out.force[p.j] -= f;
    out.virial += d * f.transpose();
    ++out.pair_count;
  }
  if (!(geo.walls.enabled && p_.walls)) return;
  const double lz = geo.box.length.z();
  for (std::size_t i = 0; i < s.size(); ++i) {
    for (int side = 0; side < 2; ++side) {
      const double gap = geo.wall_gap(s.x[i], s.radius[i], side);
      if (!(gap < s_cut)) continue;
      const Vec3 f(0.0, 0.0, side == 0 ? force(gap) : -force(gap));
      out.force[i] += f;
      out.wall_force[side] -= f;
      const double dz = side == 0 ? s.x[i].z() : s.x[i].z() - lz;
      out.virial += Vec3(0.0, 0.0, dz) * f.transpose();
      ++out.wall_count;
    }
  }
}

double Repulsion::total_energy(const Geometry& geo, const Spheres& s,
                               const std::vector<IndexPair>& pairs) const {
  const double s_cut = gap_cutoff();
  double u = 0.0;
  for (const IndexPair& p : pairs) {
    const double gap = geo.separation(s.x[p.i], s.x[p.j]).norm() - s.radius[p.i] - s.radius[p.j];
    if (gap < s_cut) u += energy(gap);
  }
  if (geo.walls.enabled && p_.walls) {
    for (std::size_t i = 0; i < s.size(); ++i) {
      for (int side = 0; side < 2; ++side) {
        const double gap = geo.wall_gap(s.x[i], s.radius[i], side);
        if (gap < s_cut) u += energy(gap);
      }
    }
  }
  return u;
}

double Repulsion::min_gap(const Geometry& geo, const Spheres& s,
                          const std::vector<IndexPair>& pairs) const {
  double g = std::numeric_limits<double>::infinity();
  for (const IndexPair& p : pairs) {
    const double gap = geo.separation(s.x[p.i], s.x[p.j]).norm() - s.radius[p.i] - s.radius[p.j];
    g = std::min(g, gap);
  }
  if (geo.walls.enabled && p_.walls) {
    for (std::size_t i = 0; i < s.size(); ++i) {
      g = std::min(g, geo.wall_gap(s.x[i], s.radius[i], 0));
      g = std::min(g, geo.wall_gap(s.x[i], s.radius[i], 1));
    }
  }
  return g;
}

}  // namespace sphlub
