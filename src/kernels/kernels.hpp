// SPH smoothing kernels as small value types (physics.md 2.1). Each gives W(r) and
// F(r) = -W'(r)/r >= 0 (the form the pair forces use, physics.md 2.3) for a smoothing length h,
// with compact support r < support() and unit integral over 3D space.
//
//   QuinticSpline  (Morris, Fox & Zhu, J. Comput. Phys. 136, 214 (1997)), q = r/h, support 3h:
//       W = C [(3-q)^5 - 6(2-q)^5 + 15(1-q)^5]  (each term only while its bracket is positive),
//       C = 1/(120 pi h^3): the exact 3D normalisation (not the often-quoted 3/(359 pi h^3), which
//       is 0.28 % off).
//   WendlandC2     (Wendland, Adv. Comput. Math. 4, 389 (1995)), q = r/h, support 2h:
//       W = 21/(16 pi h^3) (1 - q/2)^4 (1 + 2q).
// Default resolution in sphlub: r_c / dx = 4 (the group's example configs), i.e. h = r_c/3 for
// the quintic spline and h = r_c/2 for Wendland C2. Lengths in any unit; W in 1/length^3.
#pragma once
#include <string_view>

namespace sphlub {

class QuinticSpline {
 public:
  static constexpr std::string_view kName = "quintic";
  static constexpr double kSupportInH = 3.0;
  explicit QuinticSpline(double h);

  double h() const { return h_; }
  double support() const { return kSupportInH * h_; }
  double w(double r) const;
  // dW/dr (<= 0).
  double dw(double r) const;
  // -W'(r)/r; finite (and its r -> 0 limit) at r = 0.
  double f(double r) const;

 private:
  double h_, inv_h_, c_;
};

class WendlandC2 {
 public:
  static constexpr std::string_view kName = "wendland_c2";
  static constexpr double kSupportInH = 2.0;
  explicit WendlandC2(double h);

  double h() const { return h_; }
  double support() const { return kSupportInH * h_; }
  double w(double r) const;
  double dw(double r) const;
  double f(double r) const;

 private:
  double h_, inv_h_, c_;
};

}  // namespace sphlub
