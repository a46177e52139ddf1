// Validation cases on one or two spheres: resistance formulas, overdamped approach, stability.
#include <fmt/format.h>
#include <chrono>
#include <cmath>

#include "core/constants.hpp"
#include "core/error.hpp"
#include "effects/lubrication.hpp"
#include "effects/repulsion.hpp"
#include "reference/exact_resistance.hpp"
#include "validation/case_util.hpp"
#include "validation/cases.hpp"

namespace sphlub {

namespace {

// Force and torque on sphere 0 from lubrication for two equal unit spheres at gap s along x,
// with given velocities.
struct PairEval {
  Vec3 f0, t0, t1;
  double gap;  // the gap as the code computes it from the positions (round-off included)
};
PairEval eval_pair(const Lubrication& lub, double s, const Vec3& v0, const Vec3& v1, const Vec3& w0,
                   const Vec3& w1) {
  Geometry geo;
  geo.box.length = Vec3(50, 50, 50);
  Spheres sp;
  sp.add(Vec3(1.0, 25, 25), 1.0, 1.0, v0, w0);
  sp.add(Vec3(3.0 + s, 25, 25), 1.0, 1.0, v1, w1);
  ForceComponent c;
  c.reset(2);
  lub.compute(geo, sp, {{0, 1}}, c);
  return {c.force[0], c.torque[0], c.torque[1], (sp.x[1] - sp.x[0]).norm() - 2.0};
}

std::string two_sphere_scene(double density, const std::string& effects, double dt, long steps,
                             const std::string& integrator = "splitting") {
  return fmt::format(R"(
[box]
length = [20.0, 20.0, 20.0]
[spheres]
source = "packing"
n = 1
density = {}
velocities = "zero"
{}
[integrator]
type = "{}"
dt = {}
[neighbor]
skin = 0.3
[run]
steps = {}
[output]
progress = false
)",
                     density, effects, integrator, dt, steps);
}

}  // namespace

