// Validation cases of the SPH building blocks (physics.md 2).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <chrono>
#include <cstdlib>
#include <limits>
#include "core/constants.hpp"

#include "kernels/kernels.hpp"
#include "observables/statistics.hpp"
#include "sim/fluid_run.hpp"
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

// One run of a shipped fluid scene at another resolution: n lattice spacings across the scene's
// L_z (channels) or L_x (Taylor-Green), the periodic extent across the flow kept at 10 dx (>= 2
// (r_c + skin)), so the cost grows as n^3 (particles n, steps n^2 from the viscous criterion).
struct Resolution {
  std::vector<std::string> overrides;
  double dx = 0.0;
};

Resolution resolution(const std::string& scene, int n, double beta_max) {
  const Scene base = load_scene(scene);
  const bool tg = !base.walls.enabled;
  const double span = tg ? base.box.length.x() : base.box.length.z(), dx = span / n;
  Resolution r;
  r.dx = dx;
  const std::string lz = fmt::format("{:.17g}", tg ? 10.0 * dx : span);
  const std::string lxy = fmt::format("{:.17g}", tg ? span : 10.0 * dx);
  r.overrides = {fmt::format("fluid.dx={:.17g}", dx),
                 fmt::format("box.length=[{}, {}, {}]", lxy, lxy, lz)};
  if (!tg)
    r.overrides.push_back(std::isinf(beta_max) ? "fluid.wall_beta_max=inf"
                                               : fmt::format("fluid.wall_beta_max={:g}", beta_max));
  return r;
}

struct FlowRun {
  std::vector<double> times, profile_err;  // max layer error / U_ref at each check time
  double wall_stress_ratio = 0.0;          // mean wall stress / analytic, at the last time
  double bulk_stress_ratio = 0.0;          // Couette: sigma / (eta gdot_bulk)
  double slip_dx = 0.0;                    // Couette: slip length of the bulk line, in dx
  double curvature_ratio = 0.0;            // Poiseuille: fitted u'' / (-g/nu)
  double force_balance = 0.0;              // Poiseuille: wall forces / body force
  double centre_ratio = 0.0;               // Poiseuille: centre-line <v_x> / series
  double decay_ratio = 0.0;                // Taylor-Green
  double density_dev = 0.0, seconds = 0.0;
  long particles = 0, steps = 0;
  int n = 0;
};

