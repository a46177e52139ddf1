// Sphere configuration files: a plain CSV and LAMMPS data files (atom_style sphere).
//
// CSV: '#' comment lines and blank lines anywhere; the first other line is the header, exactly
//   x,y,z,radius,vx,vy,vz,wx,wy,wz
// (whitespace around fields allowed), then one sphere per line with 10 finite numbers, radius > 0.
//
// LAMMPS data (https://docs.lammps.org/read_data.html), the subset atom_style sphere uses:
//   line 1: title (skipped, as LAMMPS does)
//   header: "N atoms", "N atom types", "xlo xhi", "ylo yhi", "zlo zhi" (missing box lines
//           default to -0.5 0.5 as in LAMMPS); "xy xz yz" is rejected: triclinic not supported
//   sections: "Atoms" or "Atoms # sphere": atom-ID atom-type diameter density x y z [ix iy iz]
//             (image flags are checked to be integers and otherwise ignored: positions are taken
//             as written); "Velocities": atom-ID vx vy vz wx wy wz; "Masses": skipped.
//   '#' starts a comment anywhere. Atoms may come in any ID order: output is sorted by atom-ID.
//
// Every problem with a file is an InputError(path, key, message) where key names the column or
// the line ("line 7, column vx", "Atoms, line 12", "header line 3").
#pragma once
#include <string>
#include <vector>

#include "core/box.hpp"
#include "core/spheres.hpp"
#include "core/types.hpp"

namespace sphlub {

struct LoadedSpheres {
  std::vector<Vec3> x, v, omega;
  std::vector<double> radius;
  std::vector<double> density;  // per sphere; empty if the format does not carry it (CSV)
  bool has_box = false;         // true if the file gave at least one box line (LAMMPS)
  Vec3 box_lo = Vec3::Zero(), box_hi = Vec3::Zero();

  std::size_t size() const { return x.size(); }
};

LoadedSpheres read_sphere_csv(const std::string& path);
LoadedSpheres read_lammps_data(const std::string& path);

// Writes x, v, omega, radius with %.17g, so that read_sphere_csv gives them back bit for bit.
// Throws InputError if the file cannot be written, std::invalid_argument if the Spheres arrays
// differ in length.
void write_sphere_csv(const std::string& path, const Spheres& spheres);

// Writes a LAMMPS data file for atom_style sphere: box [0, L_k] per direction (periodicity is
// set by the LAMMPS input script's boundary command, not the data file), one atom type, atom-IDs
// 1..N in order, diameter 2 radius, the given density for every atom, and a Velocities section;
// %.17g throughout so that LAMMPS read_data and read_lammps_data round-trip exactly. Positions
// are written as given (LAMMPS remaps periodic ones into the box itself).
void write_lammps_data(const std::string& path, const Box& box, const Spheres& spheres,
                       double density);

}  // namespace sphlub
