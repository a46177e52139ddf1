// A weakly compressible SPH fluid in a periodic box (physics.md 2.2, 2.3, 2.6): density by
// number-density summation, the equation of state of sph_pressure.hpp, the symmetric pressure
// force and the viscous force of Espanol & Revenga (Phys. Rev. E 67, 026705 (2003)), 3D,
//   m dv_i/dt = sum_j [(p_i/d_i^2 + p_j/d_j^2) F_ij r_ij
//                      - a F_ij/(d_i d_j) v_ij - b F_ij/(d_i d_j) e_ij (e_ij . v_ij)] + m g,
//   a = 5 eta/3 - zeta,  b = 5 (zeta + eta/3),
// integrated by velocity Verlet (the forces at the new positions use the half-step velocities).
// Optionally (FluidParams::viscous) the viscous term of Morris, Fox & Zhu (J. Comput. Phys. 136,
// 214 (1997)):
//   dv_i/dt = sum_j m_j (mu_i + mu_j) r_ij . grad_i W_ij / (rho_i rho_j r_ij^2) v_ij.
// With grad_i W_ij = W'(r) r_ij / r = -F_ij r_ij, r_ij . grad_i W_ij = -F_ij r_ij^2; with equal
// masses m, rho = m d and a constant mu = eta this is
//   dv_i/dt = -sum_j m 2 eta F_ij / (m^2 d_i d_j) v_ij,  i.e.  m dv_i/dt = -sum_j 2 eta F_ij/(d_i
//   d_j) v_ij,
// the Espanol-Revenga expression with a = 2 eta, b = 0 (the bulk viscosity zeta is not used).
// Walls (FluidParams::walls): see FluidParams. Validated by the decaying Taylor-Green vortex and
// the channel flows (validation/cases_sph.cpp). Units: any consistent set.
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
// loop with the same formulas. In a state with rigid (wall or sphere boundary) particles, each
// row of a fluid particle is partitioned after a list build so that its fluid neighbours come
// first (FluidNeighbors::partition_rows): the force pass takes that part in SIMD and the rest
// (fluid-rigid pairs, and the rows of rigid particles) in the scalar loop that knows the
// boundary conditions. The density pass takes whole rows in any case.
#pragma once
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <type_traits>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "core/box.hpp"
#include "core/constants.hpp"
#include "core/types.hpp"
#include "kernels/kernels.hpp"
#include "neighbor/fluid_neighbors.hpp"
#include "neighbor/verlet_list.hpp"
#include "sph/fluid_pairs.hpp"
#include "sph/sph_pressure.hpp"

