// Validation cases of the SPH building blocks (physics.md 2).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <chrono>
#include <cstdlib>
#include "core/constants.hpp"

#include "kernels/kernels.hpp"
#include "observables/statistics.hpp"
#include "sph/fluid.hpp"
#include "validation/cases.hpp"

namespace sphlub {

namespace {

// Composite Simpson of 4 pi r^2 W(r) over [0, support], split at the kernel's breakpoints q = 1,
// 2 (the pieces are polynomials in r, so Simpson converges as its step^4 on each).
template <class K>
double norm_by_quadrature(const K& k, int per_piece) {
  std::vector<double> breaks;
  for (double q = 0.0; q <= K::kSupportInH + 1e-12; q += 1.0) breaks.push_back(q * k.h());
  double total = 0.0;
  for (std::size_t p = 0; p + 1 < breaks.size(); ++p) {
    const double a = breaks[p], b = breaks[p + 1], dr = (b - a) / per_piece;
    auto g = [&](double r) { return 4.0 * kPi * r * r * k.w(r); };
    double s = g(a) + g(b);
    for (int i = 1; i < per_piece; ++i) s += (i % 2 ? 4.0 : 2.0) * g(a + i * dr);
    total += s * dr / 3.0;
  }
  return total;
}

template <class K>
std::vector<CaseResult> check_kernel(const std::string& name, double h, bool quick) {
  const K k(h);
  const std::string kn(K::kName);
  std::vector<CaseResult> rows;
  const int per_piece = quick ? 2000 : 20000;
  rows.push_back(check_abs(name,
                           fmt::format("{}: integral of W (Simpson, {} per unit q)", kn, per_piece),
                           norm_by_quadrature(k, per_piece), 1.0, 1e-6,
                           fmt::format("h = {:g}; support {:g} h", h, K::kSupportInH)));
  // dW/dr against central differences (step 1e-5 h: truncation ~1e-10 relative) on a grid
  const double eps = 1e-5 * h;
  double dmax = 0.0, gmax = 0.0, fmax = 0.0;
  const int n = quick ? 200 : 2000;
  for (int i = 1; i < n; ++i) {
    const double r = K::kSupportInH * h * i / n;
    const double fd = (k.w(r + eps) - k.w(r - eps)) / (2.0 * eps);
    dmax = std::max(dmax, std::abs(fd - k.dw(r)));
    gmax = std::max(gmax, std::abs(k.dw(r)));
    fmax = std::max(fmax, std::abs(k.f(r) + k.dw(r) / r) / std::max(k.f(r), 1e-300));
  }
  rows.push_back(check_abs(name, fmt::format("{}: max |dW/dr - FD| / max |dW/dr|", kn), dmax / gmax,
                           0.0, 1e-6, fmt::format("{} radii, step {:g}", n, eps)));
  rows.push_back(check_abs(name, fmt::format("{}: F = -W'/r consistency", kn), fmax, 0.0, 1e-12,
                           "relative, over the same radii"));
  // F(0) is the r -> 0 limit of -W'/r: against -W'(r)/r at r = 1e-7 h, where F differs from
  // F(0) by O(q) (Wendland: 1.5 q = 1.5e-7) and the cancellation in the quintic's W' costs
  // ~1e-8: tolerance 1e-6
  const double f0 = k.f(0.0), f_small = -k.dw(1e-7 * h) / (1e-7 * h);
  rows.push_back(check_abs(name, fmt::format("{}: F(0) = lim -W'/r", kn),
                           std::abs(f0 - f_small) / f0, 0.0, 1e-6, "against r = 1e-7 h"));
  // compact support, and continuity of W and W' at the support and the inner breakpoints
  const double rs = k.support();
  bool support_ok = k.w(rs) == 0.0 && k.dw(rs) == 0.0 && k.w(1.5 * rs) == 0.0 && k.f(rs) == 0.0 &&
                    k.w(rs * (1.0 - 1e-9)) >= 0.0;
  double jump = 0.0;
  for (double q = 1.0; q <= K::kSupportInH; q += 1.0) {
    const double r = q * h, d = 1e-9 * h;
    jump = std::max({jump, std::abs(k.w(r - d) - k.w(r + d)) / k.w(0.0),
                     std::abs(k.dw(r - d) - k.dw(r + d)) / gmax});
  }
  rows.push_back(check_true(name, fmt::format("{}: W = 0 from r = {:g} h on", kn, K::kSupportInH),
                            support_ok, "W, W', F vanish at and beyond the support"));
  rows.push_back(check_abs(name, fmt::format("{}: W, W' continuous at the breakpoints", kn), jump,
                           0.0, 1e-7, "jump across q = 1, 2, 3 (+-1e-9 h), relative"));
  // W >= 0 and decreasing
  bool mono = true;
  for (int i = 1; i < n; ++i) {
    const double r0 = rs * (i - 1) / n, r1 = rs * i / n;
    mono = mono && k.w(r1) <= k.w(r0) && k.w(r1) >= 0.0;
  }
  rows.push_back(check_true(name, fmt::format("{}: W >= 0, non-increasing", kn), mono, ""));
  return rows;
}

// Decaying Taylor-Green vortex, u = U (sin kx cos ky, -cos kx sin ky, 0), k = 2 pi / L, in a
// periodic box L x L x L_z (L_z = 10 dx, thin in z), Re = U L / nu = 10, Mach U/c = 0.1; the
// kinetic energy decays as exp(-4 nu k^2 t) (Taylor & Green, Proc. R. Soc. A 158, 499 (1937)).
// Returns the measured decay rate over the analytic one, from a line fit of ln E over
// [0.1, 1] t_end, t_end = 1 / (nu k^2), over which E drops by e^-4.
struct TaylorGreenRun {
  double rate_ratio = 0.0;
  double seconds = 0.0;
  long particles = 0, steps = 0;
};

template <class K>
TaylorGreenRun taylor_green(int n, double rc_over_dx, double h_over_rc) {
  const double L = 1.0, U = 1.0, Re = 10.0, rho0 = 1.0, c = 10.0 * U;
  const double nu = U * L / Re, k = 2.0 * kPi / L, dx = L / n;
  const int nz = 10;
  Box box;
  box.length = Vec3(L, L, nz * dx);
  FluidState s;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int l = 0; l < nz; ++l) {
        const Vec3 x((i + 0.5) * dx, (j + 0.5) * dx, (l + 0.5) * dx);
        s.x.push_back(x);
        s.v.push_back(U * Vec3(std::sin(k * x.x()) * std::cos(k * x.y()),
                               -std::cos(k * x.x()) * std::sin(k * x.y()), 0.0));
      }
  const K kernel(h_over_rc * rc_over_dx * dx);
  FluidParams fp;
  fp.mass = rho0 * dx * dx * dx;
  fp.eta = nu * rho0;
  fp.eos.c = c;
  // the lattice's own number density is the reference, so the fluid starts at p = p_b
  fp.eos.rho_ref = fp.mass * [&] {
    std::vector<double> d;
    VerletList nl(kernel.support(), 0.3 * dx);
    nl.update(box, s.x, true);
    sph_number_density(box, s.x, nl.pairs(), kernel, d);
    return d[0];
  }();
  // A small background pressure: with the symmetric pressure gradient a background p_b adds a
  // dissipation through the particle disorder the vortex creates (measured decay-rate excess at
  // L/dx = 24: +16 % at p_b = 10 rho U^2, +1.8 % at 1, +1.0 % at 0.6, -0.1 % at 0.01), so p_b is
  // kept at 0.01 rho U^2; the vortex's pressure dip -rho U^2/2 then makes p < 0 in its cores,
  // which over this short decay (E falls by e^-4) shows no tensile instability.
  fp.eos.p_background = 0.01 * rho0 * U * U;
  SphFluid<K> fluid(fp, kernel, box, dx);
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<Vec3> acc;
  fluid.accelerations(s, acc);
  const double t_end = 1.0 / (nu * k * k);  // E falls by e^-4
  const double dt = fluid.stable_dt(c, rho0, acc);
  const long steps = static_cast<long>(std::ceil(t_end / dt));
  std::vector<double> ts, lnE;
  for (long q = 0; q <= steps; ++q) {
    if (q > 0) fluid.step(s, acc, t_end / steps);
    const double t = q * t_end / steps;
    double e = 0.0;
    for (const Vec3& v : s.v) e += 0.5 * fp.mass * v.squaredNorm();
    if (t >= 0.1 * t_end) {
      ts.push_back(t);
      lnE.push_back(std::log(e));
    }
  }
  TaylorGreenRun r;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.rate_ratio = -fit_line(ts, lnE).slope / (4.0 * nu * k * k);
  r.particles = static_cast<long>(s.x.size());
  r.steps = steps;
  return r;
}

// Start-up of plane Couette flow: fluid between walls at z = 0 and L (moving at -V, +V along x),
// at rest at t = 0, nu = eta / rho. Series solution (separation of variables):
//   u(z, t) = V (2 z/L - 1) + sum_{n even} 4V/(n pi) sin(n pi z/L) exp(-nu (n pi/L)^2 t).
double couette_series(double z, double t, double L, double V, double nu) {
  double u = V * (2.0 * z / L - 1.0);
  for (int n = 2; n <= 4000; n += 2) {
    const double decay = std::exp(-nu * (n * kPi / L) * (n * kPi / L) * t);
    if (decay < 1e-18) break;
    u += 4.0 * V / (n * kPi) * std::sin(n * kPi * z / L) * decay;
  }
  return u;
}

struct ChannelRun {
  std::vector<double> times, profile_err;  // max over layers |<v_x> - u| / V at each time
  double wall_stress_ratio = 0.0, density_dev = 0.0, seconds = 0.0;
  double centre_ratio = 0.0;  // centre-line <v_x> / V at the last check time
  long particles = 0, steps = 0;
};

// Plane Poiseuille flow: walls at rest, body force g along x; steady u = g z (L - z) / (2 nu),
// centre-line g L^2 / (8 nu); from rest the modes decay as exp(-nu (n pi / L)^2 t) (n odd), so
// by t = 2 L^2/nu the flow is steady to e^-20.
double poiseuille_steady(double z, double L, double g, double nu) {
  return g * z * (L - z) / (2.0 * nu);
}

// Channel flow between walls at z = 0, L (fluid at rest at t = 0): plane Couette with the walls
// at -V, +V (poiseuille = false), or body-force-driven Poiseuille with walls at rest and the
// body force set so that the centre-line speed is V (poiseuille = true). The error is the max
// over layers of |<v_x> - u| / V against the series (Couette) or the steady profile (Poiseuille,
// meaningful at the steady check time only).
ChannelRun channel_flow(int nz, const std::vector<double>& check_times, double beta_max,
                        bool poiseuille = false) {
  const double L = 1.0, V = 1.0, nu = 1.0, rho0 = 1.0, c = 10.0 * V, dx = L / nz;
  const double g = poiseuille ? 8.0 * nu * V / (L * L) : 0.0;
  const int nxy = 10, nw = 4;  // wall layers: 4 dx = r_c thick
  Box box;
  box.length = Vec3(nxy * dx, nxy * dx, (nz + 2 * nw) * dx);
  box.periodic = {true, true, false};
  FluidParams fp;
  fp.walls = true;
  fp.wall_z[0] = nw * dx;
  fp.wall_z[1] = (nw + nz) * dx;
  fp.wall_speed = poiseuille ? 0.0 : V;
  fp.beta_max = beta_max;
  fp.body_force = Vec3(g, 0.0, 0.0);
  FluidState s;
  for (int i = 0; i < nxy; ++i)
    for (int j = 0; j < nxy; ++j)
      for (int l = 0; l < nz + 2 * nw; ++l) {
        s.x.emplace_back((i + 0.5) * dx, (j + 0.5) * dx, (l + 0.5) * dx);
        const int side = l < nw ? 0 : (l >= nw + nz ? 1 : -1);
        s.wall.push_back(side);
        s.v.emplace_back(side < 0 ? 0.0 : (side == 0 ? -fp.wall_speed : fp.wall_speed), 0.0, 0.0);
      }
  const QuinticSpline kernel(4.0 * dx / 3.0);
  fp.mass = rho0 * dx * dx * dx;
  fp.eta = nu * rho0;
  fp.eos.c = c;
  {
    std::vector<double> d;
    VerletList nl(kernel.support(), 0.3 * dx);
    nl.update(box, s.x, true);
    sph_number_density(box, s.x, nl.pairs(), kernel, d);
    fp.eos.rho_ref = fp.mass * d[(nw + nz / 2)];  // an interior fluid particle of column 0
  }
  fp.eos.p_background = 0.01 * rho0 * V * V;
  SphFluid<QuinticSpline> fluid(fp, kernel, box, dx);
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<Vec3> acc;
  fluid.accelerations(s, acc);
  const double dt0 = fluid.stable_dt(c, rho0, acc);
  ChannelRun out;
  double t = 0.0;
  long steps = 0;
  for (double tc : check_times) {
    const long n = std::max(1L, static_cast<long>(std::ceil((tc - t) / dt0)));
    for (long q = 0; q < n; ++q) fluid.step(s, acc, (tc - t) / n);
    steps += n;
    t = tc;
    std::vector<double> sum(nz, 0.0), cnt(nz, 0.0);
    double dev = 0.0;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (s.is_wall(i)) continue;
      const int l = std::clamp(static_cast<int>((s.x[i].z() - fp.wall_z[0]) / dx), 0, nz - 1);
      sum[l] += s.v[i].x();
      cnt[l] += 1.0;
      dev = std::max(dev, std::abs(fp.mass * s.d[i] / fp.eos.rho_ref - 1.0));
    }
    double err = 0.0;
    for (int l = 0; l < nz; ++l)
      if (cnt[l] > 0)
        err = std::max(err, std::abs(sum[l] / cnt[l] -
                                     (poiseuille ? poiseuille_steady((l + 0.5) * dx, L, g, nu)
                                                 : couette_series((l + 0.5) * dx, t, L, V, nu))) /
                                V);
    out.times.push_back(t);
    out.profile_err.push_back(err);
    const int mid = nz / 2;  // layers mid - 1 and mid straddle the centre line
    if (cnt[mid] > 0 && cnt[mid - 1] > 0) {
      const double zc = 0.5 * L, z1 = (mid - 0.5) * dx;
      // the two central layers sit at z_c -+ dx/2: correct them to the centre with the profile
      const double corr =
          poiseuille ? poiseuille_steady(zc, L, g, nu) - poiseuille_steady(z1, L, g, nu) : 0.0;
      out.centre_ratio = (0.5 * (sum[mid] / cnt[mid] + sum[mid - 1] / cnt[mid - 1]) + corr) / V;
    }
    out.density_dev = std::max(out.density_dev, dev);
  }
  // wall shear stress: the fluid's force on the walls per area against eta 2V/L (steady)
  const double area = box.length.x() * box.length.y();
  const double sigma = 0.5 * (s.wall_force[0].x() - s.wall_force[1].x()) / area;
  out.wall_stress_ratio = sigma / (fp.eta * 2.0 * V / L);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.particles = static_cast<long>(s.x.size());
  out.steps = steps;
  return out;
}

}  // namespace