// Runs `scene` at n spacings to each check time (in viscous times L^2/nu for channels, in run
// times for Taylor-Green) and measures the profile error there.
FlowRun run_flow(const std::string& scene, int n, double beta_max,
                 const std::vector<double>& check_times) {
  const Resolution res = resolution(scene, n, beta_max);
  const Scene sc = load_scene(scene, res.overrides);
  const auto t0 = std::chrono::steady_clock::now();
  FluidRun run(sc);
  const FluidDerived& d = run.derived();
  FlowRun out;
  out.n = n;
  const double t_unit =
      sc.walls.enabled ? sc.box.length.z() * sc.box.length.z() / d.nu : d.run_time;
  std::vector<double> ts, lnE;  // Taylor-Green: every step
  auto record_energy = [&] {
    const FluidSample q = run.sample();
    out.density_dev = std::max(out.density_dev, q.density_dev);
    if (q.time >= 0.1 * d.run_time) {
      ts.push_back(q.time);
      lnE.push_back(std::log(q.kinetic));
    }
  };
  record_energy();
  for (double tc : check_times) {
    if (sc.walls.enabled) {
      run.advance_to(tc * t_unit);
    } else {
      while (run.time() < tc * t_unit * (1.0 - 1e-12)) {
        run.step();
        record_energy();
      }
    }
    const FluidProfile p = run.profile();
    out.times.push_back(run.time() / t_unit);
    out.profile_err.push_back(p.max_error() / d.u_ref);
    out.density_dev = std::max(out.density_dev, run.sample().density_dev);
  }
  const FluidSample q = run.sample();
  const FluidProfile p = run.profile();
  const double L = sc.box.length.z(), area = sc.box.length.x() * sc.box.length.y();
  if (sc.walls.enabled) {
    out.wall_stress_ratio = 0.5 * (q.sigma[0] + q.sigma[1]) / q.sigma_analytic;
    const ChannelFlow ch = run.channel();
    if (ch.g == 0.0) {
      // the bulk line (middle 60 %): sigma / (eta gdot_bulk), and the slip length at the walls
      std::vector<double> z, v;
      for (std::size_t l = 0; l < p.coord.size(); ++l)
        if (p.coord[l] > 0.2 * L && p.coord[l] < 0.8 * L) {
          z.push_back(p.coord[l]);
          v.push_back(p.value[l]);
        }
      const LineFit f = fit_line(z, v);
      out.bulk_stress_ratio = 0.5 * (q.sigma[0] + q.sigma[1]) / (d.eta * f.slope);
      out.slip_dx = (ch.V - (f.intercept + f.slope * L)) / f.slope / d.dx;
    } else {
      // u = A + B z (L - z) over every layer: B against g/(2 nu) (A is the wall slip velocity)
      std::vector<double> zz, v;
      for (std::size_t l = 0; l < p.coord.size(); ++l) {
        zz.push_back(p.coord[l] * (L - p.coord[l]));
        v.push_back(p.value[l]);
      }
      out.curvature_ratio = fit_line(zz, v).slope / (ch.g / (2.0 * ch.nu));
      // the two middle layers straddle the centre line at -+dx/2: each corrected to the centre
      // with the series' own difference
      const std::size_t mid = p.coord.size() / 2;
      const double t = run.time(), zc = 0.5 * L;
      const double corr = ch.velocity(zc, t) - ch.velocity(p.coord[mid], t);
      out.centre_ratio = (0.5 * (p.value[mid] + p.value[mid - 1]) + corr) / ch.velocity(zc, t);
      // steady momentum balance: the walls take the whole body force rho g L_z A
      out.force_balance = (q.sigma[0] - q.sigma[1]) * area / (d.rho * ch.g * L * area);
    }
  } else if (ts.size() >= 2) {
    out.decay_ratio = -fit_line(ts, lnE).slope / run.taylor_green().energy_rate();
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.particles = d.n_fluid + d.n_wall;
  out.steps = run.step_count();
  return out;
}

CaseResult with_cost(CaseResult r, const FlowRun& f) {
  r.wall_seconds = f.seconds;
  r.particles = f.particles;
  r.steps = f.steps;
  return r;
}

// A row of a channel case: checked at the specified resolution L_z/dx = 20, reported at the
// others (the convergence study), with the run's cost.
CaseResult channel_row(const std::string& name, const std::string& tag, const FlowRun& r,
                       const std::string& metric, double value, double ref, double tol,
                       bool relative, const std::string& detail) {
  const std::string m = fmt::format("{}, L_z/dx {}: {}", tag, r.n, metric);
  if (r.n != 20) return with_cost(report(name, m, value, ref, detail), r);
  return with_cost(relative ? check_rel(name, m, value, ref, tol, detail)
                            : check_abs(name, m, value, ref, tol, detail),
                   r);
}

double observed_order(double e_coarse, double e_fine) {
  return std::log(e_coarse / e_fine) / std::log(2.0);
}

// The wall cases at beta_max = 1.5 (as specified) and without the cap. The cap gives every wall
// particle seen by the first fluid layers beta = 1.5 (there 1 + s_B/s_a >= 2), a partial slip
// of about 0.25 dx: against the no-slip analytic solution that is an O(dx) error (2.3 % at
// L_z/dx = 20), above the 1 % target. What a rheometer measures is unaffected: the wall stress
// over eta times the bulk shear rate (Couette), the bulk curvature and the force balance
// (Poiseuille) are checked at the cap. ARCHITECTURE.md, "SPH walls".
const double kNoCap = std::numeric_limits<double>::infinity();

std::string cap_tag(double beta_max) {
  return std::isinf(beta_max) ? "no cap" : fmt::format("beta_max {:g}", beta_max);
}

}  // namespace

