// A weakly compressible SPH fluid in a periodic box (physics.md 2.2, 2.3, 2.6): density by
// number-density summation, the equation of state of sph_pressure.hpp, the symmetric pressure
// force and the viscous force of Espanol & Revenga (Phys. Rev. E 67, 026705 (2003)), 3D,
//   m dv_i/dt = sum_j [(p_i/d_i^2 + p_j/d_j^2) F_ij r_ij
//                      - a F_ij/(d_i d_j) v_ij - b F_ij/(d_i d_j) e_ij (e_ij . v_ij)] + m g,
//   a = 5 eta/3 - zeta,  b = 5 (zeta + eta/3),
// integrated by velocity Verlet (the forces at the new positions use the half-step velocities).
// Optionally (SphModelParams::viscous, sph/fluid_params.hpp) the viscous term of Morris, Fox & Zhu
// (J. Comput. Phys. 136, 214 (1997)):
//   dv_i/dt = sum_j m_j (mu_i + mu_j) r_ij . grad_i W_ij / (rho_i rho_j r_ij^2) v_ij.
// With grad_i W_ij = W'(r) r_ij / r = -F_ij r_ij, r_ij . grad_i W_ij = -F_ij r_ij^2; with equal
// masses m, rho = m d and a constant mu = eta this is
//   dv_i/dt = -sum_j m 2 eta F_ij / (m^2 d_i d_j) v_ij,  i.e.  m dv_i/dt = -sum_j 2 eta F_ij/(d_i
//   d_j) v_ij,
// the Espanol-Revenga expression with a = 2 eta, b = 0 (the bulk viscosity zeta is not used).
// Walls and spheres: the boundary conditions of sph/boundary_terms.hpp. Validated by the decaying
// Taylor-Green vortex and the channel flows (validation/cases_sph.cpp). Units: any consistent set.
//
// Implementation (speed): the pairs come from a cell-sorted CSR half list with the periodic image
// stored per pair (neighbor/fluid_neighbors.hpp), rebuilt when a particle moved more than skin/2.
// The fluid keeps its per-particle data in the list's slot order (packed 64-byte records), the
// caller's arrays stay in the caller's order. The two passes (density, then forces) run in
// parallel with OpenMP over contiguous ranges of rows balanced by pair count; each thread adds
// into its own buffer (the half list writes to both particles of a pair), and the buffers are
// summed per particle in thread order. The result is bitwise repeatable for a fixed thread count;
// other thread counts differ by the order of the sums only (round-off). The built-in kernels
// (QuinticSpline, WendlandC2) take the SIMD passes of fluid_pairs.hpp; other kernels a scalar
// loop with the same formulas. In a state with rigid (wall or sphere boundary) particles, the
// rows are grouped after a list build, and whenever a particle's kind changed, by the kind of
// pair (FluidNeighbors::group_rows): fluid-fluid, fluid-wall, fluid-sphere, rigid pairs that
// interact, and pairs that never do (wall-wall, within one sphere). The force pass takes the
// first four groups in their SIMD passes (fluid_pairs.hpp: the plain pair force, the wall and
// sphere no-slip written out lane by lane, the rigid pairs with their wall force and torques)
// and skips the last. The scalar loop (other kernels) knows every kind of pair. The density pass
// takes whole rows in any case.
//
// The member functions are compiled once, in sph/fluid.cpp, for the two kernels (QuinticSpline,
// WendlandC2), so OpenMP stays private to the library.
#pragma once
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "core/box.hpp"
#include "core/constants.hpp"
#include "core/types.hpp"
#include "kernels/kernels.hpp"
#include "neighbor/fluid_neighbors.hpp"
#include "neighbor/verlet_list.hpp"
#include "sph/boundary_terms.hpp"
#include "sph/fluid_pairs.hpp"
#include "sph/fluid_params.hpp"
#include "sph/sph_pressure.hpp"

