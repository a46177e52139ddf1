// The SPH conservative passes (src/sph/sph_pressure.hpp) against the N^2 oracle
// (reference/sph_brute_force.hpp) on jittered periodic lattices, for both kernels; total force
// zero (pairwise antisymmetry); a perfect lattice has uniform density and no pressure force.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <set>
#include <utility>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "boundary/sphere_lattice.hpp"
#include "kernels/kernels.hpp"
#include "neighbor/fluid_neighbors.hpp"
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
    fp.model.bulk_viscosity = 0.05;
    fp.eos.c = 3.0;
    fp.eos.p_background = 0.5;
    fp.model.body_force = Vec3(0.1, 0.0, -0.2);
    SphFluid fluid(fp, k, l.box, dx);
    std::vector<Vec3> acc;
    fluid.accelerations(s, acc);
    const std::vector<double> d = brute_number_density(l.box, l.x, k);
    std::vector<double> p(d.size());
    for (std::size_t i = 0; i < d.size(); ++i) p[i] = fp.eos.pressure(fp.mass * d[i]);
    const auto fp_ref = brute_pressure_forces(l.box, l.x, k, d, p);
    const auto fv_ref =
        brute_viscous_forces(l.box, l.x, s.v, k, d, fp.eta, fp.model.bulk_viscosity);
    double dev = 0.0, amax = 0.0;
    for (std::size_t i = 0; i < d.size(); ++i) {
      const Vec3 ref = (fp_ref[i] + fv_ref[i]) / fp.mass + fp.model.body_force;
      dev = std::max(dev, (acc[i] - ref).norm());
      amax = std::max(amax, ref.norm());
    }
    EXPECT_LT(dev, 1e-11 * amax);
  };
  run(QuinticSpline(rc / 3.0));
  run(WendlandC2(rc / 2.0));
}

namespace {

// A jittered periodic fluid with random velocities (as the benchmark's, smaller).
FluidState random_fluid(const Lattice& l, std::uint64_t seed) {
  FluidState s;
  s.x = l.x;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (std::size_t i = 0; i < s.x.size(); ++i) s.v.emplace_back(u(rng), u(rng), u(rng));
  return s;
}

FluidParams fluid_params(double dx) {
  FluidParams fp;
  fp.mass = dx * dx * dx;
  fp.eta = 0.3;
  fp.model.bulk_viscosity = 0.05;
  fp.eos.c = 3.0;
  fp.eos.p_background = 0.5;
  fp.model.body_force = Vec3(0.1, 0.0, -0.2);
  return fp;
}

// A channel as validation/cases_sph.cpp builds it (periodic x, y; walls of 4 layers beyond
// z = wall_z[0], wall_z[1]), jittered and with random fluid velocities.
struct Channel {
  Box box;
  FluidState s;
  FluidParams fp;
};

Channel channel(int nz, double dx, double jitter, std::uint64_t seed, int nxy = 10) {
  const int nw = 4;
  Channel c;
  c.box.length = Vec3(nxy * dx, nxy * dx, (nz + 2 * nw) * dx);
  c.box.periodic = {true, true, false};
  c.fp = fluid_params(dx);
  c.fp.walls = true;
  c.fp.wall_z[0] = nw * dx;
  c.fp.wall_z[1] = (nw + nz) * dx;
  c.fp.wall_speed = 0.7;
  c.fp.model.wall_beta_max = 1.5;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-jitter * dx, jitter * dx), uv(-1.0, 1.0);
  for (int i = 0; i < nxy; ++i)
    for (int j = 0; j < nxy; ++j)
      for (int l = 0; l < nz + 2 * nw; ++l) {
        const int side = l < nw ? 0 : (l >= nw + nz ? 1 : -1);
        const double jz = side < 0 ? u(rng) : 0.0;  // wall particles on the lattice
        c.s.x.push_back(c.box.wrap(
            Vec3((i + 0.5) * dx + u(rng), (j + 0.5) * dx + u(rng), (l + 0.5) * dx + jz)));
        c.s.wall.push_back(side);
        c.s.v.push_back(side < 0 ? Vec3(uv(rng), uv(rng), uv(rng))
                                 : Vec3(side == 0 ? -c.fp.wall_speed : c.fp.wall_speed, 0, 0));
      }
  return c;
}