// Checked with the wall treatment as specified (Morris extrapolation, beta <= 1.5, physics.md
// 2.4). With the cap, every wall particle of a fluid particle in the first layers gets beta = 1.5
// (1 + s_B/s_a >= 2 there), which acts as a partial slip of ~0.25 dx: at L_z/dx = 20 the steady
// profile is off by 2.3 % and the wall stress by 2.4 %, so this case does not pass yet. The same
// run without the cap is reported alongside (profile error 9e-5, stress 0.996).
std::vector<CaseResult> case_sph_couette(bool quick, const std::string&) {
  const std::string name = "sph_couette";
  const std::vector<double> times =
      quick ? std::vector<double>{0.05, 0.2} : std::vector<double>{0.05, 0.2, 1.0, 2.0};
  std::vector<CaseResult> rows;
  for (const double beta_max : {1.5, 1e9}) {
    const bool spec = beta_max < 2.0;
    const std::string tag = spec ? "beta_max 1.5" : "no beta cap (report)";
    const ChannelRun r = channel_flow(20, times, beta_max);
    const std::string cost = fmt::format(
        "L_z/dx = 20, quintic r_c = 4 dx, Mach 0.1; {} particles (walls included), {} steps, "
        "{:.1f} s",
        r.particles, r.steps, r.seconds);
    auto row = [&](const std::string& metric, double value, double ref, double tol, bool relative) {
      if (!spec) return report(name, tag + ": " + metric, value, ref, cost);
      return relative ? check_rel(name, tag + ": " + metric, value, ref, tol, cost)
                      : check_abs(name, tag + ": " + metric, value, ref, tol, cost);
    };
    for (std::size_t q = 0; q < times.size(); ++q) {
      const bool steady = times[q] >= 2.0;
      rows.push_back(row(fmt::format("{} max |<v_x> - series| / V_w at t = {:g} L^2/nu",
                                     steady ? "steady" : "start-up", times[q]),
                         r.profile_err[q], 0.0, steady ? 0.01 : 0.03, false));
    }
    if (!quick)
      rows.push_back(row("steady wall shear stress / (eta 2 V_w / L_z)", r.wall_stress_ratio, 1.0,
                         0.01, true));
    rows.push_back(row("max |rho/rho_ref - 1|", r.density_dev, 0.0, 0.01, false));
    if (!quick) {
      // resolution study: L_z/dx = 10 against 20 (steady), the first entries of the
      // accuracy-versus-cost table
      const ChannelRun c = channel_flow(10, {2.0}, beta_max);
      const double e10 = std::abs(c.wall_stress_ratio - 1.0),
                   e20 = std::abs(r.wall_stress_ratio - 1.0);
      rows.push_back(report(
          name, tag + ": L_z/dx = 10 steady wall stress / (eta 2 V_w / L_z)", c.wall_stress_ratio,
          1.0, fmt::format("{} particles, {} steps, {:.1f} s", c.particles, c.steps, c.seconds)));
      rows.push_back(report(name, tag + ": observed order of the wall-stress error, 10 -> 20",
                            std::log(e10 / e20) / std::log(2.0), 1.0, "log2 of the error ratio"));
    }
  }
  return rows;
}

