// The conservative part of the SPH fluid (physics.md 2.2, 2.3): number density by summation,
// the equation of state, and the symmetric pressure force of Espanol & Revenga (Phys. Rev. E 67,
// 026705 (2003)), as used by the group's codes:
//   d_i = sum_j W(r_ij)  (self term included),  rho_i = m d_i,
//   p_i = c^2 (rho_i - rho_ref) + p_b             (linear, "Morris 1997", with background p_b)
//       = p0 [(rho_i/rho_ref)^gamma - 1] + p_b    (Tait / Batchelor)
//   F_i = sum_j (p_i/d_i^2 + p_j/d_j^2) F(r_ij) r_ij,   F(r) = -W'(r)/r,  r_ij = x_i - x_j
// (minimum image). Antisymmetric pair by pair, so the total force vanishes. The pair list must
// hold every pair closer than the kernel support (e.g. a VerletList with cutoff = support).
// Units: any consistent set; in sphlub lengths in a, densities in mass/a^3.
#pragma once
#include <cmath>
#include <string>
#include <vector>

#include "core/box.hpp"
#include "core/types.hpp"

namespace sphlub {

struct EquationOfState {
  enum class Kind { kLinear, kTait };
  Kind kind = Kind::kLinear;
  double c = 1.0;        // sound speed (linear)
  double rho_ref = 1.0;  // reference density
  double p0 = 1.0;       // Tait pressure scale
  double gamma = 7.0;    // Tait exponent
  double p_background = 0.0;

  double pressure(double rho) const {
    if (kind == Kind::kLinear) return c * c * (rho - rho_ref) + p_background;
    return p0 * (std::pow(rho / rho_ref, gamma) - 1.0) + p_background;
  }
};

// d_i over the pairs, self term W(0) included.
template <class Kernel>
void sph_number_density(const Box& box, const std::vector<Vec3>& x,
                        const std::vector<IndexPair>& pairs, const Kernel& k,
                        std::vector<double>& d) {
  d.assign(x.size(), k.w(0.0));
  const double rc2 = k.support() * k.support();
  for (const IndexPair& p : pairs) {
    const double r2 = box.min_image(x[p.i] - x[p.j]).squaredNorm();
    if (!(r2 < rc2)) continue;
    const double w = k.w(std::sqrt(r2));
    d[p.i] += w;
    d[p.j] += w;
  }
}

// Pressure forces (added to `force`, which the caller sizes and zeroes), from the number
// densities d and pressures p of every particle.
template <class Kernel>
void sph_pressure_forces(const Box& box, const std::vector<Vec3>& x,
                         const std::vector<IndexPair>& pairs, const Kernel& k,
                         const std::vector<double>& d, const std::vector<double>& p,
                         std::vector<Vec3>& force) {
  const double rc2 = k.support() * k.support();
  for (const IndexPair& q : pairs) {
    const Vec3 r = box.min_image(x[q.i] - x[q.j]);
    const double r2 = r.squaredNorm();
    if (!(r2 < rc2) || r2 == 0.0) continue;
    const double s = (p[q.i] / (d[q.i] * d[q.i]) + p[q.j] / (d[q.j] * d[q.j])) * k.f(std::sqrt(r2));
    force[q.i] += s * r;
    force[q.j] -= s * r;
  }
}

}  // namespace sphlub
