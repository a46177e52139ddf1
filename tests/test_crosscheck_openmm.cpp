// Holds sphlub to OpenMM reference data (written by reference/drivers/openmm_repulsion.cpp):
// for every openmm_*.h5 in $SPHLUB_CROSSCHECK_DIR, the configuration is rebuilt and
//   - sphlub's Repulsion (tau_inv, s_min as stored, cutoff_tau = 20) gives OpenMM's forces and
//     total energy to 1e-10 relative (both are double-precision sums of the same closed form, so
//     only round-off separates them);
//   - the pairs within each stored centre-distance cut-off, found by sphlub's VerletList and
//     filtered by minimum-image distance, are exactly as many as OpenMM counted, and are exactly
//     the brute-force oracle's pairs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "boundary/geometry.hpp"
#include "effects/repulsion.hpp"
#include "io/hdf5_file.hpp"
#include "neighbor/verlet_list.hpp"
#include "reference/brute_force_pairs.hpp"
#include "reference/ref_data.hpp"

namespace sphlub {
namespace {

constexpr double kForceTol = 1e-10;
constexpr double kEnergyTol = 1e-10;
constexpr double kCutoffTau = 20.0;  // the drivers' and sphlub's default
constexpr double kSkin = 0.05;       // small: the filter below removes the skin pairs anyway

// The reference files, sorted; fails the calling test if there are none.
std::vector<std::string> reference_files() {
  const char* dir = std::getenv("SPHLUB_CROSSCHECK_DIR");
  if (dir == nullptr || *dir == '\0') {
    ADD_FAILURE() << "SPHLUB_CROSSCHECK_DIR is not set (the directory with openmm_*.h5)";
    return {};
  }
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.starts_with("openmm_") && name.ends_with(".h5")) files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  if (ec) ADD_FAILURE() << "cannot read SPHLUB_CROSSCHECK_DIR=" << dir << ": " << ec.message();
  if (files.empty()) ADD_FAILURE() << "no openmm_*.h5 in SPHLUB_CROSSCHECK_DIR=" << dir;
  return files;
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
  for (const std::string& file : reference_files()) {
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
  for (const std::string& file : reference_files()) {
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

}  // namespace
}  // namespace sphlub
