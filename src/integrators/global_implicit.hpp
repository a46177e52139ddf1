// One backward-Euler solve of the whole lubrication system per sub-step h (integrator.type =
// "global_implicit"; issue 17), beside the pairwise Gauss-Seidel sweeps of "splitting". With the
// conservative force F held over the sub-step (as the sweeps' kicks) and every implicit effect's
// contacts as linear resistances R_c (effects/effect.hpp: LinearResistance, velocity-dependent
// factors at the sub-step's start velocities, Decision 5), the new velocities U' solve
//   (M + h sum_c R_c) U' = M U + h F  (a wall's known velocity moved to the right-hand side),
// M = diag(m, m, m, I, I, I) per sphere. The matrix is sparse, symmetric
// positive definite (R_c >= 0, M > 0), so backward Euler is unconditionally stable for any h.
// It is stored as 6 x 6 blocks (one per sphere on the diagonal, one per pair off it) and solved
// by conjugate gradients with the block-Jacobi preconditioner, started from the current
// velocities, to the backward error |b - A U'| / (|A| |U'| + |b|) <= `tol`
// (integrator.solve_tol): the total momentum changes by the residual's sum alone (the sweeps'
// pair updates conserve it to round-off). On the sheared phi = 0.4 state of bench_production (391
// spheres) Eigen's sparse LDL^T (SimplicialLDLT) was 40x slower than CG for its fill-in, an
// incomplete-Cholesky preconditioner 8x, and building Eigen's general sparse matrix cost more than
// the solve. The sweeps converge, as their number grows, to the exact flow of m dv/dt = F - R v
// over h; this is its backward-Euler step: the two agree in the overdamped limit h R/m >> 1 that
// sets the suspension's stress, and differ in the inertial transient by O((h R/m)^2) relative
// terms. Units: eta0, a, F0.
#pragma once
#include <cstdint>
#include <vector>

#include "boundary/geometry.hpp"
#include "core/spheres.hpp"
#include "effects/effect.hpp"
#include "integrators/force_field.hpp"

namespace sphlub {

// Buffers kept between sub-steps (their allocation cost more than the solve).
struct GlobalImplicitWorkspace {
  using Vec6 = Eigen::Matrix<double, 6, 1>;
  using Mat6 = Eigen::Matrix<double, 6, 6>;
  struct OffDiagonal {
    std::int32_t i, j;
    Mat6 B;  // the (i, j) block of A; (j, i) is its transpose
  };
  std::vector<std::vector<LinearResistance>> blocks;  // per effect
  std::vector<Mat6> diag, diag_inv;                   // per sphere
  std::vector<OffDiagonal> off;                       // per pair
  struct Neighbour {
    std::int32_t block, other;
    bool transposed;  // the row is the block's j: B^T
  };
  std::vector<std::int64_t> adj_start;  // per sphere: its off-diagonal blocks in adj
  std::vector<Neighbour> adj;
  std::vector<Vec6> b, x, r, z, p, q;  // conjugate gradients
};

struct GlobalSolveStats {
  long unknowns = 0;           // 6 per sphere (3 without rotation)
  long contacts = 0;           // pairs and sphere-wall contacts in the system
  long iterations = 0;         // conjugate-gradient iterations
  double residual = 0.0;       // backward error |b - A U'| / (|A| |U'| + |b|) reached
  double residual_norm = 0.0;  // |b - A U'|
  bool ok = true;              // converged to tol, finite
};

// Prepares every implicit effect of ff at the current positions, solves for the velocities
// after sub-step h (s.v, s.omega updated) with the held conservative force and torque
// (kick_f, kick_t; empty = none), and writes each implicit effect's mean force over the
// sub-step (forces, torques, wall forces, virial) into out[k] (out has one entry per effect).
// Not converged (ok = false): the velocities are the last iterate's, the caller reports it.
GlobalSolveStats global_implicit_update(const Geometry& geo, Spheres& s, const ForceField& ff,
                                        const std::vector<IndexPair>& pairs, double h,
                                        const std::vector<Vec3>& kick_f,
                                        const std::vector<Vec3>& kick_t, double tol,
                                        GlobalImplicitWorkspace& ws,
                                        std::vector<ForceComponent>& out);

}  // namespace sphlub