// The oracle's accelerations of a channel state (zero for wall particles), its number densities
// and its forces on the two walls.
struct ChannelOracle {
  std::vector<Vec3> acc;
  std::vector<double> d;
  Vec3 wf[2];
};
ChannelOracle channel_oracle(const Channel& c, const QuinticSpline& k, bool morris) {
  ChannelOracle o;
  o.d = brute_number_density(c.box, c.s.x, k);
  std::vector<double> p(o.d.size());
  for (std::size_t i = 0; i < o.d.size(); ++i) p[i] = c.fp.eos.pressure(c.fp.mass * o.d[i]);
  const auto f = brute_wall_fluid_forces(c.box, c.s.x, c.s.v, c.s.wall, k, o.d, p, c.fp.eta,
                                         c.fp.model.bulk_viscosity, morris, c.fp.wall_z,
                                         c.fp.wall_speed, c.fp.model.wall_beta_max, o.wf);
  o.acc.resize(o.d.size());
  for (std::size_t i = 0; i < o.d.size(); ++i)
    o.acc[i] = c.s.wall[i] >= 0 ? Vec3::Zero() : Vec3(f[i] / c.fp.mass + c.fp.model.body_force);
  return o;
}

// The spheres as rigid bodies with random velocities and angular velocities in [-1, 1].
std::vector<FluidBody> random_bodies(const Spheres& sp, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<FluidBody> out;
  for (std::size_t k = 0; k < sp.size(); ++k) {
    FluidBody b;
    b.x = sp.x[k];
    b.v = Vec3(u(rng), u(rng), u(rng));
    b.w = Vec3(u(rng), u(rng), u(rng));
    b.a = sp.radius[k];
    out.push_back(b);
  }
  return out;
}

double max_rel(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double dev = 0.0, amax = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    dev = std::max(dev, (a[i] - b[i]).norm());
    amax = std::max(amax, b[i].norm());
  }
  return dev / amax;
}

void set_threads(int n) {
#ifdef _OPENMP
  omp_set_num_threads(n);
#else
  (void)n;
#endif
}

// The pairs of a list, (i, j) in the caller's numbering, with the separation the list gives
// (y_s - y_t + the image shift, from the positions y that update() wrote with stride 4).
struct ListedPair {
  int i, j;
  Vec3 r;
};
std::vector<ListedPair> listed_pairs(const FluidNeighbors& nb, const std::vector<double>& y) {
  std::vector<ListedPair> out;
  const auto& order = nb.order();
  for (std::size_t s = 0; s < nb.size(); ++s)
    for (std::int64_t k = nb.offsets()[s]; k < nb.offsets()[s + 1]; ++k) {
      const std::uint32_t e = nb.entries()[k];
      const int t = FluidNeighbors::slot(e);
      const double* sh = nb.shifts() + 4 * FluidNeighbors::code(e);
      out.push_back({order[s], order[t],
                     Vec3(y[4 * s] - y[4 * t] + sh[0], y[4 * s + 1] - y[4 * t + 1] + sh[1],
                          y[4 * s + 2] - y[4 * t + 2] + sh[2])});
      EXPECT_GT(t, static_cast<int>(s));
    }
  return out;
}

}  // namespace

// The fluid's list holds exactly the pairs within r_c + skin of the brute-force minimum image,
// each once, in rows of the smaller slot, with the right image: fully periodic (5+ cells), a
// small periodic box (fewer than 5 cells per direction) and a box bounded in z.
TEST(Sph, FluidNeighborsMatchBruteForcePairs) {
  auto check = [](const Box& box, const std::vector<Vec3>& x, double rc, double skin) {
    FluidNeighbors nb(rc, skin);
    std::vector<double> y(4 * x.size());
    nb.update(box, x, y.data(), 4, true);
    std::set<std::pair<int, int>> got;
    double dev = 0.0;
    for (const ListedPair& p : listed_pairs(nb, y)) {
      dev = std::max(dev, (p.r - box.min_image(x[p.i] - x[p.j])).norm());
      EXPECT_TRUE(got.insert({std::min(p.i, p.j), std::max(p.i, p.j)}).second);
    }
    std::set<std::pair<int, int>> want;
    for (std::size_t i = 0; i < x.size(); ++i)
      for (std::size_t j = i + 1; j < x.size(); ++j)
        if (box.min_image(x[i] - x[j]).norm() < rc + skin)
          want.insert({static_cast<int>(i), static_cast<int>(j)});
    EXPECT_EQ(got, want);
    EXPECT_LT(dev, 1e-12);
  };
  const double dx = 0.25;
  const Lattice big = lattice(12, dx, 0.3, 21);  // L = 3 = 5.6 cells of (r_c + skin)/2
  check(big.box, big.x, 4 * dx, 0.3 * dx);
  const Lattice small = lattice(9, dx, 0.3, 22);  // L = 2.25: 4 cells, every one distinct
  check(small.box, small.x, 4 * dx, 0.1 * dx);
  Channel c = channel(12, dx, 0.2, 23);
  check(c.box, c.s.x, 4 * dx, 0.3 * dx);
}

