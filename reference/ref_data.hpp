// The layout of the cross-check reference files (data/reference/*.h5), shared by the drivers that
// write them with LAMMPS or OpenMM (reference/drivers/) and the tests that hold sphlub to them.
//
//   /provenance        attributes: code, code_version, command, seed, date, generator, notes
//   /config            box_length [3], periodic [3] (0/1), radius [n], x, v, omega [n x 3]
//                      (units: a, a F0/(eta0 a^2), F0/(eta0 a^2); eta0 = mu = 1 in the drivers)
//   /lubrication/NAME  attributes model, h_min, h_cut (surface gaps, a), reference_settings;
//                      datasets force, torque [n x 3] (F0, F0 a)
//   /pairs/NAME        attribute cutoff (centre distance, a); ij [m x 2] (0-based, i < j,
//                      sorted), dist [m]
//   /repulsion/NAME    attributes tau_inv, s_min, cutoff_gap (a), f0; force [n x 3], energy [1]
//   /pair_counts       cutoff [k] (centre distance, a), count [k]
//   /sph               SPH pressure cross-check: attributes dx, jitter, m, rho_ref, c, p_b, eos;
//   /sph/KERNEL        attributes kernel, h, r_c, w0; force [n x 3], density [n] (OpenMM),
//                      density_direct [n] (the driver's own N^2 sum), energy [1]
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/box.hpp"
#include "core/spheres.hpp"
#include "core/types.hpp"
#include "io/hdf5_file.hpp"

namespace sphlub::refdata {

struct Provenance {
  std::string code;          // "LAMMPS", "OpenMM"
  std::string code_version;  // as the library reports it
  std::string command;       // the command line that wrote the file
  std::int64_t seed = 0;
  std::string date;  // UTC, ISO 8601
  std::string notes;
};

struct Config {
  Box box;
  Spheres spheres;  // x, v, omega, radius (mass and inertia are not stored)
};

// Current UTC time as YYYY-MM-DDTHH:MM:SSZ.
std::string utc_now();

void write_provenance(h5::File& f, const Provenance& p);
Provenance read_provenance(const h5::File& f);
void write_config(h5::File& f, const Box& box, const Spheres& s);
Config read_config(const h5::File& f);

// Pair list: (i, j) with i < j sorted, and the centre distances.
struct PairList {
  double cutoff = 0.0;
  std::vector<IndexPair> ij;
  std::vector<double> dist;
};
void write_pairs(h5::File& f, const std::string& name, const PairList& p);
PairList read_pairs(const h5::File& f, const std::string& name);

// The files `prefix`*.h5 in `dir`, sorted; empty if there are none or the folder cannot be read.
std::vector<std::string> files_with_prefix(const std::string& dir, const std::string& prefix);

// max_i |a_i - b_i| / max_i |b_i| over the sphere vectors (b the reference); 0 if both vanish.
double max_relative_deviation(const std::vector<Vec3>& a, const std::vector<Vec3>& b);

}  // namespace sphlub::refdata
