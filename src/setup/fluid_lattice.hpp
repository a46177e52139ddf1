// The particles of an SPH scene at start (physics.md 2.4, 2.5): fluid particles on a simple cubic
// lattice of spacing dx filling the box, ceil(r_c/dx) layers of wall particles beyond each wall,
// the initial velocity field, the lattice's own number density (the reference density of the
// equation of state), and the spheres cut from the lattice as rigid shells of boundary
// particles. The set-up room of FluidRun (sim/fluid_run.hpp), which derives the physical
// quantities (sound speed, time step) and builds the solver. Lengths in a, speeds in a/t0.
//
// Coordinates: the solver's box is the scene's with z extended by the wall layers on both
// sides; solver z = scene z + z_offset.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "core/box.hpp"
#include "core/spheres.hpp"
#include "sph/fluid.hpp"

namespace sphlub {

struct FluidLatticeSpec {
  Vec3 length = Vec3::Ones();  // the scene's box L (a whole number of dx in each direction)
  double dx = 0.25;
  bool walls = false;            // walls at scene z = 0 and L_z (z not periodic)
  long wall_layers = 0;          // layers of wall particles beyond each wall
  double wall_speed = 0.0;       // bottom wall at -V_w e_x, top at +V_w e_x
  std::string initial = "rest";  // rest | affine | taylor_green | uniform (FluidSceneParams)
  double initial_speed = 1.0;    // taylor_green / uniform: U
  double gdot = 0.0;             // affine: v_x = gdot (z - L_z/2)
  double nu = 1.0;               // kinematic viscosity (the Taylor-Green field's)
};

struct FluidLattice {
  FluidState state;       // positions, velocities, wall sides (solver coordinates)
  Box box;                // the solver's box
  double z_offset = 0.0;  // solver z = scene z + z_offset
  long nz = 0;            // fluid layers along z
};

// The lattice and its wall layers, in (x, y, z) index order, z fastest.
FluidLattice build_fluid_lattice(const FluidLatticeSpec& spec);

// Number density sum_j W(r_ij) (self term included) at the interior fluid particle of column 0
// half way up: the reference density of a fluid that starts at p = p_b. One particle's kernel
// sum over the lattice points, generated in the lattice's order without storing them (no pair
// list or particle array, which at production sizes would cost more memory than the run; the
// sum is the same as over build_fluid_lattice's particles, bit for bit). `kernel`: "quintic" |
// "wendland_c2", smoothing length h.
double lattice_number_density(const FluidLatticeSpec& spec, const std::string& kernel, double h);

// The particle counts the set-up will have (fluid, wall, sphere boundary) without building the
// lattice: only the lattice points within reach of a sphere are generated and carved
// (carve_fluid_lattice's rule), so `describe` of a scene of millions of particles costs the
// spheres' neighbourhoods, not the box.
struct LatticeCounts {
  long fluid = 0, wall = 0, boundary = 0;
};
LatticeCounts count_fluid_lattice(const FluidLatticeSpec& spec, const Spheres& spheres,
                                  double shell, double fluid_gap);

// The spheres cut from the lattice (boundary/sphere_lattice.hpp, spheres in scene coordinates):
// lattice points within `shell` below a surface become its boundary particles, deeper ones and
// fluid points closer than `fluid_gap` outside are removed; lat.state gets the sphere marks and
// one (empty) body per sphere. Returns the boundary particles' indices and their offsets from
// the centre in the body frame (the lab offset rotated back by the sphere's orientation).
struct BoundaryParticles {
  std::vector<std::size_t> index;
  std::vector<Vec3> offset;
};
BoundaryParticles carve_fluid_lattice(FluidLattice& lat, const Spheres& spheres, double shell,
                                      double fluid_gap);

}  // namespace sphlub