// The list kept between builds: under a uniform translation beyond skin/2 and under a growing
// plane shear (x displaced by gamma z, plus noise) between walls, and in a periodic cube whose z
// slabs wrap, when update() kept the list (checked every few steps) every pair now closer than
// r_c is in it, with its separation right; the shear eventually rebuilds; a translation by a
// quarter box rebuilds.
TEST(Sph, FluidNeighborsKeptListStaysComplete) {
  const double dx = 0.25, rc = 4 * dx, skin = 0.3 * dx;
  auto complete = [&](const Box& box, const std::vector<Vec3>& x, const FluidNeighbors& nb,
                      const std::vector<double>& y) {
    std::set<std::pair<int, int>> got;
    double dev = 0.0;
    for (const ListedPair& p : listed_pairs(nb, y)) {
      if (p.r.norm() < rc) dev = std::max(dev, (p.r - box.min_image(x[p.i] - x[p.j])).norm());
      got.insert({std::min(p.i, p.j), std::max(p.i, p.j)});
    }
    long missing = 0;
    for (std::size_t i = 0; i < x.size(); ++i)
      for (std::size_t j = i + 1; j < x.size(); ++j)
        if (box.min_image(x[i] - x[j]).norm() < rc &&
            got.count({static_cast<int>(i), static_cast<int>(j)}) == 0)
          ++missing;
    EXPECT_EQ(missing, 0);
    EXPECT_LT(dev, 1e-12);
  };
  auto sweep = [&](const Box& box, const std::vector<Vec3>& x0, bool shear) {
    FluidNeighbors nb(rc, skin);
    std::vector<double> y(4 * x0.size());
    nb.update(box, x0, y.data(), 4, true);
    std::mt19937_64 rng(27);
    std::uniform_real_distribution<double> u(-0.01 * dx, 0.01 * dx);
    std::vector<Vec3> x = x0;
    int kept = 0, kept_beyond_half_skin = 0;
    for (int step = 1; step <= 60; ++step) {
      const double gamma = shear ? 0.002 * step : 0.0;
      const Vec3 shift(0.02 * step * dx, -0.01 * step * dx, shear ? 0.0 : 0.005 * step * dx);
      for (std::size_t i = 0; i < x.size(); ++i)
        x[i] = box.wrap(x0[i] + shift + Vec3(gamma * x0[i][2] + u(rng), u(rng), u(rng)));
      const std::size_t builds = nb.builds();
      nb.update(box, x, y.data(), 4);
      if (nb.builds() == builds) {
        ++kept;
        if (shift.norm() > 0.5 * skin) ++kept_beyond_half_skin;
      }
      if (step % 4 == 0 || nb.builds() > builds) complete(box, x, nb, y);
      if (nb.builds() > builds) break;
    }
    EXPECT_GT(kept_beyond_half_skin, 0);  // the slab test kept a list the classic one drops
    return nb.builds();
  };
  Channel c = channel(16, dx, 0.2, 28);      // bounded z: slabs clamped
  EXPECT_GT(sweep(c.box, c.s.x, true), 1u);  // the shear rebuilds in the end
  sweep(c.box, c.s.x, false);
  const Lattice cube = lattice(12, dx, 0.3, 29);  // periodic z: slabs wrap
  sweep(cube.box, cube.x, false);
  // a quarter of the periodic length rebuilds, whatever the slabs say
  FluidNeighbors nb(rc, skin);
  std::vector<double> y(4 * cube.x.size());
  nb.update(cube.box, cube.x, y.data(), 4, true);
  std::vector<Vec3> x = cube.x;
  for (int step = 1; step <= 40; ++step) {
    for (std::size_t i = 0; i < x.size(); ++i)
      x[i] = cube.box.wrap(cube.x[i] + Vec3(0.01 * step * cube.box.length[0], 0.0, 0.0));
    nb.update(cube.box, x, y.data(), 4);
    if (step % 6 == 0) complete(cube.box, x, nb, y);
    if (nb.builds() > 1) {
      EXPECT_GE(step, 25);
      break;
    }
  }
  EXPECT_EQ(nb.builds(), 2u);
}

