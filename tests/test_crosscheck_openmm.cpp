// Holds sphlub to OpenMM reference data (written by reference/drivers/openmm_repulsion.cpp):
// for every openmm_*.h5 in $SPHLUB_CROSSCHECK_DIR, the configuration is rebuilt and
//   - sphlub's Repulsion (tau_inv, s_min as stored, cutoff_tau = 20) gives OpenMM's forces and
//     total energy to 1e-10 relative (both are double-precision sums of the same closed form, so
//     only round-off separates them);
//   - the pairs within each stored centre-distance cut-off, found by sphlub's VerletList and
//     filtered by minimum-image distance, are exactly as many as OpenMM counted, and are exactly
//     the brute-force oracle's pairs;
//   - (files with /sph, the SPH pressure case) sphlub's number density, linear equation of state
//     and symmetric pressure force (src/sph/sph_pressure.hpp, src/kernels) over a VerletList
//     with cutoff = kernel support give OpenMM's CustomGBForce densities to 1e-12 relative,
//     forces to 1e-10 (max |dF| / max |F|) and energy E = sum_i m u(rho_i),
//     u = c^2 (ln rho + rho_ref/rho) - p_b/rho, to 1e-10 relative; the total force vanishes to
//     round-off.
// The files with /repulsion (dense packings) and those with /sph coexist in the directory: each
// test takes the files that hold its group and fails if there is none.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "boundary/geometry.hpp"
#include "effects/repulsion.hpp"
#include "io/hdf5_file.hpp"
#include "kernels/kernels.hpp"
#include "neighbor/verlet_list.hpp"
#include "reference/brute_force_pairs.hpp"
#include "reference/ref_data.hpp"
#include "sph/sph_pressure.hpp"