namespace sphlub {

enum class ViscousForm { kEspanolRevenga, kMorris };

struct FluidParams {
  double mass = 1.0;  // per particle
  EquationOfState eos;
  double eta = 1.0;                // shear viscosity
  double zeta = 0.0;               // bulk viscosity (Espanol-Revenga form only)
  Vec3 body_force = Vec3::Zero();  // acceleration g
  double skin_over_dx = 0.3;
  // Plane walls normal to z at z = wall_z[0] (moving at -wall_speed e_x) and wall_z[1] (+e_x),
  // represented by wall particles beyond them (FluidState::wall); no-slip by Morris's velocity
  // extrapolation (Morris, Fox & Zhu 1997): a fluid particle a sees wall particle B with
  // v_aB = beta (v_a - v_wall), beta = min(beta_max, 1 + s_B / s_a) (s = distance to the plane),
  // and B's pressure and density mirrored from a.
  bool walls = false;
  double wall_z[2] = {0.0, 0.0};
  double wall_speed = 0.0;
  double beta_max = 1.5;
  // a cap on spheres (MCF's is 1.5: mcf_colloid_dist_ratio_max 0.5); the default is the
  // scene's (FluidSceneParams): no cap, with the floor below set by the scene to dx/2
  double sphere_beta_max = std::numeric_limits<double>::infinity();
  // floor of the fluid particle's distance d_fs to the sphere surface in beta = 1 + d_cs/d_fs
  // (0: none): bounds beta by 1 + shell/floor without the slip of the cap (ARCHITECTURE.md)
  double sphere_dfs_floor = 0.0;
  // Sphere extrapolation (FluidState): true (default) = of the deviation from the sphere's
  // local rigid-body motion u_r, v_fc = beta (v_f - u_r(x_f)) + W x r_fc, with the sphere's
  // torque from the deviation part; false = MCF's, relative to the surface velocity at the
  // fluid particle's projection, v_fc = beta (v_f - v_s). The two agree for translation
  // (ARCHITECTURE.md "sphere torque").
  bool sphere_rigid_extrapolation = true;
  // Boundary particles of different spheres, and of a sphere and a wall, interact as fluid
  // particles (MCF pp_interact_cc / pp_interact_cw = T); false: they do not interact at all.
  bool rigid_pairs = true;
  ViscousForm viscous = ViscousForm::kEspanolRevenga;
};

// A rigid sphere as the fluid sees it: centre, velocity, angular velocity, radius.
struct FluidBody {
  Vec3 x = Vec3::Zero(), v = Vec3::Zero(), w = Vec3::Zero();
  double a = 1.0;
  Vec3 surface_velocity(const Vec3& r) const { return v + w.cross(r); }  // at x + r
};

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
  // rigid velocities); those of one sphere never. body_force / body_torque: the SPH force on each
  // sphere, sum over its boundary particles of f_c, and sum (x_c - X) x f_c.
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

namespace fluid_detail {
#ifdef _OPENMP
inline int thread_id() {
  return omp_get_thread_num();
}
inline int team_size() {
  return omp_get_num_threads();
}
inline int max_threads() {
  return omp_get_max_threads();
}
#else
inline int thread_id() {
  return 0;
}
inline int team_size() {
  return 1;
}
inline int max_threads() {
  return 1;
}
#endif
}  // namespace fluid_detail

template <class Kernel>
class SphFluid {
 public:
  SphFluid(const FluidParams& p, const Kernel& k, const Box& box, double dx)
      : p_(p), k_(k), box_(box), nb_(k.support(), p.skin_over_dx * dx) {
    init_fast_kernel();
  }

  const Kernel& kernel() const { return k_; }
  const FluidParams& params() const { return p_; }

  // The positions of the neighbour list's last build, and the rebuild of that same list from
  // them (a restarted run continues with the list the checkpointed run had, so its pair sums
  // come in the same order).
  std::vector<Vec3> neighbor_build_positions() const { return nb_.build_positions(); }
  void restore_neighbors(const std::vector<Vec3>& build_positions) {
    prepare(build_positions.size());
    nb_.update(box_, build_positions, pk_[0].y, 8, true);
    split_ready_ = false;
  }

  // Accelerations dv/dt of every particle at the state's positions and velocities (fills d, p).
  void accelerations(FluidState& s, std::vector<Vec3>& acc) {
    const bool walls = densities(s);
    forces(s, acc, walls);
  }