std::vector<CaseResult> case_two_sphere_resistance(bool /*quick*/, const std::string&) {
  const std::string name = "two_sphere_resistance";
  std::vector<CaseResult> rows;
  const double gaps[] = {0.5, 0.2, 0.1, 0.05, 0.02, 0.01, 0.005, 0.001, 1e-4};
  const double six_pi = 6.0 * kPi;
  SolventRheology newt;
  // each model against its formula, written here independently of the effect's code
  double worst_sq = 0.0, worst_sl = 0.0, worst_sh = 0.0, worst_pu = 0.0, worst_wall = 0.0;
  for (const char* model : {"squeeze", "squeeze+log", "ball_melrose"}) {
    LubricationParams p;
    p.model = model;
    p.h_cut = 0.9;
    p.h_min = 1e-6;
    Lubrication lub(p, newt);
    for (double s_nominal : gaps) {
      double s = s_nominal;
      // squeeze: spheres approaching at relative speed V = 1 along the line of centres
      const PairEval e =
          eval_pair(lub, s_nominal, Vec3(0.5, 0, 0), Vec3(-0.5, 0, 0), Vec3::Zero(), Vec3::Zero());
      s = e.gap;  // formula at the gap the code sees: the check is of the formula, not of round-off
      const double expect_sq = six_pi * (std::string(model) == "squeeze"
                                             ? 1.0 / (4.0 * s)
                                             : 1.0 / (4.0 * s) + (9.0 / 40.0) * std::log(1.0 / s));
      const double rel = std::abs(-e.f0.x() - expect_sq) / expect_sq;
      (std::string(model) == "squeeze" ? worst_sq : worst_sl) =
          std::max(std::string(model) == "squeeze" ? worst_sq : worst_sl, rel);
      if (std::string(model) == "ball_melrose") {
        // shear: sliding along y at relative surface speed 1, no spin
        const PairEval t =
            eval_pair(lub, s, Vec3(0, 0.5, 0), Vec3(0, -0.5, 0), Vec3::Zero(), Vec3::Zero());
        const double expect_sh = six_pi * (1.0 / 6.0) * std::log(1.0 / s);
        worst_sh = std::max(worst_sh, std::abs(-t.f0.y() - expect_sh) / expect_sh);
        // pump: relative spin about y, no translation; torque beyond the contact-force torque
        const PairEval w =
            eval_pair(lub, s, Vec3::Zero(), Vec3::Zero(), Vec3(0, 1, 0), Vec3::Zero());
        const double a_sh = six_pi * (1.0 / 6.0) * std::log(1.0 / s);
        // contact point of sphere 0 is x_l = +a e_x (towards sphere 1); its surface velocity
        // w0 x x_l gives the shear force -a_sh u at x_l and the torque x_l x F
        const Vec3 x_l(1, 0, 0);
        const Vec3 u = Vec3(0, 1, 0).cross(x_l);
        const Vec3 t_contact = x_l.cross(-a_sh * u);
        const double expect_pu = 8.0 * kPi * (3.0 / 160.0) * std::log(1.0 / s);
        worst_pu = std::max(worst_pu, std::abs(-(w.t0 - t_contact).y() - expect_pu) / expect_pu);
      }
    }
    // sphere-wall normal law
    for (double d : {0.5, 0.1, 0.01, 0.001}) {
      Geometry geo;
      geo.box.length = Vec3(10, 10, 10);
      geo.box.periodic = {true, true, false};
      geo.walls.enabled = true;
      Spheres sp;
      sp.add(Vec3(5, 5, 1.0 + d), 1.0, 1.0, Vec3(0, 0, -1));
      const double dd = sp.x[0].z() - 1.0;
      ForceComponent c;
      c.reset(1);
      lub.compute(geo, sp, {}, c);
      const double expect =
          six_pi *
          (std::string(model) == "squeeze" ? 1.0 / dd : 1.0 / dd + 0.2 * std::log(1.0 / dd));
      worst_wall = std::max(worst_wall, std::abs(c.force[0].z() - expect) / expect);
    }
  }
  const std::string how =
      "max relative error over gaps 1e-4..0.5 a vs the formula of physics.md 3.1";
  rows.push_back(check_abs(name, "squeeze 6pi eta a/(4 xi)", worst_sq, 0.0, 1e-12, how));
  rows.push_back(check_abs(name, "squeeze+log +(9/40) ln(1/xi)", worst_sl, 0.0, 1e-12, how));
  rows.push_back(check_abs(name, "ball_melrose shear (1/6) ln(1/xi)", worst_sh, 0.0, 1e-12, how));
  rows.push_back(
      check_abs(name, "ball_melrose pump 8pi a^3 (3/160) ln", worst_pu, 0.0, 1e-12, how));
  rows.push_back(check_abs(name, "sphere-wall a/d + (1/5) ln(a/d)", worst_wall, 0.0, 1e-12, how));
  // the exact series against the table of physics.md 4.2 (computed there independently)
  const double table_s[] = {1.0, 0.5, 0.2, 0.1, 0.05, 0.02, 0.01, 0.005, 0.001};
  const double table_f[] = {1.0193, 1.3862, 2.3128, 3.7066, 6.3556,
                            14.057, 26.711, 51.866, 252.227};
  double worst = 0.0;
  for (int k = 0; k < 9; ++k) {
    worst =
        std::max(worst, std::abs(two_sphere_squeeze_exact(table_s[k]) - table_f[k]) / table_f[k]);
  }
  rows.push_back(
      check_abs(name, "exact series vs table (9 gaps)", worst, 0.0, 1e-4,
                "bispherical series (reference/exact_resistance) vs physics.md 4.2, 5 digits"));
  // deviation of each model from the exact value per gap (reported)
  for (double s : {0.5, 0.1, 0.01, 0.001}) {
    const double ex = two_sphere_squeeze_exact(s);
    rows.push_back(report(name, fmt::format("squeeze/exact at s = {}", s), (1.0 / (4.0 * s)) / ex,
                          1.0, "model F / exact F"));
    rows.push_back(report(name, fmt::format("squeeze+log/exact at s = {}", s),
                          (1.0 / (4.0 * s) + 0.225 * std::log(1.0 / s)) / ex, 1.0,
                          "model F / exact F"));
  }
  return rows;
}