namespace {

// The channel-flow cases' common loop: for both caps (none, MCF's 1.5) the scene at each
// resolution (L_z/dx 10, 20, 40; quick: 20); `per_run(tag, beta_max, run, rows)` adds a run's
// rows; then per pair of successive resolutions the observed order of the steady profile error
// and what `per_pair(tag, coarse, fine, rows)` adds.
template <class PerRun, class PerPair>
std::vector<CaseResult> channel_case(const std::string& name, bool quick,
                                     const std::vector<double>& times, PerRun per_run,
                                     PerPair per_pair) {
  std::vector<CaseResult> rows;
  const std::vector<int> res = quick ? std::vector<int>{20} : std::vector<int>{10, 20, 40};
  for (const double beta_max : {kNoCap, 1.5}) {
    const std::string tag = cap_tag(beta_max);
    std::vector<FlowRun> runs;
    for (int n : res) runs.push_back(run_flow(name, n, beta_max, times));
    for (const FlowRun& r : runs) per_run(tag, beta_max, r, rows);
    for (std::size_t k = 1; k < runs.size(); ++k) {
      rows.push_back(
          report(name,
                 fmt::format("{}: observed order of the steady profile error, L_z/dx {} -> {}", tag,
                             runs[k - 1].n, runs[k].n),
                 observed_order(runs[k - 1].profile_err.back(), runs[k].profile_err.back()), 1.0,
                 "log2 of the error ratio at halved dx"));
      per_pair(tag, runs[k - 1], runs[k], rows);
    }
  }
  return rows;
}

}  // namespace

std::vector<CaseResult> case_sph_couette(bool quick, const std::string&) {
  const std::string name = "sph_couette";
  const std::vector<double> times{0.05, 0.2, 1.0};  // viscous times L_z^2/nu; 1.0 is steady
  auto per_run = [&](const std::string& tag, double beta_max, const FlowRun& r,
                     std::vector<CaseResult>& rows) {
    auto row = [&](const std::string& metric, double value, double ref, double tol, bool relative) {
      return channel_row(name, tag, r, metric, value, ref, tol, relative,
                         "plane Couette start-up, series solution "
                         "(src/observables/analytic_flows.hpp); quintic r_c = 4 dx, Mach 0.1, "
                         "Espanol-Revenga");
    };
    // against the no-slip solution: checked without the cap, and at the cap in the full run
    // (where it misses; see above)
    const bool noslip_checked = std::isinf(beta_max) || !quick;
    for (std::size_t q = 0; q < times.size(); ++q) {
      const std::string m = fmt::format("max |<v_x> - series| / V_w, t = {:g} L^2/nu", times[q]);
      if (noslip_checked) rows.push_back(row(m, r.profile_err[q], 0.0, 0.03, false));
    }
    if (noslip_checked) {
      rows.push_back(
          row("steady profile error / V_w (t = L^2/nu)", r.profile_err.back(), 0.0, 0.01, false));
      rows.push_back(
          row("steady wall stress / (eta 2 V_w / L_z)", r.wall_stress_ratio, 1.0, 0.01, true));
    }
    rows.push_back(row("wall stress / (eta gdot_bulk), bulk = middle 60 %", r.bulk_stress_ratio,
                       1.0, 0.01, true));
    rows.push_back(with_cost(
        report(name, fmt::format("{}, L_z/dx {}: slip length of the bulk line / dx", tag, r.n),
               r.slip_dx, 0.0, "(V_w - u_fit(L_z)) / gdot_bulk"),
        r));
    rows.push_back(row("max |rho/rho_ref - 1|", r.density_dev, 0.0, 0.01, false));
  };
  auto per_pair = [&](const std::string& tag, const FlowRun& coarse, const FlowRun& fine,
                      std::vector<CaseResult>& rows) {
    rows.push_back(
        report(name,
               fmt::format("{}: observed order of the wall-stress error, L_z/dx {} -> {}", tag,
                           coarse.n, fine.n),
               observed_order(std::abs(coarse.wall_stress_ratio - 1.0),
                              std::abs(fine.wall_stress_ratio - 1.0)),
               1.0, "log2 of the error ratio at halved dx"));
  };
  return channel_case(name, quick, times, per_run, per_pair);
}

