// The oracle for the SPH density and pressure-force passes: every pair by direct O(N^2)
// enumeration with the minimum image, written as plainly as the formulas of
// src/sph/sph_pressure.hpp read (no pair list, no cut-off shortcuts beyond the kernel's own
// compact support). Not for production use.
#pragma once
#include <vector>

#include "core/box.hpp"
#include "core/types.hpp"

namespace sphlub {

template <class Kernel>
std::vector<double> brute_number_density(const Box& box, const std::vector<Vec3>& x,
                                         const Kernel& k) {
  std::vector<double> d(x.size(), 0.0);
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = 0; j < x.size(); ++j)
      d[i] += k.w(i == j ? 0.0 : box.min_image(x[i] - x[j]).norm());
  return d;
}

template <class Kernel>
std::vector<Vec3> brute_pressure_forces(const Box& box, const std::vector<Vec3>& x, const Kernel& k,
                                        const std::vector<double>& d,
                                        const std::vector<double>& p) {
  std::vector<Vec3> f(x.size(), Vec3::Zero());
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = 0; j < x.size(); ++j) {
      if (i == j) continue;
      const Vec3 r = box.min_image(x[i] - x[j]);
      f[i] += (p[i] / (d[i] * d[i]) + p[j] / (d[j] * d[j])) * k.f(r.norm()) * r;
    }
  return f;
}

// Espanol-Revenga viscous forces -sum_j F_ij/(d_i d_j) [a v_ij + b e_ij (e_ij . v_ij)],
// a = 5 eta/3 - zeta, b = 5 (zeta + eta/3) (3D), every pair directly.
template <class Kernel>
std::vector<Vec3> brute_viscous_forces(const Box& box, const std::vector<Vec3>& x,
                                       const std::vector<Vec3>& v, const Kernel& k,
                                       const std::vector<double>& d, double eta, double zeta) {
  const double a = 5.0 * eta / 3.0 - zeta, b = 5.0 * (zeta + eta / 3.0);
  std::vector<Vec3> f(x.size(), Vec3::Zero());
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = 0; j < x.size(); ++j) {
      if (i == j) continue;
      const Vec3 r = box.min_image(x[i] - x[j]);
      const Vec3 e = r / r.norm(), vij = v[i] - v[j];
      f[i] -= k.f(r.norm()) / (d[i] * d[j]) * (a * vij + b * e.dot(vij) * e);
    }
  return f;
}

}  // namespace sphlub