  // The first half of accelerations(): the neighbour list check, the number densities and the
  // pressures (fills d, p). Returns whether the state has wall particles.
  bool densities(FluidState& s) {
    const std::size_t n = s.x.size();
    if (s.v.size() != n || (!s.wall.empty() && s.wall.size() != n) ||
        (!s.sphere.empty() && s.sphere.size() != n)) {
      throw std::invalid_argument(
          "SphFluid: x, v (and wall, sphere, if given) must have equal sizes");
    }
    using clock = std::chrono::steady_clock;
    const clock::time_point t0 = clock::now();
    prepare(n);
    if (nb_.update(box_, s.x, pk_[0].y, 8)) split_ready_ = false;
    const std::vector<std::int32_t>& order = nb_.order();
    const int ni = static_cast<int>(n);

    // particle kinds in slot order: -1 fluid, 0 / 1 wall side, 2 + k boundary of sphere k (only
    // a state with rigid particles takes the scalar pair loop that knows them)
    bool walls = false;
    if (!s.wall.empty() || !s.sphere.empty()) {
      type_.resize(n);
      if (fluid_slot_.size() != n) {
        fluid_slot_.assign(n, 0);
        split_ready_ = false;
      }
      for (std::size_t q = 0; q < n; ++q) {
        const int i = order[q];
        type_[q] = s.is_sphere(i) ? 2 + s.sphere[i] : (s.is_wall(i) ? s.wall[i] : -1);
        walls = walls || type_[q] >= 0;
        const std::uint8_t f = type_[q] < 0;
        if (fluid_slot_[q] != f) split_ready_ = false;
        fluid_slot_[q] = f;
      }
    }
    // the fluid-fluid part of each row first, for the SIMD force pass: redone after every list
    // build and whenever a slot's kind changed
    if (walls && fast_ && !split_ready_) {
      nb_.partition_rows(fluid_slot_.data(), split_);
      split_ready_ = true;
    }
    const clock::time_point t1 = clock::now();
    times_.neighbors += std::chrono::duration<double>(t1 - t0).count();
    s.d.resize(n);
    s.p.resize(n);
    const fluid_pairs::Rows rows = pair_rows();
    const double w0 = k_.w(0.0);

    // pass 1: number density; then EOS and the packed p/d^2, 1/d, v
#pragma omp parallel
    {
      const int t = fluid_detail::thread_id(), nt = fluid_detail::team_size();
      const auto [lo, hi] = row_range(t, nt);
      part_[t] = lo;
      if (t == 0) team_ = nt;
      double* b = buf_[t].data();
      std::fill(b + lo, b + ni + 1, 0.0);
      if (fast_) {
        fluid_pairs::density_rows(rows, kc_, lo, hi, b);
      } else {
        density_rows_scalar(lo, hi, b);
      }
#pragma omp barrier
#pragma omp for schedule(static)
      for (int q = 0; q < ni; ++q) {
        double d = w0;
        for (int u = 0; u < nt; ++u)
          if (q >= part_[u]) d += buf_[u][q];
        const int i = order[q];
        const double pr = p_.eos.pressure(p_.mass * d), inv_d = 1.0 / d;
        s.d[i] = d;
        s.p[i] = pr;
        Packed& P = pk_[q];
        P.pd2 = pr * inv_d * inv_d;
        P.inv_d = inv_d;
        P.v[0] = s.v[i][0];
        P.v[1] = s.v[i][1];
        P.v[2] = s.v[i][2];
      }
    }

    times_.density += std::chrono::duration<double>(clock::now() - t1).count();
    return walls;
  }

  // Seconds spent so far per part of accelerations() (FluidPassTimes).
  const FluidPassTimes& pass_times() const {
    return times_;
  }

