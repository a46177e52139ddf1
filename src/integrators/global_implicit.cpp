#include "integrators/global_implicit.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace sphlub {

namespace {

using Vec6 = GlobalImplicitWorkspace::Vec6;
using Mat6 = GlobalImplicitWorkspace::Mat6;

// Serial: with OpenMP over the rows (dot products in fixed chunks) the 3129-sphere solve took
// 20 % longer on 2 threads than on one on the 2-core machine of bench_production (the block
// products are memory-bound), so the loops stay plain.
double dot(const std::vector<Vec6>& a, const std::vector<Vec6>& b) {
  double s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i].dot(b[i]);
  return s;
}

// y = A x, row by row: the diagonal block, then each off-diagonal block of the row (B_ij, or
// B_ji^T) in the order of ws.adj
void multiply(const GlobalImplicitWorkspace& ws, const std::vector<Vec6>& x, std::vector<Vec6>& y) {
  const long n = static_cast<long>(x.size());
  for (long i = 0; i < n; ++i) {
    Vec6 yi = ws.diag[i] * x[i];
    for (std::int64_t e = ws.adj_start[i]; e < ws.adj_start[i + 1]; ++e) {
      const GlobalImplicitWorkspace::Neighbour& nb = ws.adj[e];
      const Mat6& B = ws.off[nb.block].B;
      if (nb.transposed)
        yi.noalias() += B.transpose() * x[nb.other];
      else
        yi.noalias() += B * x[nb.other];
    }
    y[i] = yi;
  }
}

}  // namespace