// group_rows: each row lists its entries group by group (here: fluid-fluid, fluid-wall, wall-wall
// pairs), each group in the build's order, with the groups' ends per row; no pair is lost.
TEST(Sph, FluidNeighborsGroupRows) {
  const double dx = 0.25;
  const Channel c = channel(12, dx, 0.2, 24);
  FluidNeighbors nb(4 * dx, 0.3 * dx);
  std::vector<double> y(4 * c.s.x.size());
  nb.update(c.box, c.s.x, y.data(), 4, true);
  const std::vector<std::uint32_t> before = nb.entries();
  const std::size_t n = nb.size();
  std::vector<int> wall(n);
  for (std::size_t q = 0; q < n; ++q) wall[q] = c.s.wall[nb.order()[q]] >= 0;
  auto group = [&](std::int32_t s, std::int32_t t) { return wall[s] + wall[t]; };
  std::vector<std::int64_t> ends;
  nb.group_rows(
      3,
      [&](std::int32_t s, const std::uint32_t* e, std::int64_t m, std::uint8_t* g) {
        for (std::int64_t k = 0; k < m; ++k)
          g[k] = static_cast<std::uint8_t>(group(s, FluidNeighbors::slot(e[k])));
      },
      ends);
  ASSERT_EQ(ends.size(), 3 * n);
  const auto& off = nb.offsets();
  long count[3] = {0, 0, 0}, reordered = 0;
  for (std::size_t q = 0; q < n; ++q) {
    std::int64_t begin = off[q];
    for (int g = 0; g < 3; ++g) {
      std::vector<std::uint32_t> want;
      for (std::int64_t k = off[q]; k < off[q + 1]; ++k)
        if (group(static_cast<std::int32_t>(q), FluidNeighbors::slot(before[k])) == g)
          want.push_back(before[k]);
      const std::int64_t end = ends[g * n + q];
      ASSERT_EQ(end - begin, static_cast<std::int64_t>(want.size()));
      EXPECT_TRUE(std::equal(want.begin(), want.end(), nb.entries().begin() + begin));
      count[g] += static_cast<long>(want.size());
      begin = end;
    }
    ASSERT_EQ(begin, off[q + 1]);
    reordered += !std::equal(before.begin() + off[q], before.begin() + off[q + 1],
                             nb.entries().begin() + off[q]);
  }
  EXPECT_GT(count[0], 0);
  EXPECT_GT(count[1], 0);
  EXPECT_GT(count[2], 0);
  EXPECT_GT(reordered, 0);  // fluid rows with wall neighbours: something was reordered
}

// The row partition of a state with rigid particles follows a change of the particles' kinds
// without a list rebuild (the top wall's particles taken as fluid, as a wall, as fluid again: a
// stale partition would send their pairs with fluid particles through the SIMD pass as fluid
// pairs); forces against the oracle each time.
TEST(Sph, FluidWallKindsChangeWithoutRebuild) {
  const double dx = 0.25;
  const QuinticSpline k(4 * dx / 3.0);
  Channel c = channel(12, dx, 0.2, 62);
  SphFluid fluid(c.fp, k, c.box, dx);
  const std::vector<int> walls = c.s.wall;
  std::vector<int> top_fluid = walls;
  for (int& w : top_fluid)
    if (w == 1) w = -1;
  const std::vector<int>& bottom_only = top_fluid;
  std::vector<Vec3> acc;
  for (const std::vector<int>* kinds : {&bottom_only, &walls, &bottom_only}) {
    c.s.wall = *kinds;
    fluid.accelerations(c.s, acc);
    const ChannelOracle o = channel_oracle(c, k, false);
    EXPECT_LT(max_rel(acc, o.acc), 1e-12);
    EXPECT_LT((c.s.wall_force[0] - o.wf[0]).norm(), 1e-12 * (o.wf[0].norm() + 1.0));
  }
  EXPECT_EQ(fluid.neighbor_builds(), 1u);
}

