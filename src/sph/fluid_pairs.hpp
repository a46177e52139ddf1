// The fluid's pair passes over the cell-sorted CSR half list (neighbor/fluid_neighbors.hpp), in
// explicit SIMD for the two built-in kernels (fluid_pairs.cpp): W pairs of one row at a time
// (W = 2 with SSE2, 4 with AVX2, 8 with AVX-512, the widest the CPU has, picked once at run
// time), the neighbours' data gathered as whole 32-byte rows and transposed. Used by SphFluid
// (fluid.hpp); other kernels take the scalar path there.
//
// Packed particle data, 8 doubles per slot s (slot order of FluidNeighbors), 64-byte aligned:
//   pk[8 s + 0..2] = position y,  [3] = p/d^2,  [4..6] = velocity,  [7] = 1/d.
// Slot n (one past the last particle) is a dummy far away (position 1e30, the rest 0) that pads
// the last chunk of a row; its buffer entries receive zeros and are ignored.
//
// A pass over rows [s_begin, s_end) adds to `buf`: for each listed pair (s, t), t > s, of row s
// up to its end (Rows::ends[s], or the whole row without ends), the pair term to t's entry and the
// row's sum to s's entry after the row (so a thread that owns the rows [s_begin, s_end) writes only
// entries >= s_begin, in a fixed order).
//   density: buf[t] += W(r_st), buf[s] += sum_t W(r_st)   (self term not included)
//   force:   buf[4 t + k] -= f_k, buf[4 s + k] += sum_t f_k with the pair force of fluid.hpp,
//            f = [(p_s/d_s^2 + p_t/d_t^2) F - w b (r.v)/r^2] r - w a v,  w = F/(d_s d_t),
//            r = y_s - y_t (+ image), v = v_s - v_t, F = -W'(r)/r; Espanol-Revenga with
//            a = 5 eta/3 - zeta, b = 5 (zeta + eta/3), Morris with a = 2 eta, b = 0.
#pragma once
#include <cstdint>

namespace sphlub::fluid_pairs {

enum class KernelKind { kQuintic, kWendlandC2 };

struct KernelCoeffs {
  KernelKind kind = KernelKind::kQuintic;
  double h = 1.0, inv_h = 1.0;
  double c = 0.0;   // the kernel's normalisation (quintic 1/(120 pi h^3), Wendland 21/(16 pi h^3))
  double f0 = 0.0;  // F(0) (quintic: used below q = 1e-8, as QuinticSpline::f)
  double support = 0.0;  // r_c: W and F vanish from here on
};

struct Rows {
  const std::int64_t* offsets = nullptr;
  const std::uint32_t* entries = nullptr;
  const double* shifts = nullptr;  // FluidNeighbors::shifts()
  const double* pk = nullptr;
  std::int32_t dummy = 0;  // slot of the dummy (= number of particles)
  // Optional part of each row that the pass takes, entries [begins[s], ends[s]) (groups of a
  // FluidNeighbors::group_rows); nullptr: from offsets[s], up to offsets[s + 1].
  const std::int64_t* begins = nullptr;
  const std::int64_t* ends = nullptr;
  // Optional live masks: the density pass writes, for chunk j of row s (its entries kW j ... kW j
  // + kW - 1, counted from offsets[s]), the byte live[live_chunk[s] + j] with bit l set for
  // the entries closer than the support; the force passes then take only those (the pairs of
  // the skin exert nothing). live_chunk[s + 1] - live_chunk[s] = ceil(row length / kW), kW =
  // simd_lanes(). nullptr: every entry, and no masks written.
  const std::uint32_t* live_chunk = nullptr;
  std::uint8_t* live = nullptr;
};

void density_rows(const Rows& rows, const KernelCoeffs& k, int s_begin, int s_end, double* buf);
void force_rows(const Rows& rows, const KernelCoeffs& k, double a, double b, int s_begin, int s_end,
                double* buf4);

// The pairs of a fluid particle and a rigid particle, with the boundary conditions of
// sph/boundary_terms.hpp written out lane by lane. `kind` per slot: -1 fluid, 0 / 1 wall side,
// 2 + k boundary particle of sphere k (the dummy's entry is not read). The rows' parts taken hold
// only such pairs: in a fluid particle's row rigid neighbours, in a rigid particle's row fluid
// neighbours. Force on the fluid particle f, -f on the rigid one (as the scalar loop:
// buf4[4 t + k] -= f_k for t the second particle of the pair, the row's sum to its own entry).
//
// Walls (Morris, Fox & Zhu 1997): the wall particle carries the fluid particle's pressure and
// density and the velocity that makes v = beta (v_f - v_wall), beta = min(beta_max, 1 + s_B /
// max(s_f, floor)), s the distances to the wall plane; -f is added to wall[3 side + k] (the
// force of the pass on each wall).
struct WallBc {
  double z[2] = {0.0, 0.0};      // the planes of sides 0 and 1
  double speed[2] = {0.0, 0.0};  // their velocity along x
  double beta_max = 1.5, floor = 0.0;
};
void wall_rows(const Rows& rows, const KernelCoeffs& k, double a, double b,
               const std::int32_t* kind, const WallBc& bc, int s_begin, int s_end, double* buf4,
               double wall[6]);

// Spheres (physics.md 2.5, sph_terms::sphere_relative_velocity and sphere_torque): `body` holds
// 8 doubles per sphere k, (V, a, W, 0); `offset` 4 per slot, x_c - X of a boundary particle
// c from its sphere's centre (minimum image; other slots unread). The fluid particle from the
// centre is taken as x_f - X = r_fc + offset_c. The torque on sphere k is added to
// torque[4 k + 0..2]; torque[4 k + 3] and the 4 doubles before torque[0] are scratch (lanes
// without a sphere write there, by whole 4-double rows as scatter_sub).
struct SphereBc {
  const double* body = nullptr;
  const double* offset = nullptr;
  double floor = 0.0, beta_max = 0.0;
  bool rigid = true;
};
void sphere_rows(const Rows& rows, const KernelCoeffs& k, double a, double b,
                 const std::int32_t* kind, const SphereBc& bc, int s_begin, int s_end, double* buf4,
                 double* torque);

// Pairs of two rigid particles that interact (boundary particles of different spheres, or of a
// sphere and a wall; the rows' parts taken hold only such pairs): the plain pair force of
// force_rows with each particle's own P and d (MCF's pp_interact_cc / cw), f on s and -f on t as
// there; a wall particle's side takes its particle's force (wall[3 side + k]), a sphere the
// torque o x (its particle's force) about its centre, o = offset of the particle (SphereBc);
// the torque layout of sphere_rows.
void rigid_rows(const Rows& rows, const KernelCoeffs& k, double a, double b,
                const std::int32_t* kind, const double* offset, int s_begin, int s_end,
                double* buf4, double wall[6], double* torque);

// SIMD width in use (2, 4 or 8; 1 without x86 SIMD). SPHLUB_FLUID_SIMD=4 in the environment
// caps it at AVX2, =2 forces SSE2 (read once, at start-up).
int simd_lanes();

}  // namespace sphlub::fluid_pairs