std::vector<CaseResult> case_squeeze_approach(bool quick, const std::string&) {
  const std::string name = "squeeze_approach";
  std::vector<CaseResult> rows;
  const double s0 = 0.2, s_end = 0.02, F = 1.0, density = 1e-3;
  const double T = 6.0 * kPi / 4.0 / F;  // s(t) = s0 exp(-t/T), from F = 6 pi eta (a/2)^2 V / s
  const double t_end = T * std::log(s0 / s_end);
  const double m = density * 4.0 / 3.0 * kPi, m_r = 0.5 * m;
  const double dt_explicit = 2.0 * m_r / (6.0 * kPi / 4.0 / s_end);  // at the smallest gap
  const double factor = quick ? 50.0 : 20.0;
  const double dt = factor * dt_explicit;
  const long steps = static_cast<long>(std::ceil(t_end / dt));
  Scene sc = inline_scene(name, two_sphere_scene(density, R"(
[[effects]]
type = "lubrication"
model = "squeeze"
h_cut = 1.0
h_min = 1e-6
)",
                                                 dt, steps));
  sc.effects.push_back(std::make_shared<ConstantForce>(0, 1, Vec3(F, 0, 0)));
  Spheres sp;
  sp.add(Vec3(10.0 - 1.0 - 0.5 * s0, 10, 10), 1.0, density);
  sp.add(Vec3(10.0 + 1.0 + 0.5 * s0, 10, 10), 1.0, density);
  Simulation sim(sc, sp);
  double worst = 0.0;
  for (long k = 1; k <= steps; ++k) {
    sim.step();
    const double s = (sim.spheres().x[1] - sim.spheres().x[0]).norm() - 2.0;
    const double t = sim.time();
    if (t > 0.05 * T)
      worst = std::max(worst, std::abs(s - s0 * std::exp(-t / T)) / (s0 * std::exp(-t / T)));
  }
  const double tau_inertia = m_r / (6.0 * kPi / 4.0 / s0);
  rows.push_back(check_abs(name, "max rel. gap error, s/a 0.2 -> 0.02", worst, 0.0, 0.01,
                           "vs s0 exp(-t F/(6 pi eta a^2/4)) (overdamped squeeze)"));
  rows.push_back(check_true(name, fmt::format("dt / explicit limit = {:.0f} >= 10", factor),
                            factor >= 10.0, "explicit limit 2 m_r/a_sq at the smallest gap"));
  rows.push_back(check_true(name, fmt::format("Stokes number {:.1e} <= 1e-3", tau_inertia / T),
                            tau_inertia / T <= 1e-3, "m_r/a_sq(s0) over the approach time"));
  return rows;
}

std::vector<CaseResult> case_sphere_wall_approach(bool quick, const std::string&) {
  const std::string name = "sphere_wall_approach";
  std::vector<CaseResult> rows;
  const double d0 = 0.2, d_end = 0.02, F = 1.0, density = 1e-3;
  // F = 6 pi eta a U [a/d + (1/5) ln(a/d)]  =>  t(d) = (6 pi/F)[ln(d0/d) + (1/5)(g(d0) - g(d))],
  // g(d) = d ln(1/d) + d  (a = eta = 1)
  auto g = [](double d) { return d * std::log(1.0 / d) + d; };
  auto t_of = [&](double d) { return 6.0 * kPi / F * (std::log(d0 / d) + 0.2 * (g(d0) - g(d))); };
  auto d_of = [&](double t) {  // invert the monotone t(d) by bisection
    double lo = 1e-12, hi = d0;
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      (t_of(mid) > t ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  };
  const double t_end = t_of(d_end);
  const double m = density * 4.0 / 3.0 * kPi;
  const double dt_explicit = 2.0 * m / (6.0 * kPi * (1.0 / d_end + 0.2 * std::log(1.0 / d_end)));
  const double factor = quick ? 50.0 : 20.0;
  const double dt = factor * dt_explicit;
  const long steps = static_cast<long>(std::ceil(t_end / dt));
  Scene sc = inline_scene(name, fmt::format(R"(
[box]
length = [10.0, 10.0, 12.0]
periodic = [true, true, false]
[walls]
enabled = true
gdot_star = 0.0
[spheres]
n = 1
density = {}
velocities = "zero"
[[effects]]
type = "lubrication"
model = "squeeze+log"
h_cut = 1.0
h_min = 1e-6
[integrator]
dt = {}
[run]
steps = {}
[output]
progress = false
)",
                                            density, dt, steps));
  sc.effects.push_back(std::make_shared<ConstantForce>(0, -1, Vec3(0, 0, -F)));
  Spheres sp;
  sp.add(Vec3(5, 5, 1.0 + d0), 1.0, density);
  Simulation sim(sc, sp);
  double worst = 0.0;
  for (long k = 1; k <= steps; ++k) {
    sim.step();
    const double d = sim.spheres().x[0].z() - 1.0;
    const double t = sim.time();
    if (t > 0.02 * t_end) worst = std::max(worst, std::abs(d - d_of(t)) / d_of(t));
  }
  rows.push_back(check_abs(name, "max rel. gap error, d/a 0.2 -> 0.02", worst, 0.0, 0.01,
                           "vs the integrated law 6 pi eta a U [a/d + (1/5) ln(a/d)] = F"));
  rows.push_back(check_true(name, fmt::format("dt / explicit limit = {:.0f} >= 10", factor),
                            factor >= 10.0, "explicit limit 2 m/a_n at the smallest gap"));
  return rows;
}