// Density, pressure and accelerations of SphFluid (SIMD passes) against the oracle, tightly;
// then after moving the particles without a rebuild (positions through the stored images, some
// particles wrapped across the box meanwhile).
TEST(Sph, FluidStateMatchesBruteForceTightly) {
  const double dx = 0.25, rc = 4 * dx;
  auto run = [&](const auto& k) {
    const Lattice l = lattice(10, dx, 0.2, 31);
    FluidState s = random_fluid(l, 32);
    FluidParams fp = fluid_params(dx);
    fp.model.skin_over_dx = 1.0;  // skin 0.25: r_c + skin = L/2
    SphFluid fluid(fp, k, l.box, dx);
    EXPECT_TRUE(fluid.simd_kernel());
    std::vector<Vec3> acc;
    for (int round = 0; round < 4; ++round) {
      if (round > 0) {
        // moves below skin/2 = 0.125 in all (the list stays): random, then a drift of -0.1 along
        // x that wraps the particles next to x = 0 to the far side of the box
        std::mt19937_64 rng(40 + round);
        std::uniform_real_distribution<double> u(-0.005, 0.005);
        const Vec3 drift(round == 2 ? -0.1 : 0.0, 0.0, 0.0);
        for (Vec3& x : s.x) x = l.box.wrap(x + drift + Vec3(u(rng), u(rng), u(rng)));
      }
      fluid.accelerations(s, acc);
      const std::vector<double> d = brute_number_density(l.box, s.x, k);
      std::vector<double> p(d.size());
      for (std::size_t i = 0; i < d.size(); ++i) p[i] = fp.eos.pressure(fp.mass * d[i]);
      const auto fp_ref = brute_pressure_forces(l.box, s.x, k, d, p);
      const auto fv_ref =
          brute_viscous_forces(l.box, s.x, s.v, k, d, fp.eta, fp.model.bulk_viscosity);
      std::vector<Vec3> ref(d.size());
      double dd = 0.0, dp = 0.0, pmax = 0.0;
      for (std::size_t i = 0; i < d.size(); ++i) {
        ref[i] = (fp_ref[i] + fv_ref[i]) / fp.mass + fp.model.body_force;
        dd = std::max(dd, std::abs(s.d[i] - d[i]) / d[i]);
        dp = std::max(dp, std::abs(s.p[i] - p[i]));
        pmax = std::max(pmax, std::abs(p[i]));
      }
      EXPECT_LT(dd, 1e-13);
      EXPECT_LT(dp, 1e-12 * pmax);
      EXPECT_LT(max_rel(acc, ref), 1e-12);
    }
    EXPECT_EQ(fluid.neighbor_builds(), 1u);
  };
  run(QuinticSpline(rc / 3.0));
  run(WendlandC2(rc / 2.0));
}

// The Morris, Fox & Zhu viscous form against its brute-force sum.
TEST(Sph, MorrisViscousFormMatchesBruteForce) {
  const double dx = 0.25, rc = 4 * dx;
  auto run = [&](const auto& k) {
    const Lattice l = lattice(9, dx, 0.2, 51);
    FluidState s = random_fluid(l, 52);
    FluidParams fp = fluid_params(dx);
    fp.model.viscous = "morris";
    SphFluid fluid(fp, k, l.box, dx);
    std::vector<Vec3> acc;
    fluid.accelerations(s, acc);
    const std::vector<double> d = brute_number_density(l.box, s.x, k);
    std::vector<double> p(d.size());
    for (std::size_t i = 0; i < d.size(); ++i) p[i] = fp.eos.pressure(fp.mass * d[i]);
    const auto fp_ref = brute_pressure_forces(l.box, s.x, k, d, p);
    const auto fv_ref = brute_morris_viscous_forces(l.box, s.x, s.v, k, d, fp.eta);
    std::vector<Vec3> ref(d.size());
    for (std::size_t i = 0; i < d.size(); ++i)
      ref[i] = (fp_ref[i] + fv_ref[i]) / fp.mass + fp.model.body_force;
    EXPECT_LT(max_rel(acc, ref), 1e-12);
  };
  run(QuinticSpline(rc / 3.0));
  run(WendlandC2(rc / 2.0));
}

// Walls (periodic x, y, bounded z): accelerations, wall accelerations zero, and the force on
// each wall against the oracle, for both viscous forms.
TEST(Sph, FluidWithWallsMatchesBruteForce) {
  const double dx = 0.25;
  const QuinticSpline k(4 * dx / 3.0);
  for (const bool morris : {false, true}) {
    Channel c = channel(12, dx, 0.2, 61);
    if (morris) c.fp.model.viscous = "morris";
    SphFluid fluid(c.fp, k, c.box, dx);
    std::vector<Vec3> acc;
    fluid.accelerations(c.s, acc);
    const ChannelOracle o = channel_oracle(c, k, morris);
    const std::vector<double>& d = o.d;
    const std::vector<Vec3>& ref = o.acc;
    const Vec3* wf = o.wf;
    double dd = 0.0;
    for (std::size_t i = 0; i < d.size(); ++i) {
      dd = std::max(dd, std::abs(c.s.d[i] - d[i]) / d[i]);
      if (c.s.wall[i] >= 0) {
        EXPECT_EQ(acc[i], Vec3::Zero());
      }
    }
    EXPECT_LT(dd, 1e-13);
    EXPECT_LT(max_rel(acc, ref), 1e-12);
    for (int side = 0; side < 2; ++side)
      EXPECT_LT((c.s.wall_force[side] - wf[side]).norm(), 1e-12 * (wf[side].norm() + 1.0));
  }
}