 private:
  // The second half: pressure + viscous forces, then the accelerations in the caller's order.
  void forces(FluidState& s, std::vector<Vec3>& acc, bool walls) {
    using clock = std::chrono::steady_clock;
    const clock::time_point t0 = clock::now();
    const std::size_t n = s.x.size();
    bodies_ = &s.bodies;
    const std::size_t nbody = s.bodies.size();
    tq_.assign(static_cast<std::size_t>(fluid_detail::max_threads()) * nbody, Vec3::Zero());
    const int ni = static_cast<int>(n);
    const std::vector<std::int32_t>& order = nb_.order();
    fluid_pairs::Rows rows = pair_rows();
    // with rigid particles: SIMD up to each row's split, the scalar loop from there
    const bool split = fast_ && walls;
    if (split) rows.ends = split_.data();
    acc.resize(n);
    const double a_coef =
        p_.viscous == ViscousForm::kMorris ? 2.0 * p_.eta : 5.0 * p_.eta / 3.0 - p_.zeta;
    const double b_coef = p_.viscous == ViscousForm::kMorris ? 0.0 : 5.0 * (p_.zeta + p_.eta / 3.0);
    const double inv_m = 1.0 / p_.mass;
#pragma omp parallel
    {
      const int t = fluid_detail::thread_id(), nt = fluid_detail::team_size();
      const auto [lo, hi] = row_range(t, nt);
      part_[t] = lo;
      if (t == 0) team_ = nt;
      double* b = buf_[t].data();
      std::fill(b + 4 * static_cast<std::size_t>(lo), b + 4 * (n + 1), 0.0);
      wf_[2 * t] = wf_[2 * t + 1] = Vec3::Zero();
      Vec3* torq = tq_.data() + static_cast<std::size_t>(t) * nbody;
      if (fast_) fluid_pairs::force_rows(rows, kc_, a_coef, b_coef, lo, hi, b);
      if (!fast_ || walls) {
        force_rows_scalar(lo, hi, split ? split_.data() : nullptr, b, walls, a_coef, b_coef,
                          wf_[2 * t], wf_[2 * t + 1], torq);
      }
#pragma omp barrier
#pragma omp for schedule(static)
      for (int q = 0; q < ni; ++q) {
        double f[3] = {0.0, 0.0, 0.0};
        for (int u = 0; u < nt; ++u)
          if (q >= part_[u]) {
            const double* bu = buf_[u].data() + 4 * static_cast<std::size_t>(q);
            f[0] += bu[0];
            f[1] += bu[1];
            f[2] += bu[2];
          }
        const int i = order[q];
        // rigid particles: zero acceleration; a sphere's boundary particles keep their force
        // in acc until it is summed per sphere below
        acc[i] = (walls && type_[q] >= 2)   ? Vec3(f[0], f[1], f[2])
                 : (walls && type_[q] >= 0) ? Vec3::Zero()
                                            : Vec3(Vec3(f[0], f[1], f[2]) * inv_m + p_.body_force);
      }
    }
    if (!s.sphere.empty()) {  // per-sphere sums in slot order (any thread count: same order)
      s.body_force.assign(s.bodies.size(), Vec3::Zero());
      s.body_torque.assign(s.bodies.size(), Vec3::Zero());
      for (int q = 0; q < ni; ++q) {
        if (type_[q] < 2) continue;
        const int i = order[q], k = type_[q] - 2;
        s.body_force[k] += acc[i];
        acc[i] = Vec3::Zero();
      }
      for (int u = 0; u < team_; ++u)  // thread order
        for (std::size_t k = 0; k < s.bodies.size(); ++k)
          s.body_torque[k] += tq_[static_cast<std::size_t>(u) * s.bodies.size() + k];
    }
    s.wall_force[0] = s.wall_force[1] = Vec3::Zero();
    for (int u = 0; u < team_; ++u) {  // thread order
      s.wall_force[0] += wf_[2 * u];
      s.wall_force[1] += wf_[2 * u + 1];
    }
    times_.forces += std::chrono::duration<double>(clock::now() - t0).count();
  }

 public:
  // The step limits from the last accelerations (see DtCriteria).
  DtCriteria dt_criteria(double c, double rho, const std::vector<Vec3>& acc) const {
    const double h = k_.h();
    double amax = 0.0;
    for (const Vec3& a : acc) amax = std::max(amax, a.norm());
    DtCriteria dt;
    dt.sound = 0.25 * h / c;
    dt.viscous = 0.125 * h * h * rho / p_.eta;
    dt.force = amax > 0.0 ? 0.25 * std::sqrt(h / amax) : std::numeric_limits<double>::infinity();
    return dt;
  }

  // Largest stable step: the smallest of the sound, viscous and force criteria.
  double stable_dt(double c, double rho, const std::vector<Vec3>& acc) const {
    return dt_criteria(c, rho, acc).min();
  }

  // One velocity-Verlet step; `acc` holds the accelerations at the current state on entry and
  // at the new state on return. Boundary particles of spheres are neither kicked nor moved:
  // a suspension places them between kick_drift() and accelerations() (physics.md 2.6).
  void step(FluidState& s, std::vector<Vec3>& acc, double dt) {
    kick_drift(s, acc, dt);
    accelerations(s, acc);
    kick(s, acc, dt);
  }
  // First half: v += dt/2 a for fluid particles, walls at their speed; x += dt v (not spheres).
  void kick_drift(FluidState& s, const std::vector<Vec3>& acc, double dt) const {
    const long n = static_cast<long>(s.x.size());
#pragma omp parallel for schedule(static)
    for (long i = 0; i < n; ++i) {
      if (s.is_sphere(i)) continue;
      if (s.is_wall(i)) {  // wall particles move rigidly with their wall
        s.v[i] = Vec3(s.wall[i] == 0 ? -p_.wall_speed : p_.wall_speed, 0.0, 0.0);
      } else {
        s.v[i] += 0.5 * dt * acc[i];
      }
      s.x[i] = box_.wrap(s.x[i] + dt * s.v[i]);
    }
  }
  // Second half: v += dt/2 a for fluid particles.
  void kick(FluidState& s, const std::vector<Vec3>& acc, double dt) const {
    const long n = static_cast<long>(s.x.size());
#pragma omp parallel for schedule(static)
    for (long i = 0; i < n; ++i)
      if (!s.is_rigid(i)) s.v[i] += 0.5 * dt * acc[i];
  }

