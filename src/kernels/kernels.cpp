#include "kernels/kernels.hpp"

#include <stdexcept>

#include "core/constants.hpp"

namespace sphlub {

namespace {

double pow4(double x) {
  return (x * x) * (x * x);
}
double pow5(double x) {
  return pow4(x) * x;
}

void check_h(double h) {
  if (!(h > 0.0)) throw std::invalid_argument("SPH kernel: smoothing length must be > 0");
}

}  // namespace

QuinticSpline::QuinticSpline(double h)
    : h_(h), inv_h_(1.0 / h), c_(1.0 / (120.0 * kPi * h * h * h)) {
  check_h(h);
}

double QuinticSpline::w(double r) const {
  const double q = r * inv_h_;
  if (q >= 3.0) return 0.0;
  double s = pow5(3.0 - q);
  if (q < 2.0) s -= 6.0 * pow5(2.0 - q);
  if (q < 1.0) s += 15.0 * pow5(1.0 - q);
  return c_ * s;
}

double QuinticSpline::dw(double r) const {
  const double q = r * inv_h_;
  if (q >= 3.0) return 0.0;
  double s = -5.0 * pow4(3.0 - q);
  if (q < 2.0) s += 30.0 * pow4(2.0 - q);
  if (q < 1.0) s -= 75.0 * pow4(1.0 - q);
  return c_ * inv_h_ * s;
}

double QuinticSpline::f(double r) const {
  // -W'/r tends to -W''(0) as r -> 0; below q = 1e-8 that limit is returned (no 0/0):
  // d2W/dq2 at 0 = C [20 * 27 - 6 * 20 * 8 + 15 * 20] = -120 C
  const double q = r * inv_h_;
  if (q < 1e-8) return 120.0 * c_ * inv_h_ * inv_h_;
  return -dw(r) / r;
}

WendlandC2::WendlandC2(double h) : h_(h), inv_h_(1.0 / h), c_(21.0 / (16.0 * kPi * h * h * h)) {
  check_h(h);
}

double WendlandC2::w(double r) const {
  const double q = r * inv_h_;
  if (q >= 2.0) return 0.0;
  const double t = 1.0 - 0.5 * q;
  return c_ * pow4(t) * (1.0 + 2.0 * q);
}

double WendlandC2::dw(double r) const {
  // d/dq [(1 - q/2)^4 (1 + 2q)] = -5 q (1 - q/2)^3
  const double q = r * inv_h_;
  if (q >= 2.0) return 0.0;
  const double t = 1.0 - 0.5 * q;
  return -5.0 * c_ * inv_h_ * q * t * t * t;
}

double WendlandC2::f(double r) const {
  // -W'/r = 5 C/h^2 (1 - q/2)^3: finite at r = 0
  const double q = r * inv_h_;
  if (q >= 2.0) return 0.0;
  const double t = 1.0 - 0.5 * q;
  return 5.0 * c_ * inv_h_ * inv_h_ * t * t * t;
}

}  // namespace sphlub