std::vector<CaseResult> case_head_on_stability(bool quick, const std::string&) {
  const std::string name = "head_on_stability";
  std::vector<CaseResult> rows;
  const double V = 20.0, s0 = 0.3, density = 1.0;
  LubricationParams lp;
  lp.h_min = 1e-4;
  const double m = density * 4.0 / 3.0 * kPi;
  const double dt_explicit = Lubrication(lp, SolventRheology()).explicit_limit(1.0, m);
  const double dt = 100.0 * dt_explicit;
  const long steps = quick ? 200 : 1000;
  const std::string effects = R"(
[[effects]]
type = "lubrication"
model = "ball_melrose"
h_cut = 0.5
h_min = 1e-4
[[effects]]
type = "repulsion"
tau_inv = 1e-3
)";
  auto run = [&](const std::string& integrator, double& min_gap, double& max_gain, bool& finite,
                 std::string& why) {
    Scene sc = inline_scene(name, two_sphere_scene(density, effects, dt, steps, integrator));
    Spheres sp;
    sp.add(Vec3(10.0 - 1.0 - 0.5 * s0, 10, 10), 1.0, density, Vec3(V, 0, 0));
    sp.add(Vec3(10.0 + 1.0 + 0.5 * s0, 10, 10), 1.0, density, Vec3(-V, 0, 0));
    min_gap = s0;
    max_gain = -1.0;
    finite = true;
    try {
      Simulation sim(sc, sp);
      const auto* rep = dynamic_cast<const Repulsion*>(sim.force_field().find("repulsion"));
      auto energy = [&]() {
        return kinetic_energy(sim.spheres()) +
               rep->total_energy(sim.geometry(), sim.spheres(), {{0, 1}});
      };
      const double e_start = energy();
      for (long k = 0; k < steps; ++k) {
        const StepStats st = sim.step();
        max_gain = std::max(max_gain, st.implicit_energy_gain);
        const double g = (sim.spheres().x[1] - sim.spheres().x[0]).norm() - 2.0;
        min_gap = std::min(min_gap, g);
        // the total (kinetic + repulsion) energy of a dissipative pair can never exceed its start
        if (integrator == "explicit") max_gain = std::max(max_gain, (energy() - e_start) / e_start);
        if (!std::isfinite(g)) {
          finite = false;
          break;
        }
      }
    } catch (const SimulationError& e) {
      finite = false;
      why = e.what();
    }
  };
  double g_s, e_s, g_e, e_e;
  bool f_s, f_e;
  std::string why_s, why_e;
  run("splitting", g_s, e_s, f_s, why_s);
  run("explicit", g_e, e_e, f_e, why_e);
  rows.push_back(check_true(
      name, fmt::format("splitting: finite, min gap {:.2e} > 0", g_s), f_s && g_s > 0.0,
      fmt::format("dt = 100 x explicit limit {:.3e}; V = {} each; {}", dt_explicit, V, why_s)));
  rows.push_back(
      check_abs(name, "splitting: max KE gain in a lubrication update", std::max(e_s, 0.0), 0.0,
                1e-12, "relative kinetic-energy change over each implicit update must be <= 0"));
  const bool explicit_failed = !f_e || g_e <= 0.0 || e_e > 1e-9;
  rows.push_back(
      check_true(name, "explicit at the same dt fails (expected)", explicit_failed,
                 fmt::format("explicit: finite {}, min gap {:.3e}, energy gain {:.3e} {}", f_e, g_e,
                             e_e, why_e)));
  return rows;
}

}  // namespace sphlub
