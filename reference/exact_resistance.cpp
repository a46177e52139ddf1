#include "reference/exact_resistance.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace sphlub {
namespace {

using Real = long double;

// sinh(y) - y without cancellation: Taylor series y^3/3! + y^5/5! + ... for small y.
Real sinh_minus_arg(Real y) {
  if (std::fabs(y) >= 1.0L) return std::sinh(y) - y;
  const Real y2 = y * y;
  Real term = y * y2 / 6.0L;
  Real sum = term;
  for (int m = 2; m < 40; ++m) {
    term *= y2 / static_cast<Real>((2 * m) * (2 * m + 1));
    sum += term;
    if (std::fabs(term) <= std::numeric_limits<Real>::epsilon() * std::fabs(sum)) break;
  }
  return sum;
}

// cosh(y) - 1 - y^2/2 without cancellation: Taylor series y^4/4! + y^6/6! + ... for small y.
Real cosh_minus_quadratic(Real y) {
  if (std::fabs(y) >= 1.0L) return std::cosh(y) - 1.0L - 0.5L * y * y;
  const Real y2 = y * y;
  Real term = y2 * y2 / 24.0L;
  Real sum = term;
  for (int m = 3; m < 40; ++m) {
    term *= y2 / static_cast<Real>((2 * m - 1) * (2 * m));
    sum += term;
    if (term <= std::numeric_limits<Real>::epsilon() * sum) break;
  }
  return sum;
}

enum class PlaneKind { kFreeSurface, kRigid };

// lambda(alpha) of the header, with cosh(alpha) = 1 + gap (gap in units of a).
double bispherical_lambda(double gap, double tol, PlaneKind kind, const char* who) {
  if (!std::isfinite(gap) || gap <= 0.0) {
    throw std::domain_error(std::string(who) + ": gap must be finite and > 0, got " +
                            std::to_string(gap));
  }
  if (!(tol > 0.0)) throw std::domain_error(std::string(who) + ": tol must be > 0");

  // cosh(alpha) = 1 + t: sinh(alpha) = sqrt(t (2 + t)) and alpha = log1p(t + sinh(alpha)) keep
  // full relative accuracy for small gaps (acosh(1 + t) would not).
  const Real t = gap;
  const Real sh = std::sqrt(t * (2.0L + t));
  const Real alpha = std::log1p(t + sh);
  const Real ch = 1.0L + t;
  const Real sh2 = 2.0L * sh * ch;  // sinh(2 alpha)
  const Real shm_a = sinh_minus_arg(alpha);
  const Real shm_2a = sinh_minus_arg(2.0L * alpha);

  Real sum = 0.0L;
  Real previous = 0.0L;
  for (std::size_t n = 1; n <= kExactResistanceMaxTerms; ++n) {
    const Real rn = static_cast<Real>(n);
    const Real k = 2.0L * rn + 1.0L;
    const Real x = k * alpha;
    const Real coeff = rn * (rn + 1.0L) / ((2.0L * rn - 1.0L) * (2.0L * rn + 3.0L));
    Real excess;  // N - D
    Real denom;   // D
    if (kind == PlaneKind::kFreeSurface) {
      excess = 2.0L + 2.0L * std::exp(-x) + k * k * sh * sh + k * sh2;
      denom = 2.0L * sinh_minus_arg(x) - k * shm_2a;
    } else {
      excess = -2.0L * std::expm1(-x) + k * sh2 + k * k * sh * sh;
      denom = 2.0L * cosh_minus_quadratic(x) - k * k * shm_a * (sh + alpha);
    }
    const Real term = coeff * excess / denom;
    sum += term;
    // For k alpha << 1 the terms fall off only algebraically (~ 1/k^3); once k alpha > 4 they
    // decay like poly(k alpha) e^{-k alpha} with a successive ratio r that decreases with n, so
    // term r/(1 - r) bounds the remaining tail.
    if (x > 4.0L && term < previous) {
      const Real r = term / previous;
      if (term * r / (1.0L - r) <= static_cast<Real>(tol) * sum) {
        return static_cast<double>(4.0L / 3.0L * sh * sum);
      }
    }
    previous = term;
  }
  throw std::runtime_error(std::string(who) + ": series not converged in " +
                           std::to_string(kExactResistanceMaxTerms) + " terms at gap " +
                           std::to_string(gap));
}

}  // namespace

double two_sphere_squeeze_exact(double s_over_a, double tol) {
  if (!std::isfinite(s_over_a) || s_over_a <= 0.0) {
    throw std::domain_error("two_sphere_squeeze_exact: s/a must be finite and > 0, got " +
                            std::to_string(s_over_a));
  }
  // Half the centre distance: cosh(alpha) = 1 + s/(2a). Each sphere moves at V/2 towards the
  // symmetry plane, so F/(6 pi eta a V) = lambda/2.
  return 0.5 * bispherical_lambda(0.5 * s_over_a, tol, PlaneKind::kFreeSurface,
                                  "two_sphere_squeeze_exact");
}

double sphere_wall_exact(double delta_over_a, double tol) {
  return bispherical_lambda(delta_over_a, tol, PlaneKind::kRigid, "sphere_wall_exact");
}

double two_sphere_squeeze_asymptote(double s_over_a) {
  return 0.25 / s_over_a + 0.225 * std::log(1.0 / s_over_a) + 0.6728;
}

double sphere_wall_asymptote(double delta_over_a) {
  return 1.0 / delta_over_a + 0.2 * std::log(1.0 / delta_over_a) + 0.971264;
}

}  // namespace sphlub