  // Heap and object bytes held by the fluid (neighbour list, packed data, thread buffers).
  std::size_t memory_bytes() const {
    std::size_t b = sizeof(*this) + nb_.memory_bytes() + pk_.capacity() * sizeof(Packed) +
                    type_.capacity() * sizeof(std::int32_t) + part_.capacity() * sizeof(int) +
                    split_.capacity() * sizeof(std::int64_t) + fluid_slot_.capacity() +
                    wf_.capacity() * sizeof(Vec3) + buf_.capacity() * sizeof(std::vector<double>);
    for (const auto& v : buf_) b += v.capacity() * sizeof(double);
    return b;
  }
  // Pairs in the neighbour list (within r_c + skin at the last build), and list builds so far.
  std::size_t listed_pairs() const {
    return nb_.pairs();
  }
  std::size_t neighbor_builds() const {
    return nb_.builds();
  }
  const FluidNeighbors& neighbors() const {
    return nb_;
  }
  // Whether the SIMD passes of fluid_pairs.hpp serve this kernel.
  bool simd_kernel() const {
    return fast_;
  }

 private:
  struct alignas(64) Packed {
    double y[3];
    double pd2;
    double v[3];
    double inv_d;
  };
  static_assert(sizeof(Packed) == 64, "Packed must be one cache line");

  FluidParams p_;
  Kernel k_;
  Box box_;
  FluidNeighbors nb_;
  bool fast_ = false;
  fluid_pairs::KernelCoeffs kc_;
  std::vector<Packed> pk_;                // slot order, plus the dummy at n
  std::vector<std::vector<double>> buf_;  // per thread: 4 (n + 1) doubles
  std::vector<std::int32_t> type_;        // per slot: -1 fluid, 0 / 1 wall side, 2 + sphere
  std::vector<std::uint8_t> fluid_slot_;  // per slot: 1 fluid (the kinds of the last state)
  std::vector<std::int64_t> split_;       // per row: end of its fluid-fluid part
  bool split_ready_ = false;              // split_ matches the list and fluid_slot_
  FluidPassTimes times_;
  const std::vector<FluidBody>* bodies_ = nullptr;  // the state's spheres during a force pass
  std::vector<Vec3> tq_;                            // per thread and sphere: torque
  std::vector<int> part_;                           // first row of each thread
  std::vector<Vec3> wf_;                            // per-thread wall forces
  int team_ = 1;

  // The SIMD passes evaluate the built-in kernels' formulas inline; checked against the kernel
  // object at a few radii, so a kernel with other constants falls back to the scalar loop.
  void init_fast_kernel() {
    const double h = k_.h();
    if constexpr (std::is_same_v<Kernel, QuinticSpline>) {
      kc_.kind = fluid_pairs::KernelKind::kQuintic;
      kc_.c = 1.0 / (120.0 * kPi * h * h * h);
      kc_.f0 = 120.0 * kc_.c / (h * h);
      fast_ = true;
    } else if constexpr (std::is_same_v<Kernel, WendlandC2>) {
      kc_.kind = fluid_pairs::KernelKind::kWendlandC2;
      kc_.c = 21.0 / (16.0 * kPi * h * h * h);
      kc_.f0 = 5.0 * kc_.c / (h * h);
      fast_ = true;
    }
    kc_.h = h;
    kc_.inv_h = 1.0 / h;
    if (!fast_) return;
    for (double q : {0.0, 0.4, 1.3, 2.7}) {
      const double r = std::min(q, 0.99 * Kernel::kSupportInH) * h;
      if (std::abs(scalar_w(r) - k_.w(r)) > 1e-12 * k_.w(0.0)) fast_ = false;
    }
  }
  double scalar_w(double r) const {
    const double q = r * kc_.inv_h;
    if (kc_.kind == fluid_pairs::KernelKind::kQuintic) {
      const double t3 = std::max(3.0 - q, 0.0), t2 = std::max(2.0 - q, 0.0),
                   t1 = std::max(1.0 - q, 0.0);
      return kc_.c * (std::pow(t3, 5) - 6.0 * std::pow(t2, 5) + 15.0 * std::pow(t1, 5));
    }
    const double t = std::max(1.0 - 0.5 * q, 0.0);
    return kc_.c * std::pow(t, 4) * (1.0 + 2.0 * q);
  }

