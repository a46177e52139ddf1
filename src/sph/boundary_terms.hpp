// The SPH pair physics as named evaluators, composed by SphFluid's pair loops (sph/fluid_rows.cpp
// for pairs with a rigid particle; the SIMD rows of sph/fluid_pairs.cpp evaluate the same
// pair_force for fluid-fluid pairs, written out lane by lane). Notation: r = x_i - x_j (minimum
// image), r2 = |r|^2, F = -W'(r)/r > 0 the kernel's gradient factor, d the number density,
// P_k = p_k/d_k^2, v the pair's relative velocity as the boundary condition defines it. Forces on
// i from j in the units of the scene (any consistent set; sphlub: a, eta0, F0).
#pragma once
#include <algorithm>
#include <cmath>

#include "core/types.hpp"
#include "sph/fluid_params.hpp"

namespace sphlub::sph_terms {

// Viscous coefficients of the pair force. Espanol & Revenga, Phys. Rev. E 67, 026705 (2003),
// 3D: a = 5 eta/3 - zeta, b = 5 (zeta + eta/3). Morris, Fox & Zhu, J. Comput. Phys. 136, 214
// (1997), with equal masses and a constant viscosity: a = 2 eta, b = 0 (zeta unused); the
// derivation is in sph/fluid.hpp.
struct ViscousCoefficients {
  double a = 0.0, b = 0.0;
};
inline ViscousCoefficients viscous_coefficients(ViscousForm form, double eta, double zeta) {
  if (form == ViscousForm::kMorris) return {2.0 * eta, 0.0};
  return {5.0 * eta / 3.0 - zeta, 5.0 * (zeta + eta / 3.0)};
}

// The viscous part, w (a v + b (r.v)/r2 r) with w = F/(d_i d_j); the pair force subtracts it.
inline Vec3 viscous_force(const ViscousCoefficients& c, double w, const Vec3& r, double r2,
                          const Vec3& v) {
  return w * (c.a * v + (c.b * r.dot(v) / r2) * r);
}

// The whole pair force (pressure + viscous), Espanol & Revenga (2003) eq. for m dv_i/dt:
//   f = (P_i + P_j) F r - w (a v + b (r.v)/r2 r),  w = F/(d_i d_j).
// Antisymmetric in (i, j) for fluid pairs. `pd2_sum` = P_i + P_j.
inline Vec3 pair_force(const ViscousCoefficients& c, double pd2_sum, double fk, double w,
                       const Vec3& r, double r2, const Vec3& v) {
  return pd2_sum * fk * r - viscous_force(c, w, r, r2, v);
}

// Wall no-slip (Morris, Fox & Zhu 1997): fluid particle a and wall particle B at distances s_a,
// s_B from the wall plane (the wall moving at v_wall). B carries a's pressure and density
// (mirrored: P_B = P_a, d_B = d_a, so pd2_sum = 2 P_a and w = F/d_a^2) and the extrapolated
// velocity that makes the relative velocity
//   v_aB = beta (v_a - v_wall),  beta = min(beta_max, 1 + s_B / max(s_a, floor)),
// zero at the plane. `floor` (1e-12 h in SphFluid) only guards s_a = 0.
inline Vec3 wall_relative_velocity(double s_a, double s_B, double beta_max, double floor,
                                   const Vec3& v_a, const Vec3& v_wall) {
  const double beta = std::min(beta_max, 1.0 + s_B / std::max(s_a, floor));
  return beta * (v_a - v_wall);
}

// Sphere no-slip: fluid particle f and boundary particle c of a rigid sphere (centre X,
// velocity V, angular velocity W, radius a), physics.md 2.5. With x_f the fluid particle from
// the centre (minimum image), n = x_f/|x_f|, d_fs = |x_f| - a, r_fc = x_f - x_c and
// d_cs = a - (x_c - X).n (clamped at 0), Morris's factor
//   beta = 1 + min(d_cs / max(d_fs, floor), beta_max - 1)
// and the relative velocity (c mirrors f's pressure and density, as at walls):
//   rigid   (default): v_fc = beta (v_f - u_r(x_f)) + W x r_fc, u_r(x) = V + W x (x - X), the
//                      extrapolation of the deviation from the local rigid-body motion;
//   surface (MCF):     v_fc = beta (v_f - v_s), v_s = V + W x (a n) at f's projection;
//   inside (d_fs <= 0): v_fc = v_f - v_c, the particles' own velocities.
// The momentum crosses the surface at X + a n, so the torque on the sphere of the pair force f
// (acting on f; -f on c) is -arm x f with arm = a n (inside: x_c - X). With the rigid form only
// the deviation part carries torque: f - f_rigid, f_rigid = -viscous_force(..., W x r_fc), since
// a co-rotating fluid exerts none (ARCHITECTURE.md "sphere torque").
struct SphereNoSlip {
  double floor = 0.0;     // floor of d_fs (SphModelParams::sphere_floor_over_dx times dx)
  double beta_max = 0.0;  // SphModelParams::sphere_beta_max
  bool rigid = true;      // SphModelParams::rigid_extrapolation()
};
struct SphereContact {
  Vec3 v_fc;             // the relative velocity of the pair force
  Vec3 arm;              // lever arm of the torque about the centre
  bool outside = false;  // d_fs > 0
};
inline SphereContact sphere_relative_velocity(const SphereNoSlip& bc, const FluidBody& body,
                                              const Vec3& xf, const Vec3& rfc, const Vec3& vf,
                                              const Vec3& vc) {
  SphereContact out;
  const double rf = xf.norm(), dfs = rf - body.a;
  out.outside = dfs > 0.0;
  if (out.outside) {
    const Vec3 nrm = xf / rf;
    const Vec3 xc = xf - rfc;  // c from the centre
    const double dcs = body.a - xc.dot(nrm);
    const double beta =
        1.0 + std::min(std::max(dcs, 0.0) / std::max(dfs, bc.floor), bc.beta_max - 1.0);
    out.v_fc = bc.rigid ? Vec3(beta * (vf - body.surface_velocity(xf)) + body.w.cross(rfc))
                        : Vec3(beta * (vf - body.surface_velocity(body.a * nrm)));
    out.arm = (body.a / rf) * xf;
  } else {
    out.v_fc = vf - vc;
    out.arm = xf - rfc;
  }
  return out;
}
// The torque on the sphere of pair force f (on the fluid particle), as above.
inline Vec3 sphere_torque(const SphereNoSlip& bc, const SphereContact& sc, const FluidBody& body,
                          const ViscousCoefficients& c, double w, const Vec3& rfc, double r2,
                          const Vec3& f) {
  if (bc.rigid && sc.outside) {
    const Vec3 f_rigid = -viscous_force(c, w, rfc, r2, body.w.cross(rfc));
    return -sc.arm.cross(f - f_rigid);
  }
  return -sc.arm.cross(f);
}

}  // namespace sphlub::sph_terms