// Several velocity-Verlet steps with 1 and 2 OpenMP threads: two runs with the same count are
// bitwise equal, and the counts agree to round-off (the per-particle sums run in another order).
// Periodic fluid and a channel (the wall pair loop).
TEST(Sph, FluidThreadCountDeterminism) {
  const double dx = 0.25;
  const QuinticSpline k(4 * dx / 3.0);
  auto run_periodic = [&](int threads) {
    set_threads(threads);
    const Lattice l = lattice(12, dx, 0.2, 71);
    FluidState s = random_fluid(l, 72);
    SphFluid fluid(fluid_params(dx), k, l.box, dx);
    std::vector<Vec3> acc;
    fluid.accelerations(s, acc);
    for (int q = 0; q < 6; ++q) fluid.step(s, acc, 0.01);  // moves ~0.06 > skin/2: rebuilds
    EXPECT_GT(fluid.neighbor_builds(), 1u);
    return std::make_pair(s, acc);
  };
  auto run_channel = [&](int threads) {
    set_threads(threads);
    Channel c = channel(12, dx, 0.2, 73);
    SphFluid fluid(c.fp, k, c.box, dx);
    std::vector<Vec3> acc;
    fluid.accelerations(c.s, acc);
    for (int q = 0; q < 4; ++q) fluid.step(c.s, acc, 0.01);
    return std::make_pair(c.s, acc);
  };
  auto bitwise = [](const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
  };
  for (const bool walls : {false, true}) {
    const auto r1 = walls ? run_channel(1) : run_periodic(1);
    const auto r1b = walls ? run_channel(1) : run_periodic(1);
    const auto r2 = walls ? run_channel(2) : run_periodic(2);
    const auto r2b = walls ? run_channel(2) : run_periodic(2);
    EXPECT_TRUE(bitwise(r1.first.x, r1b.first.x) && bitwise(r1.first.v, r1b.first.v) &&
                bitwise(r1.second, r1b.second));
    EXPECT_TRUE(bitwise(r2.first.x, r2b.first.x) && bitwise(r2.first.v, r2b.first.v) &&
                bitwise(r2.second, r2b.second));
    EXPECT_LT(max_rel(r2.second, r1.second), 1e-12);
    EXPECT_LT(max_rel(r2.first.v, r1.first.v), 1e-12);
    double dxmax = 0.0;
    for (std::size_t i = 0; i < r1.first.x.size(); ++i)
      dxmax = std::max(dxmax, (r2.first.x[i] - r1.first.x[i]).norm());
    EXPECT_LT(dxmax, 1e-12);
    if (walls) {
      for (int side = 0; side < 2; ++side)
        EXPECT_LT((r2.first.wall_force[side] - r1.first.wall_force[side]).norm(),
                  1e-12 * r1.first.wall_force[side].norm());
    }
  }
#ifdef _OPENMP
  omp_set_num_threads(omp_get_num_procs());
#endif
}

// The step criteria and their minimum.
TEST(Sph, DtCriteria) {
  const double dx = 0.25;
  const Lattice l = lattice(9, dx, 0.2, 81);
  FluidState s = random_fluid(l, 82);
  SphFluid fluid(fluid_params(dx), QuinticSpline(4 * dx / 3.0), l.box, dx);
  std::vector<Vec3> acc;
  fluid.accelerations(s, acc);
  const DtCriteria dt = fluid.dt_criteria(3.0, 1.0, acc);
  const double h = 4 * dx / 3.0;
  double amax = 0.0;
  for (const Vec3& a : acc) amax = std::max(amax, a.norm());
  EXPECT_DOUBLE_EQ(dt.sound, 0.25 * h / 3.0);
  EXPECT_DOUBLE_EQ(dt.viscous, 0.125 * h * h / 0.3);
  EXPECT_DOUBLE_EQ(dt.force, 0.25 * std::sqrt(h / amax));
  EXPECT_EQ(fluid.stable_dt(3.0, 1.0, acc), std::min({dt.sound, dt.viscous, dt.force}));
  EXPECT_GT(fluid.memory_bytes(), 0u);
  EXPECT_GT(fluid.listed_pairs(), 0u);
}