namespace sphlub {

struct FluidState {
  std::vector<Vec3> x, v;
  std::vector<double> d, p;  // number density and pressure at the last force evaluation
  std::vector<int> wall;     // -1 fluid, 0 / 1 a particle of the bottom / top wall (if walls)
  Vec3 wall_force[2] = {Vec3::Zero(), Vec3::Zero()};  // force of the fluid ON each wall
  // Rigid spheres (physics.md 2.5): sphere[i] = k >= 0 marks a boundary particle of body k
  // (empty: none); the caller places boundary particles rigidly (x and v = V + W x (x - X))
  // before each force evaluation. A fluid particle f sees boundary particle c of its sphere
  // with Morris's extrapolation v_fc = beta (v_f - v_s), v_s = V + W x (a n) the surface
  // velocity, n = (x_f - X)/|x_f - X|, beta = 1 + min(d_cs/max(d_fs, sphere_dfs_floor),
  // sphere_beta_max - 1) (d_fs = |x_f - X| - a, d_cs = a - (x_c - X).n), and c's pressure and
  // density mirrored from f; inside the sphere (d_fs <= 0) v_fc = v_f - v_c. Boundary particles of
  // different spheres, and of a sphere and a wall, interact as fluid particles do (own pressure,
  // rigid velocities); those of one sphere never. The number density that a body's particles
  // give each other (one sphere's boundary particles, one wall's particles) is taken from the
  // list build's positions, which rigid motion preserves: a caller that moved them otherwise
  // must rebuild the list (restore_neighbors or a new SphFluid). body_force / body_torque: the
  // SPH force on each sphere, sum over its boundary particles of f_c, and sum (x_c - X) x f_c.
  std::vector<int> sphere;
  std::vector<FluidBody> bodies;
  std::vector<Vec3> body_force, body_torque;
  bool is_wall(std::size_t i) const { return !wall.empty() && wall[i] >= 0; }
  bool is_sphere(std::size_t i) const { return !sphere.empty() && sphere[i] >= 0; }
  bool is_rigid(std::size_t i) const { return is_wall(i) || is_sphere(i); }
};

// Wall seconds (steady_clock) spent so far in the parts of SphFluid::accelerations: the
// neighbour list check or rebuild (with the row partition), the density pass (with the EOS and
// the packing), the force pass (with the per-sphere sums).
struct FluidPassTimes {
  double neighbors = 0.0, density = 0.0, forces = 0.0;
};

// The time-step limits of Morris, Fox & Zhu (1997): sound 0.25 h/c, viscous 0.125 rho h^2/eta,
// force 0.25 sqrt(h/|a|max) (+inf for no acceleration).
struct DtCriteria {
  double sound = 0.0, viscous = 0.0, force = 0.0;
  double min() const { return std::min(std::min(sound, viscous), force); }
};
// The criteria for smoothing length h, sound speed c, density rho, shear viscosity eta and the
// largest acceleration a_max.
inline DtCriteria dt_criteria_for(double h, double c, double rho, double eta, double a_max) {
  DtCriteria dt;
  dt.sound = 0.25 * h / c;
  dt.viscous = 0.125 * h * h * rho / eta;
  dt.force = a_max > 0.0 ? 0.25 * std::sqrt(h / a_max) : std::numeric_limits<double>::infinity();
  return dt;
}

template <class Kernel>
class SphFluid {
 public:
  SphFluid(const FluidParams& p, const Kernel& k, const Box& box, double dx);

  const Kernel& kernel() const { return k_; }
  const FluidParams& params() const { return p_; }

  // The positions of the neighbour list's last build, and the rebuild of that same list from
  // them (a restarted run continues with the list the checkpointed run had, so its pair sums
  // come in the same order).
  std::vector<Vec3> neighbor_build_positions() const { return nb_.build_positions(); }
  void restore_neighbors(const std::vector<Vec3>& build_positions);

  // Accelerations dv/dt of every particle at the state's positions and velocities (fills d, p).
  void accelerations(FluidState& s, std::vector<Vec3>& acc);

  // The first half of accelerations(): the neighbour list check, the number densities and the
  // pressures (fills d, p). Returns whether the state has wall particles.
  bool densities(FluidState& s);

  // Seconds spent so far per part of accelerations() (FluidPassTimes).
  const FluidPassTimes& pass_times() const { return times_; }

 private:
  // The second half: pressure + viscous forces, then the accelerations in the caller's order.
  void forces(FluidState& s, std::vector<Vec3>& acc, bool walls);

 public:
  // The step limits from the last accelerations (see DtCriteria).
  DtCriteria dt_criteria(double c, double rho, const std::vector<Vec3>& acc) const;

  // Largest stable step: the smallest of the sound, viscous and force criteria.
  double stable_dt(double c, double rho, const std::vector<Vec3>& acc) const {
    return dt_criteria(c, rho, acc).min();
  }

  // One velocity-Verlet step; `acc` holds the accelerations at the current state on entry and
  // at the new state on return. Boundary particles of spheres are neither kicked nor moved:
  // a suspension places them between kick_drift() and accelerations() (physics.md 2.6).
  void step(FluidState& s, std::vector<Vec3>& acc, double dt);
  // First half: v += dt/2 a for fluid particles, walls at their speed; x += dt v (not spheres).
  void kick_drift(FluidState& s, const std::vector<Vec3>& acc, double dt) const;
  // Second half: v += dt/2 a for fluid particles.
  void kick(FluidState& s, const std::vector<Vec3>& acc, double dt) const;

  // Heap and object bytes held by the fluid (neighbour list, packed data, thread buffers).
  std::size_t memory_bytes() const;
  // Pairs in the neighbour list (within r_c + skin at the last build), and list builds so far.
  std::size_t listed_pairs() const { return nb_.pairs(); }
  std::size_t neighbor_builds() const { return nb_.builds(); }
  const FluidNeighbors& neighbors() const { return nb_; }
  // Whether the SIMD passes of fluid_pairs.hpp serve this kernel.
  bool simd_kernel() const { return fast_; }

