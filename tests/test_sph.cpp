// The SPH conservative passes (src/sph/sph_pressure.hpp) against the N^2 oracle
// (reference/sph_brute_force.hpp) on jittered periodic lattices, for both kernels; total force
// zero (pairwise antisymmetry); a perfect lattice has uniform density and no pressure force.
#include <gtest/gtest.h>

#include <random>

#include "kernels/kernels.hpp"
#include "neighbor/verlet_list.hpp"
#include "reference/sph_brute_force.hpp"
#include "sph/fluid.hpp"
#include "sph/sph_pressure.hpp"

using namespace sphlub;

namespace {

struct Lattice {
  Box box;
  std::vector<Vec3> x;
};

Lattice lattice(int n, double dx, double jitter, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-jitter * dx, jitter * dx);
  Lattice l;
  l.box.length = Vec3::Constant(n * dx);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        l.x.push_back(l.box.wrap(
            Vec3((i + 0.5) * dx + u(rng), (j + 0.5) * dx + u(rng), (k + 0.5) * dx + u(rng))));
  return l;
}

template <class K>
void check_against_oracle(const K& k, double dx) {
  const Lattice l = lattice(10, dx, 0.2, 11);
  VerletList nl(k.support(), 0.1 * dx);
  nl.update(l.box, l.x, true);
  std::vector<double> d;
  sph_number_density(l.box, l.x, nl.pairs(), k, d);
  const std::vector<double> d_ref = brute_number_density(l.box, l.x, k);
  EquationOfState eos;
  eos.c = 2.0;
  eos.rho_ref = 1.0;
  eos.p_background = 0.4;
  const double m = dx * dx * dx;
  std::vector<double> p(d.size());
  for (std::size_t i = 0; i < d.size(); ++i) p[i] = eos.pressure(m * d[i]);
  std::vector<Vec3> f(d.size(), Vec3::Zero());
  sph_pressure_forces(l.box, l.x, nl.pairs(), k, d, p, f);
  const std::vector<Vec3> f_ref = brute_pressure_forces(l.box, l.x, k, d, p);
  double dd = 0.0, df = 0.0, fmax = 0.0;
  Vec3 total = Vec3::Zero();
  for (std::size_t i = 0; i < d.size(); ++i) {
    dd = std::max(dd, std::abs(d[i] - d_ref[i]) / d_ref[i]);
    df = std::max(df, (f[i] - f_ref[i]).norm());
    fmax = std::max(fmax, f_ref[i].norm());
    total += f[i];
  }
  // the same sums in another order: round-off only
  EXPECT_LT(dd, 1e-13);
  EXPECT_LT(df, 1e-12 * fmax);
  EXPECT_LT(total.norm(), 1e-12 * fmax * static_cast<double>(d.size()));
}

}  // namespace

TEST(Sph, DensityAndPressureForceMatchBruteForce) {
  const double dx = 0.25, rc = 4 * dx;
  check_against_oracle(QuinticSpline(rc / 3.0), dx);
  check_against_oracle(WendlandC2(rc / 2.0), dx);
}

TEST(Sph, PerfectLatticeIsUniformAndForceFree) {
  const double dx = 0.25;
  const Lattice l = lattice(10, dx, 0.0, 1);
  const QuinticSpline k(4 * dx / 3.0);
  VerletList nl(k.support(), 0.1 * dx);
  nl.update(l.box, l.x, true);
  std::vector<double> d;
  sph_number_density(l.box, l.x, nl.pairs(), k, d);
  // a lattice sum approximates the integral of W: d dx^3 = 1 to the kernel's discretisation error
  for (double di : d) EXPECT_NEAR(di, d[0], 1e-12 * d[0]);
  EXPECT_NEAR(d[0] * dx * dx * dx, 1.0, 1e-3);
  std::vector<double> p(d.size(), 1.3);
  std::vector<Vec3> f(d.size(), Vec3::Zero());
  sph_pressure_forces(l.box, l.x, nl.pairs(), k, d, p, f);
  for (const Vec3& fi : f) EXPECT_LT(fi.norm(), 1e-10);
}

// The fluid's fused pressure + viscous pass equals the oracle's separate sums (divided by m,
// plus the body force), for both kernels, with random velocities.
TEST(Sph, FluidAccelerationsMatchBruteForce) {
  const double dx = 0.25, rc = 4 * dx;
  auto run = [&](const auto& k) {
    const Lattice l = lattice(9, dx, 0.2, 5);
    FluidState s;
    s.x = l.x;
    std::mt19937_64 rng(9);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (std::size_t i = 0; i < s.x.size(); ++i) s.v.emplace_back(u(rng), u(rng), u(rng));
    FluidParams fp;
    fp.mass = dx * dx * dx;
    fp.eta = 0.3;
    fp.zeta = 0.05;
    fp.eos.c = 3.0;
    fp.eos.p_background = 0.5;
    fp.body_force = Vec3(0.1, 0.0, -0.2);
    SphFluid fluid(fp, k, l.box, dx);
    std::vector<Vec3> acc;
    fluid.accelerations(s, acc);
    const std::vector<double> d = brute_number_density(l.box, l.x, k);
    std::vector<double> p(d.size());
    for (std::size_t i = 0; i < d.size(); ++i) p[i] = fp.eos.pressure(fp.mass * d[i]);
    const auto fp_ref = brute_pressure_forces(l.box, l.x, k, d, p);
    const auto fv_ref = brute_viscous_forces(l.box, l.x, s.v, k, d, fp.eta, fp.zeta);
    double dev = 0.0, amax = 0.0;
    for (std::size_t i = 0; i < d.size(); ++i) {
      const Vec3 ref = (fp_ref[i] + fv_ref[i]) / fp.mass + fp.body_force;
      dev = std::max(dev, (acc[i] - ref).norm());
      amax = std::max(amax, ref.norm());
    }
    EXPECT_LT(dev, 1e-11 * amax);
  };
  run(QuinticSpline(rc / 3.0));
  run(WendlandC2(rc / 2.0));
}