// Rigid spheres of boundary particles (FluidState::sphere): two spheres cut from a jittered
// periodic lattice, close enough (gap 0.3 a < r_c) that boundary particles of different spheres
// interact, random fluid velocities and rigid-body motions, with 1 and 2 threads: fluid
// accelerations, boundary particles at rest in the fluid's sense (zero), and the SPH force and
// torque per sphere against brute_sphere_fluid_forces, both viscous forms. With no walls and no
// body force every pair force is antisymmetric, so the fluid's and the spheres' forces sum to 0.
TEST(Sph, SpheresAgainstOracle) {
  const double dx = 0.25;
  const QuinticSpline k(4 * dx / 3.0);
  const Lattice l = lattice(16, dx, 0.1, 91);  // L = 4 a
  Spheres sp;
  sp.add(Vec3(1.2, 2.0, 2.1), 1.0, 1.0);
  sp.add(Vec3(3.5, 2.1, 1.9), 1.0, 1.0);  // gap 0.3 a; straddles the periodic face at x = 4
  const SphereCarving carve = carve_spheres(l.box, l.x, sp, 4 * dx, 0.0);
  std::mt19937_64 rng(92);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  FluidState s;
  s.bodies = random_bodies(sp, rng);
  for (std::size_t p = 0; p < l.x.size(); ++p) {
    const int o = carve.owner[p];
    if (o == SphereCarving::kRemoved) continue;
    s.x.push_back(l.x[p]);
    s.sphere.push_back(o >= 0 ? o : -1);
    s.v.push_back(o >= 0 ? s.bodies[o].surface_velocity(carve.offset[p])
                         : Vec3(u(rng), u(rng), u(rng)));
  }
  ASSERT_GT(carve.boundary, 400);
  int near = 0;  // fluid particles within dx/2 of a surface: where the floor acts
  for (std::size_t i = 0; i < s.x.size(); ++i)
    for (const FluidBody& b : s.bodies) {
      const double dfs = l.box.min_image(s.x[i] - b.x).norm() - b.a;
      if (s.sphere[i] < 0 && dfs > 0.0 && dfs < 0.5 * dx) ++near;
    }
  ASSERT_GT(near, 10);
  // ER, Morris viscous form, rigid extrapolation; the last two with the distance floor (no cap)
  for (const int variant : {0, 1, 2, 3, 4}) {
    const bool morris = variant == 1, rigid = variant == 2 || variant == 4;
    FluidParams fp = fluid_params(dx);
    fp.model.body_force.setZero();
    fp.model.viscous = morris ? "morris" : "espanol_revenga";
    fp.model.sphere_extrapolation = rigid ? "rigid" : "surface";
    if (variant >= 3) {
      fp.model.sphere_beta_max = std::numeric_limits<double>::infinity();
      fp.model.sphere_floor_over_dx = 0.5;
    } else {
      fp.model.sphere_beta_max = 1.5;  // MCF's cap (mcf_colloid_dist_ratio_max 0.5), no floor
      fp.model.sphere_floor_over_dx = 0.0;
    }
    std::vector<Vec3> acc1, acc2;
    FluidState s1 = s, s2 = s;
    set_threads(1);
    SphFluid f1(fp, k, l.box, dx);
    f1.accelerations(s1, acc1);
    set_threads(2);
    SphFluid f2(fp, k, l.box, dx);
    f2.accelerations(s2, acc2);
    set_threads(1);
    const std::vector<double> d = brute_number_density(l.box, s.x, k);
    std::vector<double> p(d.size());
    for (std::size_t i = 0; i < d.size(); ++i) p[i] = fp.eos.pressure(fp.mass * d[i]);
    std::vector<Vec3> bf, bt;
    const auto f = brute_sphere_fluid_forces(
        l.box, s.x, s.v, s.sphere, s.bodies, k, d, p, fp.eta, fp.model.bulk_viscosity, morris,
        fp.model.sphere_beta_max, bf, bt, rigid, fp.model.sphere_floor_over_dx * dx);
    std::vector<Vec3> ref(f.size());
    Vec3 total = Vec3::Zero();
    double fmax = 0.0;
    for (std::size_t i = 0; i < f.size(); ++i) {
      ref[i] = s.sphere[i] >= 0 ? Vec3::Zero() : Vec3(f[i] / fp.mass);
      total += f[i];
      fmax = std::max(fmax, f[i].norm());
      if (s.sphere[i] >= 0) {
        EXPECT_EQ(acc1[i], Vec3::Zero());
      }
    }
    EXPECT_LT(max_rel(acc1, ref), 1e-12) << variant;
    EXPECT_LT(max_rel(acc2, ref), 1e-12) << variant;
    for (std::size_t b = 0; b < 2; ++b) {
      total += bf[b];
      EXPECT_LT((s1.body_force[b] - bf[b]).norm(), 1e-12 * bf[b].norm()) << b;
      EXPECT_LT((s1.body_torque[b] - bt[b]).norm(), 1e-12 * bt[b].norm()) << b;
      EXPECT_LT((s2.body_force[b] - bf[b]).norm(), 1e-12 * bf[b].norm()) << b;
    }
    EXPECT_LT(total.norm(), 1e-12 * fmax * static_cast<double>(f.size()));
  }
}

