// The SPH conservative passes (src/sph/sph_pressure.hpp) against the N^2 oracle
// (reference/sph_brute_force.hpp) on jittered periodic lattices, for both kernels; total force
// zero (pairwise antisymmetry); a perfect lattice has uniform density and no pressure force.
#include <gtest/gtest.h>

#include <random>

#include "kernels/kernels.hpp"
#include "neighbor/verlet_list.hpp"
#include "reference/sph_brute_force.hpp"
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
