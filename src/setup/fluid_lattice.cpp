#include "setup/fluid_lattice.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "boundary/sphere_lattice.hpp"
#include "kernels/kernels.hpp"
#include "observables/analytic_flows.hpp"

namespace sphlub {

namespace {

struct LatticeShape {
  long nx = 0, ny = 0, nz = 0;
  double z_offset = 0.0;
  Box box;
};
LatticeShape lattice_shape(const FluidLatticeSpec& sp) {
  LatticeShape sh;
  const Vec3& L = sp.length;
  sh.z_offset = sp.wall_layers * sp.dx;
  sh.nx = std::lround(L.x() / sp.dx);
  sh.ny = std::lround(L.y() / sp.dx);
  sh.nz = std::lround(L.z() / sp.dx);
  sh.box.length = Vec3(L.x(), L.y(), L.z() + 2.0 * sh.z_offset);
  sh.box.periodic = {true, true, !sp.walls};
  return sh;
}
// Lattice point (i, j, l) in scene coordinates (l < 0 and l >= nz: wall layers).
Vec3 lattice_point(double dx, long i, long j, long l) {
  return Vec3((i + 0.5) * dx, (j + 0.5) * dx, (l + 0.5) * dx);
}
// In solver coordinates.
Vec3 solver_point(const LatticeShape& sh, double dx, long i, long j, long l) {
  const Vec3 x = lattice_point(dx, i, j, l);
  return Vec3(x.x(), x.y(), x.z() + sh.z_offset);
}

}  // namespace

FluidLattice build_fluid_lattice(const FluidLatticeSpec& sp) {
  FluidLattice lat;
  const LatticeShape sh = lattice_shape(sp);
  const Vec3& L = sp.length;
  lat.z_offset = sh.z_offset;
  lat.nz = sh.nz;
  lat.box = sh.box;
  FluidState& s = lat.state;
  const TaylorGreen tg{L.x(), sp.initial_speed, sp.nu};
  for (long i = 0; i < sh.nx; ++i)
    for (long j = 0; j < sh.ny; ++j)
      for (long l = -sp.wall_layers; l < sh.nz + sp.wall_layers; ++l) {
        const Vec3 x = lattice_point(sp.dx, i, j, l);
        const int side = l < 0 ? 0 : (l >= sh.nz ? 1 : -1);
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

double lattice_number_density(const FluidLatticeSpec& sp, const std::string& kernel, double h) {
  const LatticeShape sh = lattice_shape(sp);
  const Vec3 xp = solver_point(sh, sp.dx, 0, 0, sh.nz / 2);  // column 0, half way up
  auto density_at = [&](const auto& k) {
    double nd = 0.0;
    for (long i = 0; i < sh.nx; ++i)
      for (long j = 0; j < sh.ny; ++j)
        for (long l = -sp.wall_layers; l < sh.nz + sp.wall_layers; ++l) {
          const double r = sh.box.min_image(xp - solver_point(sh, sp.dx, i, j, l)).norm();
          if (r < k.support()) nd += k.w(r);
        }
    return nd;
  };
  return kernel == "quintic" ? density_at(QuinticSpline(h)) : density_at(WendlandC2(h));
}

LatticeCounts count_fluid_lattice(const FluidLatticeSpec& sp, const Spheres& spheres, double shell,
                                  double fluid_gap) {
  const LatticeShape sh = lattice_shape(sp);
  LatticeCounts out;
  out.fluid = sh.nx * sh.ny * sh.nz;
  out.wall = sh.nx * sh.ny * 2 * sp.wall_layers;
  if (spheres.size() == 0) return out;
  // the lattice indices within reach of a sphere (its radius plus the fluid gap, plus a
  // spacing), each once, in lattice order
  const long nzt = sh.nz + 2 * sp.wall_layers;
  std::vector<std::int64_t> keys;
  for (std::size_t k = 0; k < spheres.size(); ++k) {
    const double reach = spheres.radius[k] + fluid_gap + sp.dx;
    const Vec3 X = spheres.x[k];
    long lo[3], hi[3];
    for (int d = 0; d < 3; ++d) {
      lo[d] = static_cast<long>(std::floor((X[d] - reach) / sp.dx - 0.5));
      hi[d] = static_cast<long>(std::ceil((X[d] + reach) / sp.dx - 0.5));
    }
    auto wrap = [](long i, long n) { return ((i % n) + n) % n; };
    for (long i = lo[0]; i <= hi[0]; ++i)
      for (long j = lo[1]; j <= hi[1]; ++j)
        for (long l = lo[2]; l <= hi[2]; ++l) {
          long lz = l + sp.wall_layers;  // 0 .. nzt - 1
          if (sp.walls) {
            if (lz < 0 || lz >= nzt) continue;
          } else {
            lz = wrap(lz, nzt);
          }
          keys.push_back((wrap(i, sh.nx) * sh.ny + wrap(j, sh.ny)) * nzt + lz);
        }
  }
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  std::vector<Vec3> pts;
  pts.reserve(keys.size());
  for (const std::int64_t key : keys) {
    const long lz = key % nzt, ij = key / nzt;
    pts.push_back(solver_point(sh, sp.dx, ij / sh.ny, ij % sh.ny, lz - sp.wall_layers));
  }
  Spheres shifted = spheres;
  for (Vec3& x : shifted.x) x.z() += sh.z_offset;
  const SphereCarving c = carve_spheres(sh.box, pts, shifted, shell, fluid_gap);
  for (std::size_t p = 0; p < keys.size(); ++p) {
    if (c.owner[p] == SphereCarving::kFluid) continue;
    const long l = keys[p] % nzt - sp.wall_layers;
    (l < 0 || l >= sh.nz ? out.wall : out.fluid) -= 1;
    if (c.owner[p] >= 0) ++out.boundary;
  }
  return out;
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