// A suspension between walls (one sphere 0.15 a above the bottom wall, a second 0.22 a from it
// across the periodic x face): every group of the grouped force pass at once (fluid-fluid,
// fluid-wall, fluid-sphere, sphere-sphere and sphere-wall boundary pairs), in SIMD on 1 and 2
// threads, against the scalar loop over whole rows (SPHLUB_FLUID_SIMD=0), which composes the
// evaluators of boundary_terms.hpp that the brute-force oracles above check: accelerations, the
// forces on the walls, the spheres' forces and torques, to round-off.
TEST(Sph, GroupedPassesMatchTheScalarLoopBetweenWalls) {
  const double dx = 0.25;
  Channel c = channel(16, dx, 0.2, 95, 16);  // 4 x 4 x 4 a channel
  Spheres sp;
  sp.add(Vec3(1.2, 2.0, 1.0 + 1.15), 1.0, 1.0);
  sp.add(Vec3(3.4, 2.1, 2.4), 1.0, 1.0);
  const SphereCarving carve = carve_spheres(c.box, c.s.x, sp, 4 * dx, 0.0);
  std::mt19937_64 rng(96);
  FluidState s;
  s.bodies = random_bodies(sp, rng);
  for (std::size_t p = 0; p < c.s.x.size(); ++p) {
    const int o = c.s.wall[p] >= 0 ? -1 : carve.owner[p];
    if (o == SphereCarving::kRemoved) continue;
    s.x.push_back(c.s.x[p]);
    s.wall.push_back(c.s.wall[p]);
    s.sphere.push_back(o >= 0 ? o : -1);
    s.v.push_back(o >= 0 ? s.bodies[o].surface_velocity(carve.offset[p]) : c.s.v[p]);
  }
  ASSERT_GT(carve.boundary, 400);
  for (const int variant : {0, 1, 2}) {
    FluidParams fp = c.fp;
    fp.model.viscous = variant == 1 ? "morris" : "espanol_revenga";
    fp.model.sphere_extrapolation = variant == 1 ? "surface" : "rigid";
    fp.model.sphere_beta_max = variant == 1 ? 1.5 : std::numeric_limits<double>::infinity();
    fp.model.sphere_floor_over_dx = variant == 1 ? 0.0 : 0.5;
    auto run = [&](const auto& k, bool simd, int threads, FluidState& st) {
      set_threads(threads);
      if (!simd) setenv("SPHLUB_FLUID_SIMD", "0", 1);
      SphFluid fluid(fp, k, c.box, dx);
      if (!simd) unsetenv("SPHLUB_FLUID_SIMD");
      EXPECT_EQ(fluid.simd_kernel(), simd);
      std::vector<Vec3> acc;
      fluid.accelerations(st, acc);
      set_threads(1);
      return acc;
    };
    auto check = [&](const auto& k) {
      FluidState ref = s, one = s, two = s;
      const std::vector<Vec3> acc_ref = run(k, false, 1, ref);
      for (FluidState* st : {&one, &two}) {
        const std::vector<Vec3> acc = run(k, true, st == &one ? 1 : 2, *st);
        EXPECT_LT(max_rel(acc, acc_ref), 1e-12) << variant;
        for (int side = 0; side < 2; ++side)
          EXPECT_LT((st->wall_force[side] - ref.wall_force[side]).norm(),
                    1e-12 * ref.wall_force[side].norm())
              << variant;
        for (std::size_t b = 0; b < 2; ++b) {
          EXPECT_LT((st->body_force[b] - ref.body_force[b]).norm(),
                    1e-12 * ref.body_force[b].norm())
              << variant;
          EXPECT_LT((st->body_torque[b] - ref.body_torque[b]).norm(),
                    1e-12 * ref.body_torque[b].norm())
              << variant;
        }
      }
      // the sphere-sphere and sphere-wall pairs carry force: switching them off changes it
      FluidParams off = fp;
      off.model.sphere_sph_pairs = false;
      FluidState o = s;
      SphFluid fluid(off, k, c.box, dx);
      std::vector<Vec3> acc;
      fluid.accelerations(o, acc);
      EXPECT_GT((o.body_force[0] - ref.body_force[0]).norm(), 1e-6 * ref.body_force[0].norm());
    };
    check(QuinticSpline(4 * dx / 3.0));
    check(WendlandC2(4 * dx / 2.0));
  }
}