GlobalSolveStats global_implicit_update(const Geometry& geo, Spheres& s, const ForceField& ff,
                                        const std::vector<IndexPair>& pairs, double h,
                                        const std::vector<Vec3>& kick_f,
                                        const std::vector<Vec3>& kick_t, double tol,
                                        GlobalImplicitWorkspace& ws,
                                        std::vector<ForceComponent>& out) {
  const bool rot = ff.uses_rotation();
  const std::size_t n = s.size();
  GlobalSolveStats stats;
  stats.unknowns = static_cast<long>(n) * (rot ? 6 : 3);
  // the contacts of every implicit effect
  auto& blocks = ws.blocks;
  blocks.resize(ff.effects.size());
  for (auto& b : blocks) b.clear();
  for (std::size_t k = 0; k < ff.effects.size(); ++k) {
    if (!ff.effects[k]->implicit()) continue;
    auto& e = static_cast<ImplicitPairEffect&>(*ff.effects[k]);
    e.prepare(geo, s, pairs);
    e.linear_resistance(geo, s, blocks[k]);
    stats.contacts += static_cast<long>(blocks[k].size());
  }
  // A = M + h sum R in 6 x 6 blocks per sphere (v, w); b = M U + h F, a wall's known velocity
  // moved to b. Without rotation the w rows hold only I: w' = w + h T / I, as the sweeps' kicks.
  ws.diag.assign(n, Mat6::Zero());
  ws.off.clear();
  std::vector<Vec6>& b = ws.b;
  b.assign(n, Vec6::Zero());
  for (std::size_t i = 0; i < n; ++i) {
    ws.diag[i].diagonal() << s.mass[i], s.mass[i], s.mass[i], s.inertia[i], s.inertia[i],
        s.inertia[i];
    b[i].head<3>() = s.mass[i] * s.v[i];
    b[i].tail<3>() = s.inertia[i] * s.omega[i];
    if (!kick_f.empty()) b[i].head<3>() += h * kick_f[i];
    if (!kick_t.empty()) b[i].tail<3>() += h * kick_t[i];
  }
  for (const auto& list : blocks)
    for (const LinearResistance& c : list) {
      ws.diag[c.i] += h * c.R.block<6, 6>(0, 0);
      if (c.wall) {
        b[c.i] -= h * c.R.block<6, 3>(0, 6) * c.wall_velocity;
      } else {
        ws.diag[c.j] += h * c.R.block<6, 6>(6, 6);
        ws.off.push_back({c.i, c.j, h * c.R.block<6, 6>(0, 6)});
      }
    }
  // the rows' off-diagonal blocks (counting sort by row, blocks in their order)
  ws.adj_start.assign(n + 1, 0);
  for (const auto& o : ws.off) {
    ++ws.adj_start[o.i + 1];
    ++ws.adj_start[o.j + 1];
  }
  for (std::size_t i = 0; i < n; ++i) ws.adj_start[i + 1] += ws.adj_start[i];
  ws.adj.resize(static_cast<std::size_t>(ws.adj_start[n]));
  {
    std::vector<std::int64_t> fill(ws.adj_start.begin(), ws.adj_start.end() - 1);
    for (std::size_t k = 0; k < ws.off.size(); ++k) {
      const auto& o = ws.off[k];
      ws.adj[fill[o.i]++] = {static_cast<std::int32_t>(k), o.j, false};
      ws.adj[fill[o.j]++] = {static_cast<std::int32_t>(k), o.i, true};
    }
  }
  // conjugate gradients with the block-Jacobi preconditioner (each sphere's 6 x 6 diagonal block
  // inverted), from the current velocities: a sub-step changes them little
  ws.diag_inv.resize(n);
  for (std::size_t i = 0; i < n; ++i) ws.diag_inv[i] = ws.diag[i].inverse();
  std::vector<Vec6>&x = ws.x, &r = ws.r, &z = ws.z, &p = ws.p, &q = ws.q;
  x.resize(n);
  r.resize(n);
  z.resize(n);
  p.resize(n);
  q.resize(n);
  for (std::size_t i = 0; i < n; ++i) x[i] << s.v[i], s.omega[i];
  // The stopping test is the normwise backward error |r| / (|A| |x| + |b|) <= tol (Rigal &
  // Gaches 1967): U' is the exact solution of a system perturbed by that fraction; a residual
  // relative to |b| alone cannot go below about eps cond(A), which at dt R / m ~ 1e7 is above any
  // useful tol. |A| is bounded by the largest block row sum of Frobenius norms (>= |A|_2).
  std::vector<double> row(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) row[i] = ws.diag[i].norm();
  for (const auto& o : ws.off) {
    row[o.i] += o.B.norm();
    row[o.j] += o.B.norm();
  }
  const double anorm = n > 0 ? *std::max_element(row.begin(), row.end()) : 0.0;
  const double bnorm = std::sqrt(dot(b, b));
  // r = b - A x, recomputed after each round of iterations (the recursively updated residual
  // drifts from the true one when A is ill-conditioned: a round ends on the recursive one, the
  // test is on the true one)
  auto scale = [&] { return anorm * std::sqrt(dot(x, x)) + bnorm; };
  auto true_residual = [&] {
    multiply(ws, x, q);
    for (std::size_t i = 0; i < n; ++i) r[i] = b[i] - q[i];
    stats.residual_norm = std::sqrt(dot(r, r));
    const double sc = scale();
    return sc > 0.0 ? stats.residual_norm / sc : 0.0;
  };
  const long max_it = std::max<long>(1000, 4 * stats.unknowns);
  double res = true_residual();
  for (int round = 0; res > tol && round < 8 && stats.iterations < max_it; ++round) {
    for (std::size_t i = 0; i < n; ++i) z[i].noalias() = ws.diag_inv[i] * r[i];
    p = z;
    double rz = dot(r, z);
    while (stats.iterations < max_it) {
      multiply(ws, p, q);
      const double alpha = rz / dot(p, q);
      for (std::size_t i = 0; i < n; ++i) {
        x[i] += alpha * p[i];
        r[i] -= alpha * q[i];
      }
      ++stats.iterations;
      if (!(std::sqrt(dot(r, r)) > tol * scale())) break;
      for (std::size_t i = 0; i < n; ++i) z[i].noalias() = ws.diag_inv[i] * r[i];
      const double rz_new = dot(r, z);
      const double beta = rz_new / rz;
      rz = rz_new;
      for (std::size_t i = 0; i < n; ++i) p[i] = z[i] + beta * p[i];
    }
    res = true_residual();
  }
  stats.residual = res;
  stats.ok = res <= tol && std::isfinite(res);
  for (std::size_t i = 0; i < n; ++i) {
    s.v[i] = x[i].head<3>();
    s.omega[i] = x[i].tail<3>();
  }
  // each contact's force -R U' (a wall's v_j its velocity): the mean force of the sub-step
  for (std::size_t k = 0; k < ff.effects.size(); ++k) {
    if (!ff.effects[k]->implicit()) continue;
    ForceComponent& c = out[k];
    c.name = std::string(ff.effects[k]->type());
    c.reset(n);
    for (const LinearResistance& rc : blocks[k]) {
      Eigen::Matrix<double, 12, 1> U = Eigen::Matrix<double, 12, 1>::Zero();
      U.segment<3>(0) = s.v[rc.i];
      U.segment<3>(3) = s.omega[rc.i];
      if (rc.wall) {
        U.segment<3>(6) = rc.wall_velocity;
      } else {
        U.segment<3>(6) = s.v[rc.j];
        U.segment<3>(9) = s.omega[rc.j];
      }
      const Eigen::Matrix<double, 12, 1> f = -(rc.R * U);
      const Vec3 fi = f.segment<3>(0);
      c.force[rc.i] += fi;
      c.torque[rc.i] += f.segment<3>(3);
      if (rc.wall) {
        c.wall_force[rc.j] -= fi;
        ++c.wall_count;
      } else {
        c.force[rc.j] += f.segment<3>(6);
        c.torque[rc.j] += f.segment<3>(9);
        ++c.pair_count;
      }
      c.virial += rc.d * fi.transpose();
    }
  }
  return stats;
}

}  // namespace sphlub