// Same wall treatment as sph_couette (beta_max 1.5 checked, the uncapped run reported).
std::vector<CaseResult> case_sph_poiseuille(bool quick, const std::string&) {
  const std::string name = "sph_poiseuille";
  const std::vector<double> times{quick ? 0.5 : 2.0};
  std::vector<CaseResult> rows;
  for (const double beta_max : {1.5, 1e9}) {
    const bool spec = beta_max < 2.0;
    const std::string tag = spec ? "beta_max 1.5" : "no beta cap (report)";
    const ChannelRun r = channel_flow(20, times, beta_max, true);
    const std::string cost = fmt::format(
        "L_z/dx = 20, quintic r_c = 4 dx, Mach 0.1, Re 1; {} particles, {} steps, {:.1f} s",
        r.particles, r.steps, r.seconds);
    if (quick) {  // not yet steady: a finite, bounded flow only
      rows.push_back(check_true(name, tag + ": finite flow at t = 0.5 L^2/nu",
                                std::isfinite(r.centre_ratio) && r.centre_ratio < 1.05, cost));
      continue;
    }
    auto row = [&](const std::string& metric, double value, double ref, double tol) {
      return spec ? check_abs(name, tag + ": " + metric, value, ref, tol, cost)
                  : report(name, tag + ": " + metric, value, ref, cost);
    };
    rows.push_back(row("steady max |<v_x> - u| / u_centre", r.profile_err[0], 0.0, 0.01));
    rows.push_back(row("centre-line velocity / g L^2/(8 nu)", r.centre_ratio, 1.0, 0.01));
    rows.push_back(row("max |rho/rho_ref - 1|", r.density_dev, 0.0, 0.01));
  }
  return rows;
}

