// A weakly compressible SPH fluid in a periodic box (physics.md 2.2, 2.3, 2.6): density by
// number-density summation, the equation of state of sph_pressure.hpp, the symmetric pressure
// force and the viscous force of Espanol & Revenga (Phys. Rev. E 67, 026705 (2003)), 3D,
//   m dv_i/dt = sum_j [(p_i/d_i^2 + p_j/d_j^2) F_ij r_ij
//                      - a F_ij/(d_i d_j) v_ij - b F_ij/(d_i d_j) e_ij (e_ij . v_ij)] + m g,
//   a = 5 eta/3 - zeta,  b = 5 (zeta + eta/3),
// integrated by velocity Verlet (the forces at the new positions use the half-step velocities).
// Walls come with the fluid issue's next pieces; this is the periodic core, validated by the
// decaying Taylor-Green vortex (validation/cases_sph.cpp). Units: any consistent set.
#pragma once
#include <algorithm>
#include <cmath>
#include <vector>

#include "core/box.hpp"
#include "core/types.hpp"
#include "neighbor/verlet_list.hpp"
#include "sph/sph_pressure.hpp"

namespace sphlub {

struct FluidParams {
  double mass = 1.0;  // per particle
  EquationOfState eos;
  double eta = 1.0;                // shear viscosity
  double zeta = 0.0;               // bulk viscosity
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
};

struct FluidState {
  std::vector<Vec3> x, v;
  std::vector<double> d, p;  // number density and pressure at the last force evaluation
  std::vector<int> wall;     // -1 fluid, 0 / 1 a particle of the bottom / top wall (if walls)
  Vec3 wall_force[2] = {Vec3::Zero(), Vec3::Zero()};  // force of the fluid ON each wall
  bool is_wall(std::size_t i) const { return !wall.empty() && wall[i] >= 0; }
};

template <class Kernel>
class SphFluid {
 public:
  SphFluid(const FluidParams& p, const Kernel& k, const Box& box, double dx)
      : p_(p), k_(k), box_(box), nl_(k.support(), p.skin_over_dx * dx) {}

  const Kernel& kernel() const { return k_; }
  const FluidParams& params() const { return p_; }

  // Accelerations dv/dt of every particle at the state's positions and velocities (fills d, p).
  void accelerations(FluidState& s, std::vector<Vec3>& acc) {
    nl_.update(box_, s.x);
    sph_number_density(box_, s.x, nl_.pairs(), k_, s.d);
    s.p.resize(s.d.size());
    for (std::size_t i = 0; i < s.d.size(); ++i) s.p[i] = p_.eos.pressure(p_.mass * s.d[i]);
    acc.assign(s.x.size(), Vec3::Zero());
    // pressure and viscous terms in one pass over the pairs (one sqrt and one F per pair)
    const double a_coef = 5.0 * p_.eta / 3.0 - p_.zeta, b_coef = 5.0 * (p_.zeta + p_.eta / 3.0);
    const double rc2 = k_.support() * k_.support();
    std::vector<double> pd2(s.d.size()), inv_d(s.d.size());
    for (std::size_t i = 0; i < s.d.size(); ++i) {
      inv_d[i] = 1.0 / s.d[i];
      pd2[i] = s.p[i] * inv_d[i] * inv_d[i];
    }
    s.wall_force[0] = s.wall_force[1] = Vec3::Zero();
    for (const IndexPair& q : nl_.pairs()) {
      const bool wi = s.is_wall(q.i), wj = s.is_wall(q.j);
      if (wi && wj) continue;
      const Vec3 r = box_.min_image(s.x[q.i] - s.x[q.j]);
      const double r2 = r.squaredNorm();
      if (!(r2 < rc2) || r2 == 0.0) continue;
      const double rn = std::sqrt(r2), fk = k_.f(rn);
      if (wi || wj) {
        // fluid particle a, wall particle B: mirrored pressure and density, extrapolated velocity
        const int a = wi ? q.j : q.i, B = wi ? q.i : q.j, side = s.wall[B];
        const Vec3 rab = wi ? Vec3(-r) : r;  // x_a - x_B
        const Vec3 vw(side == 0 ? -p_.wall_speed : p_.wall_speed, 0.0, 0.0);
        const double sa = std::abs(s.x[a].z() - p_.wall_z[side]);
        const double sB = std::abs(s.x[B].z() - p_.wall_z[side]);
        const double beta = std::min(p_.beta_max, 1.0 + sB / std::max(sa, 1e-12 * k_.h()));
        const Vec3 vab = beta * (s.v[a] - vw);
        const double w = fk * inv_d[a] * inv_d[a];
        const Vec3 f =
            2.0 * pd2[a] * fk * rab - w * (a_coef * vab + (b_coef * rab.dot(vab) / r2) * rab);
        acc[a] += f;
        s.wall_force[side] -= f;
        continue;
      }
      const Vec3 vij = s.v[q.i] - s.v[q.j];
      const double w = fk * inv_d[q.i] * inv_d[q.j];
      // e (e.v) = r (r.v) / r^2
      const Vec3 f =
          (pd2[q.i] + pd2[q.j]) * fk * r - w * (a_coef * vij + (b_coef * r.dot(vij) / r2) * r);
      acc[q.i] += f;
      acc[q.j] -= f;
    }
    const double inv_m = 1.0 / p_.mass;
    for (std::size_t i = 0; i < acc.size(); ++i)
      acc[i] = s.is_wall(i) ? Vec3::Zero() : Vec3(acc[i] * inv_m + p_.body_force);
  }

  // Largest stable step: sound (0.25 h/c), viscous (0.125 h^2 rho/eta) and force
  // (0.25 sqrt(h/|a|max)) criteria (Morris, Fox & Zhu 1997), from the last accelerations.
  double stable_dt(double c, double rho, const std::vector<Vec3>& acc) const {
    const double h = k_.h();
    double amax = 0.0;
    for (const Vec3& a : acc) amax = std::max(amax, a.norm());
    double dt = std::min(0.25 * h / c, 0.125 * h * h * rho / p_.eta);
    if (amax > 0.0) dt = std::min(dt, 0.25 * std::sqrt(h / amax));
    return dt;
  }

  // One velocity-Verlet step; `acc` holds the accelerations at the current state on entry and
  // at the new state on return.
  void step(FluidState& s, std::vector<Vec3>& acc, double dt) {
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (s.is_wall(i)) {  // wall particles move rigidly with their wall
        s.v[i] = Vec3(s.wall[i] == 0 ? -p_.wall_speed : p_.wall_speed, 0.0, 0.0);
      } else {
        s.v[i] += 0.5 * dt * acc[i];
      }
      s.x[i] = box_.wrap(s.x[i] + dt * s.v[i]);
    }
    accelerations(s, acc);
    for (std::size_t i = 0; i < s.x.size(); ++i)
      if (!s.is_wall(i)) s.v[i] += 0.5 * dt * acc[i];
  }

 private:
  FluidParams p_;
  Kernel k_;
  Box box_;
  VerletList nl_;
};

}  // namespace sphlub