  void prepare(std::size_t n) {
    if (pk_.size() != n + 1) {
      pk_.assign(n + 1, Packed{{0.0, 0.0, 0.0}, 0.0, {0.0, 0.0, 0.0}, 0.0});
      // the dummy that pads the rows' last SIMD chunk: out of range of everything
      pk_[n].y[0] = pk_[n].y[1] = pk_[n].y[2] = 1e30;
    }
    const int nt = fluid_detail::max_threads();
    if (static_cast<int>(buf_.size()) < nt) buf_.resize(nt);
    for (auto& v : buf_)
      if (v.size() != 4 * (n + 1)) v.assign(4 * (n + 1), 0.0);
    part_.resize(nt + 1);
    wf_.resize(2 * static_cast<std::size_t>(nt));
  }

  fluid_pairs::Rows pair_rows() const {
    fluid_pairs::Rows r;
    r.offsets = nb_.offsets().data();
    r.entries = nb_.entries().data();
    r.shifts = nb_.shifts();
    r.pk = pk_[0].y;
    r.dummy = static_cast<std::int32_t>(nb_.size());
    return r;
  }

  // Rows [lo, hi) of thread t of nt: contiguous, split at equal shares of the pair count.
  std::pair<int, int> row_range(int t, int nt) const {
    const std::vector<std::int64_t>& off = nb_.offsets();
    const int n = static_cast<int>(nb_.size());
    auto first_row = [&](int u) {
      if (u <= 0) return 0;
      if (u >= nt) return n;
      const std::int64_t target = off[n] / nt * u + (off[n] % nt) * u / nt;
      return static_cast<int>(std::lower_bound(off.begin(), off.begin() + n, target) - off.begin());
    };
    return {first_row(t), first_row(t + 1)};
  }

  // Scalar density pass (kernels without a SIMD form), same contract as fluid_pairs.
  void density_rows_scalar(int lo, int hi, double* b) const {
    const double rc2 = k_.support() * k_.support();
    const auto& off = nb_.offsets();
    const auto& ent = nb_.entries();
    const double* sh = nb_.shifts();
    for (int q = lo; q < hi; ++q) {
      const Packed& P = pk_[q];
      double sum = 0.0;
      for (std::int64_t k = off[q]; k < off[q + 1]; ++k) {
        const int t = FluidNeighbors::slot(ent[k]);
        const double* st = sh + 4 * FluidNeighbors::code(ent[k]);
        const double* yt = pk_[t].y;
        const double dx = P.y[0] - (yt[0] - st[0]), dy = P.y[1] - (yt[1] - st[1]),
                     dz = P.y[2] - (yt[2] - st[2]);
        const double r2 = dx * dx + dy * dy + dz * dz;
        if (!(r2 < rc2)) continue;
        const double w = k_.w(std::sqrt(r2));
        sum += w;
        b[t] += w;
      }
      b[q] += sum;
    }
  }

