// SphFluid's scalar pair loops (sph/fluid.hpp), for kernels without a SIMD form: the density
// pass, and the force pass of every kind of pair, composed from the evaluators of
// sph/boundary_terms.hpp: fluid pairs, wall no-slip, sphere no-slip with its torque, and
// rigid-rigid pairs (the reference the SIMD passes of fluid_pairs are tested to agree with).
// Instantiated here for the two built-in kernels; the rest of the class is in sph/fluid.cpp.
#include "sph/fluid.hpp"

namespace sphlub {

template <class Kernel>
void SphFluid<Kernel>::density_rows_scalar(int lo, int hi, double* b) const {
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

template <class Kernel>
void SphFluid<Kernel>::force_rows_scalar(int lo, int hi, double* b, bool walls,
                                         const sph_terms::ViscousCoefficients& vc, Vec3& wf0,
                                         Vec3& wf1, Vec3* torq) const {
  const double rc2 = k_.support() * k_.support();
  const auto& off = nb_.offsets();
  const auto& ent = nb_.entries();
  const double* sh = nb_.shifts();
  Vec3* wf[2] = {&wf0, &wf1};
  for (int q = lo; q < hi; ++q) {
    const std::int64_t k0 = off[q], k1 = off[q + 1];
    if (k0 == k1) continue;
    const Packed& P = pk_[q];
    const int tq = walls ? type_[q] : -1;
    const Vec3 yq(P.y[0], P.y[1], P.y[2]), vq(P.v[0], P.v[1], P.v[2]);
    Vec3 sum = Vec3::Zero();
    for (std::int64_t k = k0; k < k1; ++k) {
      const int t = FluidNeighbors::slot(ent[k]);
      const int tt = walls ? type_[t] : -1;
      // rigid pairs: walls with walls and a sphere with itself never interact; different
      // spheres, and a sphere with a wall, as fluid particles (below)
      if (tq >= 0 && tt >= 0 && ((tq < 2 && tt < 2) || tq == tt || !p_.model.sphere_sph_pairs))
        continue;
      const Packed& T = pk_[t];
      const double* st = sh + 4 * FluidNeighbors::code(ent[k]);
      const Vec3 r = yq - Vec3(T.y[0] - st[0], T.y[1] - st[1], T.y[2] - st[2]);
      const double r2 = r.squaredNorm();
      if (!(r2 < rc2) || r2 == 0.0) continue;
      const double fk = k_.f(std::sqrt(r2));
      if ((tq < 0) != (tt < 0) && (tq >= 2 || tt >= 2)) {
        // fluid particle f, boundary particle c of sphere k: sphere no-slip (boundary_terms.hpp)
        const bool f_is_q = tq < 0;
        const Packed& F = f_is_q ? P : T;
        const Packed& C = f_is_q ? T : P;
        const int body_k = (f_is_q ? tt : tq) - 2;
        const FluidBody& body = (*bodies_)[body_k];
        const Vec3 rfc = f_is_q ? r : Vec3(-r);  // x_f - x_c
        const Vec3 yf(F.y[0], F.y[1], F.y[2]);
        const Vec3 xf = box_.min_image(yf - body.x);  // from the centre
        const sph_terms::SphereContact con = sph_terms::sphere_relative_velocity(
            sphere_bc_, body, xf, rfc, Vec3(F.v[0], F.v[1], F.v[2]), Vec3(C.v[0], C.v[1], C.v[2]));
        const double w = fk * F.inv_d * F.inv_d;
        const Vec3 f = sph_terms::pair_force(vc, 2.0 * F.pd2, fk, w, rfc, r2, con.v_fc);
        torq[body_k] += sph_terms::sphere_torque(sphere_bc_, con, body, vc, w, rfc, r2, f);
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
        // fluid particle a, wall particle B: wall no-slip (boundary_terms.hpp)
        const bool a_is_q = tq < 0;
        const Packed& A = a_is_q ? P : T;
        const Packed& B = a_is_q ? T : P;
        const int side = a_is_q ? tt : tq;
        const Vec3 rab = a_is_q ? r : Vec3(-r);  // x_a - x_B
        const Vec3 vw(side == 0 ? -p_.wall_speed : p_.wall_speed, 0.0, 0.0);
        const Vec3 vab = sph_terms::wall_relative_velocity(
            std::abs(A.y[2] - p_.wall_z[side]), std::abs(B.y[2] - p_.wall_z[side]),
            p_.model.wall_beta_max, 1e-12 * k_.h(), Vec3(A.v[0], A.v[1], A.v[2]), vw);
        const double w = fk * A.inv_d * A.inv_d;
        const Vec3 f = sph_terms::pair_force(vc, 2.0 * A.pd2, fk, w, rab, r2, vab);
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
      // two fluid particles, or boundary particles of two spheres or of a sphere and a wall
      const Vec3 v = vq - Vec3(T.v[0], T.v[1], T.v[2]);
      const double w = fk * P.inv_d * T.inv_d;
      const Vec3 f = sph_terms::pair_force(vc, P.pd2 + T.pd2, fk, w, r, r2, v);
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

template void SphFluid<QuinticSpline>::density_rows_scalar(int, int, double*) const;
template void SphFluid<WendlandC2>::density_rows_scalar(int, int, double*) const;
template void SphFluid<QuinticSpline>::force_rows_scalar(int, int, double*, bool,
                                                         const sph_terms::ViscousCoefficients&,
                                                         Vec3&, Vec3&, Vec3*) const;
template void SphFluid<WendlandC2>::force_rows_scalar(int, int, double*, bool,
                                                      const sph_terms::ViscousCoefficients&, Vec3&,
                                                      Vec3&, Vec3*) const;

}  // namespace sphlub
