// Exact (series) resistances for axisymmetric squeeze motions: slow, obviously-correct oracles for
// the lubrication effects. Reference: the project physics memo (shared/docs/physics.md)
// section 4.2, all lengths in units of a.
//
// Bispherical-coordinate series (Stokes flow, sphere of radius a moving normal to a plane):
//
//   lambda(alpha) = (4/3) sinh(alpha) sum_{n>=1} n(n+1)/((2n-1)(2n+3)) [ N_n / D_n - 1 ]
//
// with k = 2n+1 and
//   * rigid plane (no slip; Brenner 1961, Chem. Eng. Sci. 16, 242):
//       N_n = 2 sinh(k alpha) + k sinh(2 alpha),   D_n = 4 sinh^2(k alpha/2) - k^2 sinh^2(alpha),
//     cosh(alpha) = (a + delta)/a, delta the sphere-wall gap, F = 6 pi eta a U lambda;
//   * free surface / plane of symmetry (Brenner 1961; Maude 1961; the equal-sphere squeeze is the
//     same problem by symmetry, cf. Cooley & O'Neill 1969, Mathematika 16, 37):
//       N_n = 4 cosh^2(k alpha/2) + k^2 sinh^2(alpha),   D_n = 2 sinh(k alpha) - k sinh(2 alpha),
//     cosh(alpha) = (a + s/2)/a, s the surface-surface gap of two equal spheres approaching each
//     other with relative normal speed V; each moves at V/2, so F = 6 pi eta a (V/2) lambda.
// Attribution of the free-surface form is from memory in the memo ([MEM]); its correctness is
// confirmed there numerically ([COMP]) and here by test_exact_resistance against the memo's table.
//
// Evaluation: the ratios N/D - 1 are rewritten without cancellation, using exact identities
//   free surface:  N - D = 2 + 2 e^{-x} + k^2 sinh^2(alpha) + k sinh(2 alpha),
//                  D = 2 shm(x) - k shm(2 alpha)                       (x = k alpha)
//   rigid plane:   N - D = -2 expm1(-x) + k sinh(2 alpha) + k^2 sinh^2(alpha),
//                  D = 2 chm(x) - k^2 shm(alpha) (sinh(alpha) + alpha)
// with shm(y) = sinh y - y and chm(y) = cosh y - 1 - y^2/2 evaluated by their Taylor series for
// small y. Both remaining subtractions lose at most a factor ~2 (k >= 3). Sums in long double;
// terms decay like k^2 e^{-k alpha} with alpha ~ sqrt(2 t) for cosh(alpha) = 1 + t, so about
// 15/alpha terms are needed at tol = 1e-15 (1600 for two spheres at s/a = 1e-4). The sum stops
// when a geometric bound on the remaining tail is below tol times the partial sum.
//
// Validity: any finite gap > 0; the cost grows like 1/sqrt(gap) (gap/a >= 1e-10 is practical; a
// std::runtime_error is thrown past kExactResistanceMaxTerms terms). Non-positive or non-finite
// gaps throw std::domain_error.
#pragma once
#include <cstddef>

namespace sphlub {

// Upper bound on the number of series terms before giving up.
inline constexpr std::size_t kExactResistanceMaxTerms = 100'000'000;

// Two equal spheres approaching along their line of centres: F / (6 pi eta a V), V the relative
// normal speed, s_over_a the surface gap over the radius.
double two_sphere_squeeze_exact(double s_over_a, double tol = 1e-15);

// Sphere approaching a rigid plane: F / (6 pi eta a U), delta_over_a the sphere-wall gap over a.
double sphere_wall_exact(double delta_over_a, double tol = 1e-15);

// Lubrication asymptote for the two-sphere squeeze, F / (6 pi eta a V):
//   1/(4 s) + (9/40) ln(1/s) + 0.6728 + O(s ln s)
// singular terms from Jeffrey & Onishi 1984, (X^A_11 - X^A_12)/2 for equal spheres; the O(1)
// constant 0.6728 is the memo's (physics.md 4.2, [COMP], 4 digits). The series above tends to
// 0.672790 (test_exact_resistance).
double two_sphere_squeeze_asymptote(double s_over_a);

// Lubrication asymptote for a sphere approaching a rigid plane, F / (6 pi eta a U):
//   1/d + (1/5) ln(1/d) + 0.971264 + O(d ln d)
// (Cox & Brenner 1967, Chem. Eng. Sci. 22, 1753). The series above tends to 0.971280, 1.6e-5 above
// the quoted constant (test_exact_resistance); the difference is < 2e-8 of the force at d = 1e-3.
double sphere_wall_asymptote(double delta_over_a);

}  // namespace sphlub
