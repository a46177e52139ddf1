// Holds sphlub to LAMMPS on the reference files written by sphlub_ref_lammps
// (reference/drivers/lammps_lubricate.cpp): every lammps_*.h5 in $SPHLUB_CROSSCHECK_DIR.
//  - lubrication forces and torques (`squeeze`, `ball_melrose`, two floor/cut-off settings each)
//    equal LAMMPS `pair_style lubricate` (flaglog 0 / 1, flagfld 0) to <= 1e-10 relative, max over
//    spheres of |dF| / max |F|. Both evaluate the same closed-form expression in double precision,
//    so they differ by round-off only: the gap h = r - 2a loses digits in proportion to r/h, so
//    at h = 1e-4 a the largest forces carry ~2e4 eps ~ 5e-12 relative error (measured <= 1e-12);
//    1e-10 leaves room for that and the summation order, and catches any term that differs.
//  - the neighbour pairs within a centre-distance cut-off equal LAMMPS's exactly (and the N^2
//    oracle's), with the same distances to 1e-12 a.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "effects/lubrication.hpp"
#include "neighbor/verlet_list.hpp"
#include "reference/brute_force_pairs.hpp"
#include "reference/ref_data.hpp"

using namespace sphlub;

namespace {

constexpr double kForceTolerance = 1e-10;
constexpr double kDistanceTolerance = 1e-12;

std::vector<std::string> reference_files() {
  const char* dir = std::getenv("SPHLUB_CROSSCHECK_DIR");
  return dir ? refdata::files_with_prefix(dir, "lammps_") : std::vector<std::string>{};
}

// Pairs (i < j, sorted) with minimum-image centre distance below rc, from the production list.
std::vector<IndexPair> sphlub_pairs(const Box& box, const std::vector<Vec3>& x, double rc) {
  VerletList nl(rc, 0.3);
  nl.update(box, x, true);
  std::vector<IndexPair> out;
  for (const IndexPair& p : nl.pairs())
    if (box.min_image(x[p.i] - x[p.j]).norm() < rc) out.push_back(p);
  return out;
}

}  // namespace

TEST(CrosscheckLammps, FilesPresent) {
  ASSERT_NE(std::getenv("SPHLUB_CROSSCHECK_DIR"), nullptr) << "set SPHLUB_CROSSCHECK_DIR";
  EXPECT_FALSE(reference_files().empty())
      << "no lammps_*.h5 in " << std::getenv("SPHLUB_CROSSCHECK_DIR");
}

TEST(CrosscheckLammps, LubricationForcesAndTorques) {
  for (const std::string& path : reference_files()) {
    SCOPED_TRACE(path);
    const h5::File f(path, h5::File::Mode::kRead);
    const refdata::Config c = refdata::read_config(f);
    Geometry geo;
    geo.box = c.box;  // LAMMPS lubricate has no sphere-wall term: walls stay disabled here
    for (const std::string& name : f.members("/lubrication")) {
      const std::string g = "/lubrication/" + name;
      LubricationParams p;
      p.model = f.read_attr_string(g, "model");
      p.form = "full";
      p.h_min = f.read_attr_double(g, "h_min");
      p.h_cut = f.read_attr_double(g, "h_cut");
      p.walls = false;
      const Lubrication lub(p, SolventRheology());
      ForceComponent fc;
      fc.reset(c.spheres.size());
      lub.compute(geo, c.spheres, sphlub_pairs(c.box, c.spheres.x, 2.0 + p.h_cut), fc);
      const std::vector<Vec3> f_ref = f.read_vec3(g + "/force");
      const std::vector<Vec3> t_ref = f.read_vec3(g + "/torque");
      const double df = refdata::max_relative_deviation(fc.force, f_ref);
      const double dt = refdata::max_relative_deviation(fc.torque, t_ref);
      std::cout << std::filesystem::path(path).filename().string() << " " << name << ": force dev "
                << df << ", torque dev " << dt << " ("
                << f.read_attr_string(g, "reference_settings") << ")\n";
      EXPECT_LE(df, kForceTolerance) << name;
      EXPECT_LE(dt, kForceTolerance) << name;
      if (p.model == "squeeze") {  // no torque in either code
        for (const Vec3& t : t_ref) EXPECT_EQ(t.norm(), 0.0);
        for (const Vec3& t : fc.torque) EXPECT_EQ(t.norm(), 0.0);
      }
    }
  }
}

TEST(CrosscheckLammps, NeighbourPairSets) {
  for (const std::string& path : reference_files()) {
    SCOPED_TRACE(path);
    const h5::File f(path, h5::File::Mode::kRead);
    const refdata::Config c = refdata::read_config(f);
    for (const std::string& name : f.members("/pairs")) {
      const refdata::PairList ref = refdata::read_pairs(f, name);
      const std::vector<IndexPair> mine = sphlub_pairs(c.box, c.spheres.x, ref.cutoff);
      EXPECT_EQ(mine, ref.ij) << name << ": sphlub " << mine.size() << " pairs, LAMMPS "
                              << ref.ij.size();
      EXPECT_EQ(brute_force_pairs(c.box, c.spheres.x, ref.cutoff), ref.ij) << name;
      double dmax = 0.0;
      for (std::size_t k = 0; k < std::min(mine.size(), ref.ij.size()); ++k) {
        const IndexPair& q = ref.ij[k];
        const double r = c.box.min_image(c.spheres.x[q.i] - c.spheres.x[q.j]).norm();
        dmax = std::max(dmax, std::abs(r - ref.dist[k]));
      }
      std::cout << std::filesystem::path(path).filename().string() << " pairs " << name << ": "
                << ref.ij.size() << " pairs, identical sets: " << (mine == ref.ij) << ", max |dr| "
                << dmax << "\n";
      EXPECT_LE(dmax, kDistanceTolerance) << name;
    }
  }
}