std::vector<CaseResult> case_sph_taylor_green(bool quick, const std::string&) {
  const std::string name = "sph_taylor_green";
  std::vector<CaseResult> rows;
  const std::vector<int> res = quick ? std::vector<int>{24} : std::vector<int>{24, 48, 96};
  std::vector<double> errs;
  for (int n : res) {
    const TaylorGreenRun r = taylor_green<QuinticSpline>(n, 4.0, 1.0 / 3.0);
    errs.push_back(std::abs(r.rate_ratio - 1.0));
    CaseResult row =
        check_abs(name, fmt::format("decay rate / analytic, L/dx = {} (quintic, r_c = 4 dx)", n),
                  r.rate_ratio, 1.0, 0.03,
                  fmt::format("Re 10, Mach 0.1; {} particles, {} steps, {:.1f} s", r.particles,
                              r.steps, r.seconds));
    row.wall_seconds = r.seconds;
    rows.push_back(row);
  }
  for (std::size_t q = 1; q < errs.size(); ++q)
    rows.push_back(report(name, fmt::format("observed order L/dx {} -> {}", res[q - 1], res[q]),
                          std::log(errs[q - 1] / errs[q]) / std::log(2.0), 2.0,
                          "log2 of the error ratio at halved dx"));
  return rows;
}

std::vector<CaseResult> case_sph_kernel(bool quick, const std::string&) {
  const std::string name = "sph_kernel";
  std::vector<CaseResult> rows;
  for (double h : {1.0, 0.3}) {
    for (auto& r : check_kernel<QuinticSpline>(name, h, quick)) rows.push_back(r);
    for (auto& r : check_kernel<WendlandC2>(name, h, quick)) rows.push_back(r);
  }
  // the often-quoted quintic constant 3/(359 pi h^3) against the exact 1/(120 pi h^3)
  rows.push_back(report(name, "quintic: 3/(359 pi) vs exact 1/(120 pi) (ratio)",
                        (3.0 / 359.0) / (1.0 / 120.0), 1.0,
                        "physics.md 2.1: the textbook constant is 0.28 % off; not used"));
  return rows;
}

}  // namespace sphlub