std::vector<CaseResult> case_sph_poiseuille(bool quick, const std::string&) {
  const std::string name = "sph_poiseuille";
  const std::vector<double> times{1.0};  // L_z^2/nu; the series includes the e^-9.9 remainder
  auto per_run = [&](const std::string& tag, double beta_max, const FlowRun& r,
                     std::vector<CaseResult>& rows) {
    auto row = [&](const std::string& metric, double value, double ref, double tol, bool relative) {
      return channel_row(name, tag, r, metric, value, ref, tol, relative,
                         "body-force-driven start-up, series solution "
                         "(src/observables/analytic_flows.hpp); quintic r_c = 4 dx, Mach 0.1");
    };
    if (std::isinf(beta_max) || !quick) {
      rows.push_back(
          row("steady max |<v_x> - u| / u_centre", r.profile_err.back(), 0.0, 0.01, false));
      rows.push_back(row("centre-line velocity / series (g L^2/(8 nu) when steady)", r.centre_ratio,
                         1.0, 0.01, true));
    }
    rows.push_back(row("fitted curvature of u = A + B z(L-z): B / (g/(2 nu))", r.curvature_ratio,
                       1.0, 0.01, true));
    rows.push_back(
        row("wall forces / body force (momentum balance)", r.force_balance, 1.0, 0.01, true));
    rows.push_back(row("max |rho/rho_ref - 1|", r.density_dev, 0.0, 0.01, false));
  };
  auto no_more = [](const std::string&, const FlowRun&, const FlowRun&, std::vector<CaseResult>&) {
  };
  return channel_case(name, quick, times, per_run, no_more);
}

std::vector<CaseResult> case_sph_taylor_green(bool quick, const std::string&) {
  const std::string name = "sph_taylor_green";
  std::vector<CaseResult> rows;
  const std::vector<int> res = quick ? std::vector<int>{24} : std::vector<int>{24, 48, 96};
  std::vector<FlowRun> runs;
  for (int n : res) {
    const FlowRun r = run_flow("sph_taylor_green", n, kNoCap, {1.0});
    runs.push_back(r);
    rows.push_back(with_cost(
        check_abs(name, fmt::format("decay rate / 4 nu k^2, L/dx = {}", n), r.decay_ratio, 1.0,
                  0.03,
                  "ln E fitted over [0.1, 1] / (nu k^2); Re 10, Mach 0.1, quintic r_c = 4 dx, "
                  "p_b = 0.01 rho U^2"),
        r));
    rows.push_back(with_cost(
        report(name, fmt::format("L/dx = {}: max |mode amplitude - analytic| / U at the end", n),
               r.profile_err.back(), 0.0,
               "sum v_x sin kx / sum sin^2 kx in layers along y vs U e^{-2 nu k^2 t} cos ky"),
        r));
  }
  for (std::size_t k = 1; k < runs.size(); ++k)
    rows.push_back(report(name,
                          fmt::format("observed order of the decay-rate error, L/dx {} -> {}",
                                      runs[k - 1].n, runs[k].n),
                          observed_order(std::abs(runs[k - 1].decay_ratio - 1.0),
                                         std::abs(runs[k].decay_ratio - 1.0)),
                          2.0, "log2 of the error ratio at halved dx"));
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