 private:
  struct alignas(64) Packed {
    double y[3];
    double pd2;
    double v[3];
    double inv_d;
  };
  static_assert(sizeof(Packed) == 64, "Packed must be one cache line");

  FluidParams p_;
  sph_terms::SphereNoSlip sphere_bc_;  // from p_.model and dx
  Kernel k_;
  Box box_;
  FluidNeighbors nb_;
  bool fast_ = false;
  fluid_pairs::KernelCoeffs kc_;
  std::vector<Packed> pk_;                // slot order, plus the dummy at n
  std::vector<std::vector<double>> buf_;  // per thread: 4 (n + 1) doubles
  std::vector<std::int32_t> type_;        // per slot: -1 fluid, 0 / 1 wall side, 2 + sphere
  // The row groups (kPairGroups of them, in this order) of the force pass with rigid particles
  // (kNoPair: rigid pairs without force whose distance may change, as the two walls' particles;
  // kOneBody: pairs within one rigid body, one sphere or one wall, whose distance does not)
  enum PairGroup {
    kFluidFluid,
    kFluidWall,
    kFluidSphere,
    kRigidRigid,
    kNoPair,
    kOneBody,
    kPairGroups
  };
  std::vector<std::int32_t> grouped_type_;  // type_ when the rows were grouped
  std::vector<std::int64_t> group_end_;     // group_end_[g n + s]: end of group g in row s
  bool grouped_ = false;                    // group_end_ matches the list and grouped_type_
  std::vector<double> one_body_d_;          // per slot: one_body_density()
  std::vector<double> body_pk_;             // per sphere: V, a, W, 0 (fluid_pairs::SphereBc)
  std::vector<double> body_off_;            // per slot (and the dummy): x_c - X, 0
  std::vector<double> tq_simd_;             // per thread and sphere: the SIMD pass's torque
  std::vector<std::uint32_t> live_chunk_;   // per row: its first live mask (fluid_pairs::Rows)
  std::vector<std::uint8_t> live_;          // the rows' live masks, written by the density pass
  bool live_ready_ = false;                 // live_chunk_ matches the list
  FluidPassTimes times_;
  const std::vector<FluidBody>* bodies_ = nullptr;  // the state's spheres during a force pass
  std::vector<Vec3> tq_;                            // per thread and sphere: torque
  std::vector<int> part_;                           // first row of each thread
  std::vector<Vec3> wf_;                            // per-thread wall forces
  int team_ = 1;

  // The SIMD passes evaluate the built-in kernels' formulas inline; checked against the kernel
  // object at a few radii, so a kernel with other constants falls back to the scalar loop.
  void init_fast_kernel();
  double scalar_w(double r) const;

  void prepare(std::size_t n);

  fluid_pairs::Rows pair_rows();

  // Rows [lo, hi) of thread t of nt: contiguous, split at equal shares of the pair count.
  std::pair<int, int> row_range(int t, int nt) const;

  // Scalar density pass (kernels without a SIMD form), same contract as fluid_pairs.
  void density_rows_scalar(int lo, int hi, double* b) const;

  // Scalar force pass over whole rows, for kernels without a SIMD form: every kind of pair
  // (fluid-wall pairs with the mirrored pressure and density and the extrapolated velocity,
  // fluid-sphere pairs with the sphere no-slip, rigid pairs; wall-wall pairs and pairs within a
  // sphere skipped).
  void force_rows_scalar(int lo, int hi, double* b, bool walls,
                         const sph_terms::ViscousCoefficients& vc, Vec3& wf0, Vec3& wf1,
                         Vec3* torq) const;
  // The kind of pair (kFluidFluid ... kNoPair) of two slots of types a and c (type_); rigid
  // pairs as the scalar loop decides.
  int pair_group(int a, int c) const {
    if (a < 0 && c < 0) return kFluidFluid;
    if ((a < 0) != (c < 0)) return (a >= 2 || c >= 2) ? kFluidSphere : kFluidWall;
    if (a == c) return kOneBody;
    if ((a < 2 && c < 2) || !p_.model.sphere_sph_pairs) return kNoPair;
    return kRigidRigid;
  }
  // pair_group(a, c) for the three classes of c (fluid, wall, sphere: type < 0, 0 or 1, >= 2)
  // when c differs from a.
  struct PairGroupTable {
    std::uint8_t group[3];
  };
  PairGroupTable pair_group_table(int a) const {
    const int fluid = -1, wall = a == 0 ? 1 : 0, sphere = a == 2 ? 3 : 2;  // of another type
    return {{static_cast<std::uint8_t>(pair_group(a, fluid)),
             static_cast<std::uint8_t>(pair_group(a, wall)),
             static_cast<std::uint8_t>(pair_group(a, sphere))}};
  }
  // The number density of each slot from its kOneBody pairs, at the build's positions (constant
  // under the bodies' rigid motion, so the density pass takes it as it stands).
  void one_body_density();
};

}  // namespace sphlub
