#include "observables/rheometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/constants.hpp"
#include "observables/statistics.hpp"

namespace sphlub {

double wall_shear_stress(const Geometry& geo, const ForceComponent& c) {
  const double area = geo.box.length.x() * geo.box.length.y();
  return (c.wall_force[0].x() - c.wall_force[1].x()) / (2.0 * area);
}

LineFit bulk_velocity_fit(const Geometry& geo, const Spheres& s, double bulk_margin) {
  const double lz = geo.box.length.z();
  std::vector<double> z, vx;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double zi = s.x[i].z();
    if (zi > bulk_margin * lz && zi < (1.0 - bulk_margin) * lz) {
      z.push_back(zi);
      vx.push_back(s.v[i].x());
    }
  }
  if (z.size() < 3) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return LineFit{nan, nan, nan, z.size()};
  }
  return fit_line(z, vx);
}

double bulk_shear_rate(const Geometry& geo, const Spheres& s, double bulk_margin) {
  return bulk_velocity_fit(geo, s, bulk_margin).slope;
}

std::size_t collect_gap_samples(const Geometry& geo, const Spheres& s,
                                const std::vector<IndexPair>& pairs, const Lubrication& lub,
                                std::size_t stride, std::size_t offset, std::size_t max_total,
                                std::vector<GapSample>& out) {
  const double h_cut = lub.params().h_cut;
  std::size_t in_range = 0;
  for (const IndexPair& p : pairs) {
    const Vec3 d = geo.separation(s.x[p.i], s.x[p.j]);
    const double r = d.norm();
    const double ai = s.radius[p.i], aj = s.radius[p.j];
    const double h = r - ai - aj;
    if (!(h < h_cut)) continue;
    if ((in_range++ + offset) % stride != 0 || out.size() >= max_total) continue;
    const Vec3 n = d / r;
    const Vec3 v = geo.relative_velocity(s, p.i, p.j);
    out.push_back({h, std::abs(n.dot(v)), lub.gap_shear_rate(h, ai * aj / (ai + aj), n, v)});
  }
  return in_range;
}

double bulk_volume_fraction(const Geometry& geo, const Spheres& s, double bulk_margin) {
  const double lz = geo.box.length.z();
  const double area = geo.box.length.x() * geo.box.length.y();
  const double z0 = bulk_margin * lz, z1 = (1.0 - bulk_margin) * lz;
  double vol = 0.0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    const double a = s.radius[k], zc = s.x[k].z();
    const double u0 = std::max(z0 - zc, -a), u1 = std::min(z1 - zc, a);
    if (u1 > u0) vol += kPi * (a * a * (u1 - u0) - (u1 * u1 * u1 - u0 * u0 * u0) / 3.0);
  }
  return vol / (area * (z1 - z0));
}

double min_surface_gap(const Geometry& geo, const Spheres& s, const std::vector<IndexPair>& pairs) {
  double g = std::numeric_limits<double>::infinity();
  for (const IndexPair& p : pairs) {
    g = std::min(g, geo.separation(s.x[p.i], s.x[p.j]).norm() - s.radius[p.i] - s.radius[p.j]);
  }
  if (geo.walls.enabled) {
    for (std::size_t i = 0; i < s.size(); ++i) {
      g = std::min({g, geo.wall_gap(s.x[i], s.radius[i], 0), geo.wall_gap(s.x[i], s.radius[i], 1)});
    }
  }
  return g;
}

}  // namespace sphlub
