#include "setup/fluid_lattice.hpp"

#include <Eigen/Geometry>
#include <cmath>

#include "boundary/sphere_lattice.hpp"
#include "kernels/kernels.hpp"
#include "observables/analytic_flows.hpp"

namespace sphlub {

FluidLattice build_fluid_lattice(const FluidLatticeSpec& sp) {
  FluidLattice lat;
  const Vec3& L = sp.length;
  const double dx = sp.dx;
  lat.z_offset = sp.wall_layers * dx;
  const long nx = std::lround(L.x() / dx), ny = std::lround(L.y() / dx),
             nz = std::lround(L.z() / dx);
  lat.nz = nz;
  lat.box.length = Vec3(L.x(), L.y(), L.z() + 2.0 * lat.z_offset);
  lat.box.periodic = {true, true, !sp.walls};
  FluidState& s = lat.state;
  const TaylorGreen tg{L.x(), sp.initial_speed, sp.nu};
  for (long i = 0; i < nx; ++i)
    for (long j = 0; j < ny; ++j)
      for (long l = -sp.wall_layers; l < nz + sp.wall_layers; ++l) {
        const Vec3 x((i + 0.5) * dx, (j + 0.5) * dx, (l + 0.5) * dx);
        const int side = l < 0 ? 0 : (l >= nz ? 1 : -1);
        Vec3 v = Vec3::Zero();
        if (side >= 0) v.x() = side == 0 ? -sp.wall_speed : sp.wall_speed;
        if (sp.initial == "affine" && side < 0) v.x() = sp.gdot * (x.z() - 0.5 * L.z());
        if (sp.initial == "uniform" && side < 0) v.x() = sp.initial_speed;
        if (sp.initial == "taylor_green") {
          const double k = tg.k();
          v = sp.initial_speed * Vec3(std::sin(k * x.x()) * std::cos(k * x.y()),
                                      -std::cos(k * x.x()) * std::sin(k * x.y()), 0.0);
        }
        s.x.push_back(Vec3(x.x(), x.y(), x.z() + lat.z_offset));
        s.v.push_back(v);
        if (sp.walls) s.wall.push_back(side);
      }
  return lat;
}

double lattice_number_density(const FluidLattice& lat, long wall_layers, const std::string& kernel,
                              double h) {
  const Vec3& xp = lat.state.x[static_cast<std::size_t>(wall_layers + lat.nz / 2)];  // column 0
  auto density_at = [&](const auto& k) {
    double nd = 0.0;
    for (const Vec3& xj : lat.state.x) {
      const double r = lat.box.min_image(xp - xj).norm();
      if (r < k.support()) nd += k.w(r);
    }
    return nd;
  };
  return kernel == "quintic" ? density_at(QuinticSpline(h)) : density_at(WendlandC2(h));
}

BoundaryParticles carve_fluid_lattice(FluidLattice& lat, const Spheres& spheres, double shell,
                                      double fluid_gap) {
  FluidState& s = lat.state;
  Spheres shifted = spheres;
  for (Vec3& x : shifted.x) x.z() += lat.z_offset;
  const SphereCarving c = carve_spheres(lat.box, s.x, shifted, shell, fluid_gap);
  BoundaryParticles out;
  FluidState t;
  for (std::size_t p = 0; p < s.x.size(); ++p) {
    const int o = c.owner[p];
    if (o == SphereCarving::kRemoved) continue;
    if (o >= 0) {
      out.index.push_back(t.x.size());
      // the body frame: the lab offset rotated back by the sphere's orientation at start
      const std::array<double, 4>& q = spheres.orientation[o];
      const Eigen::Quaterniond qe(q[0], q[1], q[2], q[3]);
      out.offset.push_back(qe.conjugate() * c.offset[p]);
    }
    t.x.push_back(s.x[p]);
    t.v.push_back(s.v[p]);
    if (!s.wall.empty()) t.wall.push_back(o >= 0 ? -1 : s.wall[p]);
    t.sphere.push_back(o >= 0 ? o : -1);
  }
  t.bodies.resize(spheres.size());
  s = std::move(t);
  return out;
}

}  // namespace sphlub