namespace sphlub {
namespace {

constexpr double kForceTol = 1e-10;
constexpr double kEnergyTol = 1e-10;
constexpr double kCutoffTau = 20.0;       // the drivers' and sphlub's default
constexpr double kSkin = 0.05;            // small: the filter below removes the skin pairs anyway
constexpr double kSphForceTol = 1e-10;    // max |dF| / max |F|
constexpr double kSphDensityTol = 1e-12;  // max_i |d rho_i| / rho_i
constexpr double kSphEnergyTol = 1e-10;

// The reference files, sorted; fails the calling test if there are none.
std::vector<std::string> all_reference_files() {
  const char* dir = std::getenv("SPHLUB_CROSSCHECK_DIR");
  if (dir == nullptr || *dir == '\0') {
    ADD_FAILURE() << "SPHLUB_CROSSCHECK_DIR is not set (the directory with openmm_*.h5)";
    return {};
  }
  const std::vector<std::string> files = refdata::files_with_prefix(dir, "openmm_");
  if (files.empty()) ADD_FAILURE() << "no openmm_*.h5 in SPHLUB_CROSSCHECK_DIR=" << dir;
  return files;
}

// The reference files that hold `group`; fails the calling test if there are none.
std::vector<std::string> reference_files(const std::string& group) {
  std::vector<std::string> out;
  for (const std::string& file : all_reference_files()) {
    const h5::File f(file, h5::File::Mode::kRead);
    if (f.exists(group)) out.push_back(file);
  }
  if (out.empty()) ADD_FAILURE() << "no openmm_*.h5 with " << group << " in SPHLUB_CROSSCHECK_DIR";
  return out;
}

Geometry geometry_of(const Box& box) {
  Geometry g;
  g.box = box;  // fully periodic, no walls
  return g;
}

// Pairs with minimum-image centre distance < rc, through sphlub's neighbour list.
std::vector<IndexPair> pairs_within(const Box& box, const std::vector<Vec3>& x, double rc) {
  VerletList list(rc, kSkin);
  list.update(box, x, true);
  std::vector<IndexPair> out;
  for (const IndexPair& p : list.pairs())
    if (box.min_image(x[p.i] - x[p.j]).norm() < rc) out.push_back(p);
  return out;
}

void record(const std::string& key, double value) {
  std::ostringstream os;
  os << std::setprecision(3) << value;  // std::to_string would print 1e-15 as 0.000000
  ::testing::Test::RecordProperty(key, os.str());
  std::cout << "  " << key << " = " << os.str() << "\n";
}

void check_config(const h5::File& f, const refdata::Config& c) {
  EXPECT_EQ(refdata::read_provenance(f).code, "OpenMM");
  for (int k = 0; k < 3; ++k) EXPECT_TRUE(c.box.periodic[k]);
  for (double r : c.spheres.radius) ASSERT_EQ(r, 1.0);  // the driver's s = r - 2a
  const double phi = c.spheres.size() * 4.0 / 3.0 * std::numbers::pi / c.box.volume();
  const Repulsion probe(RepulsionParams{});
  const auto near = brute_force_pairs(c.box, c.spheres.x, 2.5);
  std::cout << f.path() << ": N = " << c.spheres.size() << ", phi = " << phi
            << ", min gap = " << probe.min_gap(geometry_of(c.box), c.spheres, near) << " a\n";
}

void check_repulsion(const h5::File& f, const std::string& name, const refdata::Config& c) {
  SCOPED_TRACE(name);
  const std::string g = "/repulsion/" + name;
  RepulsionParams p;
  p.tau_inv = f.read_attr_double(g, "tau_inv");
  p.s_min = f.read_attr_double(g, "s_min");
  p.cutoff_tau = kCutoffTau;
  ASSERT_NEAR(f.read_attr_double(g, "cutoff_gap"), kCutoffTau * p.tau_inv, 1e-12 * p.tau_inv);
  ASSERT_EQ(f.read_attr_double(g, "f0"), 1.0);  // sphlub's force unit
  const Repulsion rep(p);
  const Geometry geo = geometry_of(c.box);
  VerletList list(2.0 + rep.gap_cutoff(), kSkin);
  list.update(c.box, c.spheres.x, true);
  ForceComponent out;
  out.reset(c.spheres.size());
  rep.compute(geo, c.spheres, list.pairs(), out);
  const std::vector<Vec3> f_ref = f.read_vec3(g + "/force");
  const double e_ref = f.read_double(g + "/energy").at(0);
  const double e = rep.total_energy(geo, c.spheres, list.pairs());
  const double df = refdata::max_relative_deviation(out.force, f_ref);
  const double de = std::abs(e - e_ref) / std::abs(e_ref);
  // Keyed by file and case, so several files give distinct properties.
  const std::string key = std::filesystem::path(f.path()).stem().string() + "." + name;
  record(key + "_force_rel_dev", df);
  record(key + "_energy_rel_dev", de);
  std::cout << "  " << name << ": E = " << e << " (OpenMM " << e_ref << "), " << out.pair_count
            << " interacting pairs\n";
  EXPECT_LE(df, kForceTol);
  EXPECT_LE(de, kEnergyTol);
}

TEST(CrosscheckOpenMM, RepulsionForcesAndEnergy) {
  for (const std::string& file : reference_files("/repulsion")) {
    SCOPED_TRACE(file);
    const h5::File f(file, h5::File::Mode::kRead);
    const refdata::Config c = refdata::read_config(f);
    check_config(f, c);
    const std::vector<std::string> cases = f.members("/repulsion");
    EXPECT_EQ(cases.size(), 2u);
    for (const std::string& name : cases) check_repulsion(f, name, c);
  }
}

TEST(CrosscheckOpenMM, PairCounts) {
  for (const std::string& file : reference_files("/pair_counts")) {
    SCOPED_TRACE(file);
    const h5::File f(file, h5::File::Mode::kRead);
    const refdata::Config c = refdata::read_config(f);
    const std::vector<double> rc = f.read_double("/pair_counts/cutoff");
    const std::vector<std::int64_t> count = f.read_int("/pair_counts/count");
    ASSERT_EQ(rc.size(), count.size());
    ASSERT_FALSE(rc.empty());
    std::cout << file << ":\n";
    for (std::size_t k = 0; k < rc.size(); ++k) {
      SCOPED_TRACE("rc = " + std::to_string(rc[k]));
      const std::vector<IndexPair> ours = pairs_within(c.box, c.spheres.x, rc[k]);
      std::cout << "  r < " << rc[k] << ": sphlub " << ours.size() << ", OpenMM " << count[k]
                << "\n";
      EXPECT_EQ(static_cast<std::int64_t>(ours.size()), count[k]);
      const std::vector<IndexPair> oracle = brute_force_pairs(c.box, c.spheres.x, rc[k]);
      EXPECT_TRUE(ours == oracle) << "VerletList gives " << ours.size()
                                  << " pairs, not the brute-force oracle's " << oracle.size();
    }
  }
}

// ---------------------------------------------------------------------------------------------
// SPH pressure forces

// The stored settings of /sph (the driver's SphSetup).
struct SphSettings {
  std::int64_t n_side = 0;
  double dx = 0.0, jitter = 0.0, m = 0.0, rho_ref = 0.0, c = 0.0, p_b = 0.0;
};

SphSettings read_sph_settings(const h5::File& f) {
  SphSettings s;
  s.n_side = static_cast<std::int64_t>(f.read_attr_double("/sph", "n_side"));
  s.dx = f.read_attr_double("/sph", "dx");
  s.jitter = f.read_attr_double("/sph", "jitter");
  s.m = f.read_attr_double("/sph", "m");
  s.rho_ref = f.read_attr_double("/sph", "rho_ref");
  s.c = f.read_attr_double("/sph", "c");
  s.p_b = f.read_attr_double("/sph", "p_b");
  return s;
}

// The stored configuration is the jittered lattice the settings describe: n_side^3 particles,
// particle (ix, iy, iz) (iz fastest) within jitter dx of ((i + 1/2) dx) per coordinate, in a
// periodic cube of side n_side dx.
void check_sph_config(const SphSettings& s, const refdata::Config& c) {
  const std::int64_t n = s.n_side;
  ASSERT_EQ(static_cast<std::int64_t>(c.spheres.size()), n * n * n);
  for (int k = 0; k < 3; ++k) {
    EXPECT_TRUE(c.box.periodic[k]);
    EXPECT_NEAR(c.box.length[k], n * s.dx, 1e-14 * n * s.dx);
  }
  EXPECT_NEAR(s.m, s.rho_ref * s.dx * s.dx * s.dx, 1e-15 * s.m);  // m = rho_ref dx^3
  double worst = 0.0;  // largest |offset from the site| / dx
  for (std::int64_t ix = 0, i = 0; ix < n; ++ix) {
    for (std::int64_t iy = 0; iy < n; ++iy) {
      for (std::int64_t iz = 0; iz < n; ++iz, ++i) {
        const Vec3 site((ix + 0.5) * s.dx, (iy + 0.5) * s.dx, (iz + 0.5) * s.dx);
        const Vec3 off = c.box.min_image(c.spheres.x[i] - site);
        worst = std::max(worst, off.cwiseAbs().maxCoeff() / s.dx);
      }
    }
  }
  EXPECT_LE(worst, s.jitter * (1.0 + 1e-12));
  std::cout << "  " << c.spheres.size() << " particles, L = " << c.box.length.x()
            << ", largest jitter " << worst << " dx (bound " << s.jitter << ")\n";
}

template <class Kernel>
void check_sph_kernel(const h5::File& f, const std::string& name, const SphSettings& s,
                      const refdata::Config& c) {
  SCOPED_TRACE(name);
  const std::string g = "/sph/" + name;
  ASSERT_EQ(f.read_attr_string(g, "kernel"), std::string(Kernel::kName));
  const double rc = f.read_attr_double(g, "r_c");
  const Kernel k(f.read_attr_double(g, "h"));
  // OpenMM's cut-off is the kernel support, and the minimum image holds for it.
  ASSERT_NEAR(k.support(), rc, 1e-14 * rc);
  ASSERT_NEAR(k.w(0.0), f.read_attr_double(g, "w0"), 1e-14 * k.w(0.0));
  const Box& box = c.box;
  for (int i = 0; i < 3; ++i) ASSERT_GE(box.length[i], 2.0 * rc);
  const std::vector<Vec3>& x = c.spheres.x;
  const std::size_t n = x.size();

  // sphlub: pairs, number density, EOS, pressure forces. The skin fits in L >= 2 (r_c + skin).
  const double skin = std::min(0.1 * rc, 0.5 * box.length.minCoeff() - rc);
  VerletList list(rc, skin);
  list.update(box, x, true);
  std::vector<double> d;
  sph_number_density(box, x, list.pairs(), k, d);
  EquationOfState eos;
  eos.kind = EquationOfState::Kind::kLinear;
  eos.c = s.c;
  eos.rho_ref = s.rho_ref;
  eos.p_background = s.p_b;
  std::vector<double> rho(n), p(n);
  for (std::size_t i = 0; i < n; ++i) {
    rho[i] = s.m * d[i];
    p[i] = eos.pressure(rho[i]);
  }
  std::vector<Vec3> force(n, Vec3::Zero());
  sph_pressure_forces(box, x, list.pairs(), k, d, p, force);

  // OpenMM.
  const std::vector<Vec3> f_ref = f.read_vec3(g + "/force");
  const std::vector<double> rho_ref = f.read_double(g + "/density");
  const double e_ref = f.read_double(g + "/energy").at(0);
  ASSERT_EQ(f_ref.size(), n);
  ASSERT_EQ(rho_ref.size(), n);

  double drho = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    drho = std::max(drho, std::abs(rho[i] - rho_ref[i]) / rho_ref[i]);
  const double df = refdata::max_relative_deviation(force, f_ref);
  // E = sum_i m u(rho_i) with u' = p/rho^2 (the energy whose gradient OpenMM took).
  double e = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    e += s.m * (s.c * s.c * (std::log(rho[i]) + s.rho_ref / rho[i]) - s.p_b / rho[i]);
  }
  const double de = std::abs(e - e_ref) / std::abs(e_ref);
  // The total force: pair by pair antisymmetric, so only the round-off of the per-particle sums
  // (~ eps max |F| per particle) is left.
  Vec3 sum = Vec3::Zero(), sum_ref = Vec3::Zero();
  double fmax = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    sum += force[i];
    sum_ref += f_ref[i];
    fmax = std::max(fmax, force[i].norm());
  }
  const double sum_rel = sum.norm() / fmax;
  const auto [lo, hi] = std::minmax_element(rho.begin(), rho.end());
  const std::string key = std::filesystem::path(f.path()).stem().string() + "." + name;
  record(key + "_force_rel_dev", df);
  record(key + "_density_rel_dev", drho);
  record(key + "_energy_rel_dev", de);
  record(key + "_sum_force_rel", sum_rel);
  std::cout << "  " << name << ": h = " << k.h() << ", r_c = " << rc << ", " << list.pairs().size()
            << " listed pairs, rho in [" << *lo << ", " << *hi << "], max |F| = " << fmax
            << ", E = " << std::setprecision(17) << e << " (OpenMM " << e_ref << ")"
            << std::setprecision(6) << ", |sum F| = " << sum.norm() << " (OpenMM " << sum_ref.norm()
            << ")\n";
  EXPECT_LE(df, kSphForceTol);
  EXPECT_LE(drho, kSphDensityTol);
  EXPECT_LE(de, kSphEnergyTol);
  EXPECT_LE(sum_rel, 1e3 * std::numeric_limits<double>::epsilon() * std::sqrt(double(n)));
  // The forces are not trivially small: the jitter makes them a sizeable fraction of the scale
  // p_b / (rho h) per unit mass, i.e. m p_b / h per particle.
  EXPECT_GT(fmax, 1e-3 * s.m * s.p_b / k.h());
}

TEST(CrosscheckOpenMM, SphPressureForces) {
  for (const std::string& file : reference_files("/sph")) {
    SCOPED_TRACE(file);
    const h5::File f(file, h5::File::Mode::kRead);
    EXPECT_EQ(refdata::read_provenance(f).code, "OpenMM");
    ASSERT_EQ(f.read_attr_string("/sph", "eos"), "linear");
    const SphSettings s = read_sph_settings(f);
    const refdata::Config c = refdata::read_config(f);
    std::cout << file << ":\n";
    check_sph_config(s, c);
    const std::vector<std::string> kernels = f.members("/sph");
    EXPECT_EQ(kernels.size(), 2u);
    for (const std::string& name : kernels) {
      if (name == QuinticSpline::kName) {
        check_sph_kernel<QuinticSpline>(f, name, s, c);
      } else if (name == WendlandC2::kName) {
        check_sph_kernel<WendlandC2>(f, name, s, c);
      } else {
        ADD_FAILURE() << "unknown kernel /sph/" << name;
      }
    }
  }
}

}  // namespace
}  // namespace sphlub