  // Scalar force pass: other kernels, and states with rigid particles (fluid-wall pairs with the
  // mirrored pressure and density and the extrapolated velocity; wall-wall pairs skipped). Row q
  // from begin[q] on (the part after the SIMD pass's split), or whole with begin = nullptr.
  void force_rows_scalar(int lo, int hi, const std::int64_t* begin, double* b, bool walls,
                         double a_coef, double b_coef, Vec3& wf0, Vec3& wf1, Vec3* torq) const {
    const double rc2 = k_.support() * k_.support();
    const auto& off = nb_.offsets();
    const auto& ent = nb_.entries();
    const double* sh = nb_.shifts();
    Vec3* wf[2] = {&wf0, &wf1};
    for (int q = lo; q < hi; ++q) {
      const std::int64_t k0 = begin != nullptr ? begin[q] : off[q];
      if (k0 == off[q + 1]) continue;
      const Packed& P = pk_[q];
      const int tq = walls ? type_[q] : -1;
      const Vec3 yq(P.y[0], P.y[1], P.y[2]), vq(P.v[0], P.v[1], P.v[2]);
      Vec3 sum = Vec3::Zero();
      for (std::int64_t k = k0; k < off[q + 1]; ++k) {
        const int t = FluidNeighbors::slot(ent[k]);
        const int tt = walls ? type_[t] : -1;
        // rigid pairs: walls with walls and a sphere with itself never interact; different
        // spheres, and a sphere with a wall, as fluid particles (below)
        if (tq >= 0 && tt >= 0 && ((tq < 2 && tt < 2) || tq == tt || !p_.rigid_pairs)) continue;
        const Packed& T = pk_[t];
        const double* st = sh + 4 * FluidNeighbors::code(ent[k]);
        const Vec3 r = yq - Vec3(T.y[0] - st[0], T.y[1] - st[1], T.y[2] - st[2]);
        const double r2 = r.squaredNorm();
        if (!(r2 < rc2) || r2 == 0.0) continue;
        const double fk = k_.f(std::sqrt(r2));
        if ((tq < 0) != (tt < 0) && (tq >= 2 || tt >= 2)) {
          // fluid particle f, boundary particle c of sphere k: Morris extrapolation with the
          // sphere's surface velocity, mirrored pressure and density (FluidState)
          const bool f_is_q = tq < 0;
          const Packed& F = f_is_q ? P : T;
          const Packed& C = f_is_q ? T : P;
          const FluidBody& body = (*bodies_)[(f_is_q ? tt : tq) - 2];
          const Vec3 rfc = f_is_q ? r : Vec3(-r);  // x_f - x_c
          const Vec3 yf(F.y[0], F.y[1], F.y[2]), vf(F.v[0], F.v[1], F.v[2]);
          const Vec3 xf = box_.min_image(yf - body.x);  // from the centre
          const double rf = xf.norm(), dfs = rf - body.a;
          Vec3 vfc;
          if (dfs > 0.0) {
            const Vec3 nrm = xf / rf;
            const Vec3 xc = xf - rfc;  // c from the centre
            const double dcs = body.a - xc.dot(nrm);
            const double beta =
                1.0 + std::min(std::max(dcs, 0.0) / std::max(dfs, p_.sphere_dfs_floor),
                               p_.sphere_beta_max - 1.0);
            if (p_.sphere_rigid_extrapolation) {
              // extrapolate the deviation from the rigid-body motion u_r(x) = V + W x (x - X):
              // v_c = u_r(x_c) - corr (v_f - u_r(x_f)), so v_fc = beta (v_f - u_r(x_f)) + W x r_fc
              vfc = beta * (vf - body.surface_velocity(xf)) + body.w.cross(rfc);
            } else {
              vfc = beta * (vf - body.surface_velocity(body.a * nrm));
            }
          } else {
            vfc = vf - Vec3(C.v[0], C.v[1], C.v[2]);
          }
          const double w = fk * F.inv_d * F.inv_d;
          const Vec3 f =
              2.0 * F.pd2 * fk * rfc - w * (a_coef * vfc + (b_coef * rfc.dot(vfc) / r2) * rfc);
          // the pair's momentum crosses the surface at x_s = X + a n: its torque on the sphere
          // is a n x (-f) (not (x_c - X) x (-f): SPH viscous pair forces are not central, and
          // with r_c ~ a the boundary particles' lever arms would miss ~40 % of a spinning
          // sphere's torque; ARCHITECTURE.md "sphere torque")
          const Vec3 arm = dfs > 0.0 ? Vec3((body.a / rf) * xf) : Vec3(xf - rfc);
          if (p_.sphere_rigid_extrapolation && dfs > 0.0) {
            // the torque from the deviation part only: the rigid-rotation part W x r_fc of
            // v_fc carries no stress (a co-rotating fluid exerts none), but pair by pair it is
            // not central, and summed over the boundary half of a fluid particle's support it
            // would give a spinning sphere a spurious torque of O(1) (0.57 of 8 pi eta a^3 W
            // instead of 0.98 at a/dx = 4, no cap; ARCHITECTURE.md "sphere torque")
            const Vec3 wr = body.w.cross(rfc);
            const Vec3 f_rigid = -w * (a_coef * wr + (b_coef * rfc.dot(wr) / r2) * rfc);
            torq[(f_is_q ? tt : tq) - 2] -= arm.cross(f - f_rigid);
          } else {
            torq[(f_is_q ? tt : tq) - 2] -= arm.cross(f);
          }
          // f acts on the fluid particle, -f on the boundary particle
          if (f_is_q) {
            sum += f;
            double* bt = b + 4 * static_cast<std::size_t>(t);
            bt[0] -= f[0];
            bt[1] -= f[1];
            bt[2] -= f[2];
          } else {
            sum -= f;
            double* bt = b + 4 * static_cast<std::size_t>(t);
            bt[0] += f[0];
            bt[1] += f[1];
            bt[2] += f[2];
          }
          continue;
        }
        if ((tq < 0) != (tt < 0)) {
          // fluid particle a, wall particle B: mirrored pressure and density, extrapolated
          // velocity (Morris, Fox & Zhu 1997)
          const bool a_is_q = tq < 0;
          const Packed& A = a_is_q ? P : T;
          const Packed& B = a_is_q ? T : P;
          const int side = a_is_q ? tt : tq;
          const Vec3 rab = a_is_q ? r : Vec3(-r);  // x_a - x_B
          const Vec3 vw(side == 0 ? -p_.wall_speed : p_.wall_speed, 0.0, 0.0);
          const double sa = std::abs(A.y[2] - p_.wall_z[side]);
          const double sB = std::abs(B.y[2] - p_.wall_z[side]);
          const double beta = std::min(p_.beta_max, 1.0 + sB / std::max(sa, 1e-12 * k_.h()));
          const Vec3 vab = beta * (Vec3(A.v[0], A.v[1], A.v[2]) - vw);
          const double w = fk * A.inv_d * A.inv_d;
          const Vec3 f =
              2.0 * A.pd2 * fk * rab - w * (a_coef * vab + (b_coef * rab.dot(vab) / r2) * rab);
          if (a_is_q) {
            sum += f;
          } else {
            double* bt = b + 4 * static_cast<std::size_t>(t);
            bt[0] += f[0];
            bt[1] += f[1];
            bt[2] += f[2];
          }
          *wf[side] -= f;
          continue;
        }
        const Vec3 v = vq - Vec3(T.v[0], T.v[1], T.v[2]);
        const double w = fk * P.inv_d * T.inv_d;
        const Vec3 f = (P.pd2 + T.pd2) * fk * r - w * (a_coef * v + (b_coef * r.dot(v) / r2) * r);
        sum += f;
        double* bt = b + 4 * static_cast<std::size_t>(t);
        bt[0] -= f[0];
        bt[1] -= f[1];
        bt[2] -= f[2];
        // a sphere's boundary particle with a wall particle: the wall takes its share
        if (tq == 0 || tq == 1) *wf[tq] += f;
        if (tt == 0 || tt == 1) *wf[tt] -= f;
        // boundary particles of two spheres, or of a sphere and a wall: torques about the
        // centres at the particles
        if (tq >= 2) torq[tq - 2] += box_.min_image(yq - (*bodies_)[tq - 2].x).cross(f);
        if (tt >= 2)
          torq[tt - 2] -=
              box_.min_image(Vec3(T.y[0], T.y[1], T.y[2]) - (*bodies_)[tt - 2].x).cross(f);
      }
      double* bq = b + 4 * static_cast<std::size_t>(q);
      bq[0] += sum[0];
      bq[1] += sum[1];
      bq[2] += sum[2];
    }
  }
};

}  // namespace sphlub
