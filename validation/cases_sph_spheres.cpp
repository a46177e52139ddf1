// Validation cases of rigid spheres in the SPH fluid (physics.md 2.5, 4.1): the resolved
// hydrodynamics of the boundary-particle spheres, with prescribed sphere motion.
#include <fmt/format.h>

#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/constants.hpp"
#include "effects/lubrication.hpp"
#include "io/scene.hpp"
#include "io/sphere_files.hpp"
#include "observables/analytic_flows.hpp"
#include "observables/statistics.hpp"
#include "reference/exact_resistance.hpp"
#include "sim/fluid_run.hpp"
#include "validation/case_util.hpp"
#include "validation/cases.hpp"

namespace sphlub {

namespace {

// Unit spheres `s` (positions, velocities, angular velocities) in a periodic box on a lattice of
// a/dx spacings per radius, with prescribed motion; extra [fluid] lines appended.
FluidRun* spheres_run(const Vec3& box, const Spheres& s, int a_over_dx,
                      const std::string& fluid_lines, std::unique_ptr<FluidRun>& keep) {
  const double dx = 1.0 / a_over_dx;
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() /
                       fmt::format("sphlub_validation_sphere_{}", static_cast<long>(::getpid()));
  fs::create_directories(dir);
  const std::string csv = (dir / "sphere.csv").string();
  write_sphere_csv(csv, s);
  const std::string toml = fmt::format(R"(
[box]
length = [{0:.17g}, {4:.17g}, {5:.17g}]
periodic = [true, true, true]
[spheres]
source = "csv"
file = "{1}"
velocities = "file"
motion = "prescribed"
[solvent]
eta0 = 1.0
[fluid]
enabled = true
dx = {2:.17g}
density = 1.0
{3}
[run]
steps = 1
[output]
progress = false
trajectory_every = 0
)",
                                       box.x(), csv, dx, fluid_lines, box.y(), box.z());
  keep = std::make_unique<FluidRun>(inline_scene("sph_spheres", toml));
  fs::remove_all(dir);
  return keep.get();
}

// One sphere in a periodic cube of side L = a / a_over_L, centred at L/2 + offset dx (offset in
// lattice spacings), moving at v, w. With no offset the centre lies between lattice points in every
// direction when L/dx is even, on one when it is odd (a/L = 0.2 at a/dx = 3: lattice-cut
// volume-equivalent radius 1.028 a there, against 1.063 a between lattice points at a/dx = 3 and
// 1.015 a at a/dx = 4).
FluidRun* one_sphere_run(double a_over_L, int a_over_dx, const Vec3& v, const Vec3& w,
                         const std::string& fluid_lines, std::unique_ptr<FluidRun>& keep,
                         const Vec3& offset = Vec3::Zero()) {
  const double L = 1.0 / a_over_L;
  Spheres s;
  s.add(Vec3::Constant(0.5 * L) + offset / double(a_over_dx), 1.0, 1.0, v, w);
  return spheres_run(Vec3::Constant(L), s, a_over_dx, fluid_lines, keep);
}

// Offsets of the sphere's centre against the lattice (in lattice spacings) over which the Stokes
// drag is averaged: one point in each octant of the lattice cell, octant k = (k & 1, k >> 1 & 1,
// k >> 2 & 1) halves, the point within it from Python's random.seed(1), three random.random() per
// octant, halved (ARCHITECTURE.md "Stokes drag averaged over placements"). The lattice cut, and
// with it the Stokes drag along x, is even in each offset component about 0 and 1/2 (the
// lattice's mirror planes; Stokes flow reversed under x -> -x), so the first 4 (the quadrants of
// the lower z half) and the first 2 (the two x halves) are stratified samples of the cell too.
const Vec3 kDragPlacements[] = {Vec3(0.0672, 0.4237, 0.3819), Vec3(0.6275, 0.2477, 0.2247),
                                Vec3(0.3258, 0.8944, 0.0469), Vec3(0.5142, 0.9179, 0.2164),
                                Vec3(0.3811, 0.0011, 0.7227), Vec3(0.8608, 0.1144, 0.9726),
                                Vec3(0.4507, 0.5153, 0.5127), Vec3(0.7707, 0.9696, 0.6906)};

// Morris's beta = 1 + d_c/d_f at spheres, regularised otherwise than by the scene default (d_f
// floored at dx/2, no cap): MCF's cap beta <= 1.5, and neither floor nor cap.
const std::vector<std::pair<std::string, std::string>> kSphereExtrapolationVariants = {
    {"sphere_beta_max = 1.5\nsphere_floor_over_dx = 0", "MCF cap beta <= 1.5, no floor"},
    {"sphere_beta_max = inf\nsphere_floor_over_dx = 0", "neither floor nor cap"}};

struct DragRun {
  double K = 0.0, K_ref = 0.0, balance = 0.0, drift = 0.0, seconds = 0.0;
  long particles = 0, steps = 0;
};

// Fixed sphere, fluid driven by a body force g along x. Hasimoto's K refers to the whole force per
// cell, F_cell = G L^3 for a mean pressure gradient G (momentum balance of the cell; Zick & Homsy's
// eq. 4.2 as Basilisk's test spheres.c applies it): K = F_cell / (6 pi eta a U), U the superficial
// velocity (1/L^3) sum over fluid particles of v_x / d_i (each carries the volume 1/d_i). A body
// force rho g on the fluid alone drives the same flow as G = rho g, but the sphere then feels only
// the hydrodynamic part, F = G V_f (the SPH force on it): G V_s, the mean gradient's push on the
// sphere's own volume, is missing. So F_cell = F L^3 / V_f, V_f = sum over fluid particles of
// 1/d_i (ARCHITECTURE.md "Stokes drag: the force per cell").
//
// K is measured quasi-steadily. The periodic modes of the flow decay on (L/2 pi)^2/nu; at t_end =
// 0.3 L^2/nu they are down to e^-12 of the impulsive start. The mean flow relaxes more slowly, on
// tau = rho L^3 / (6 pi eta a K (1 - phi)) (the drag against the fluid's inertia: 3.2 t0 at
// a/L = 0.2, 38 t0 at a/L = 0.1), but only by the code's drag error, since it starts at the
// expected steady speed; and in Stokes flow the drag follows the mean speed, F = 6 pi eta a K U
// V_f / L^3 at every instant, with the fluid's deceleration acting as a uniform gradient on the
// fluid (again G_eff V_f on the sphere, G_eff L^3 per cell). The lag of the local flow behind the
// slowly changing U, relative (L/2 pi)^2 / (nu tau) of the remaining relaxation (0.07 x 2 % at
// a/L = 0.1), is below the drift reported. The momentum balance checks the state: body force on
// the fluid = F + dP/dt, P the fluid's momentum, dP/dt differenced over the last tenth of the run.
DragRun stokes_drag(double a_over_L, int a_over_dx, const std::string& lines = "",
                    const Vec3& offset = Vec3::Zero()) {
  const double L = 1.0 / a_over_L;
  const double phi = 4.0 / 3.0 * kPi * a_over_L * a_over_L * a_over_L;
  // g for a sphere Reynolds number U a / nu ~ 0.05 (U superficial)
  const double K_ref = periodic_drag_factor(a_over_L);
  const double g = 0.05 * 6.0 * kPi * K_ref / (L * L * L);
  std::unique_ptr<FluidRun> keep;
  const auto t0 = std::chrono::steady_clock::now();
  // the fluid starts at the speed of the expected steady state, v = 0.05 / (1 - phi)
  // (superficial 0.05): the mean flow then only relaxes by the code's drag error, not from rest
  FluidRun* run = one_sphere_run(
      a_over_L, a_over_dx, Vec3::Zero(), Vec3::Zero(),
      fmt::format("body_force = [{:.17g}, 0.0, 0.0]\ninitial = \"uniform\"\ninitial_speed = "
                  "{:.17g}\n{}",
                  g, 0.05 / (1.0 - phi), lines),
      keep, offset);
  const double t_end = 0.3 * L * L / run->derived().nu;
  struct Sample {
    double K, F, P, t;
  };
  // K from F_cell and U now; F the SPH force on the sphere, P the fluid's momentum
  auto sample = [&] {
    const FluidState& s = run->state();
    double U = 0.0, vf = 0.0, vsum = 0.0;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (s.is_rigid(i)) continue;
      U += s.v[i].x() / s.d[i];
      vf += 1.0 / s.d[i];
      vsum += s.v[i].x();
    }
    U /= L * L * L;
    const double P = run->derived().mass * vsum;
    const double F = s.body_force[0].x();
    const double K = F * L * L * L / vf / (6.0 * kPi * run->derived().eta * 1.0 * U);  // a = 1
    return Sample{K, F, P, run->time()};
  };
  DragRun r;
  run->advance_to(0.9 * t_end);
  const Sample s90 = sample();
  run->advance_to(t_end);
  const Sample s = sample();
  const double fluid_force = static_cast<double>(run->derived().n_fluid) * run->derived().mass * g;
  r.K = s.K;
  r.K_ref = K_ref;
  r.balance = (0.5 * (s.F + s90.F) + (s.P - s90.P) / (s.t - s90.t)) / fluid_force;
  r.drift = std::abs(s.K / s90.K - 1.0);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.particles = run->derived().n_fluid + run->derived().n_boundary;
  r.steps = run->step_count();
  return r;
}

}  // namespace

std::vector<CaseResult> case_stokes_drag(bool quick, const std::string&) {
  const std::string name = "stokes_drag";
  std::vector<CaseResult> rows;
  struct Resolution {
    int a_over_dx, placements;  // the first `placements` of kDragPlacements
  };
  struct Config {
    double a_over_L;
    std::vector<Resolution> res;
  };
  // Each K is the mean over placements of the sphere against the lattice: single placements
  // scatter by up to 4 % at a/dx = 3 (the lattice cut's volume), the mean by ~0.8 %. Fewer
  // placements at a/dx = 6, where the scatter is ~0.3 % and a run costs 5-15 times more.
  // quick: a/L = 0.2 at a/dx = 4, the densest array and the largest error of the three (~30 s)
  const std::vector<Config> configs = quick ? std::vector<Config>{{0.2, {{4, 8}}}}
                                            : std::vector<Config>{{0.2, {{3, 8}, {4, 8}, {6, 8}}},
                                                                  {0.125, {{3, 8}, {4, 8}, {6, 4}}},
                                                                  {0.1, {{3, 8}, {4, 8}, {6, 2}}}};
  for (const Config& c : configs) {
    std::vector<double> errs, ses;
    for (const Resolution& res : c.res) {
      std::vector<double> Ks;
      double worst = 1.0, drift = 0.0, seconds = 0.0, K_ref = 0.0;
      long particles = 0, steps = 0;
      for (int k = 0; k < res.placements; ++k) {
        const DragRun r = stokes_drag(c.a_over_L, res.a_over_dx, "", kDragPlacements[k]);
        std::cerr << fmt::format(
            "  stokes_drag a/L = {:g}, a/dx = {}, placement {}/{}: K / K_ref = {:.4f} ({} "
            "particles, {} steps, {:.0f} s)\n",
            c.a_over_L, res.a_over_dx, k + 1, res.placements, r.K / r.K_ref, r.particles, r.steps,
            r.seconds);
        K_ref = r.K_ref;
        Ks.push_back(r.K);
        if (std::abs(r.balance - 1.0) > std::abs(worst - 1.0)) worst = r.balance;
        drift = std::max(drift, r.drift);
        seconds += r.seconds;
        particles = std::max(particles, r.particles);
        steps += r.steps;
      }
      const int n = res.placements;
      const double m_K = mean(Ks), se = stderr_of_mean(Ks);  // every config has n >= 2
      const auto [lo, hi] = std::minmax_element(Ks.begin(), Ks.end());
      errs.push_back(std::abs(m_K / K_ref - 1.0));
      ses.push_back(se / K_ref);
      const std::string where = fmt::format("a/L = {:g}, a/dx = {}", c.a_over_L, res.a_over_dx);
      const std::string m = fmt::format("K / K_Hasimoto, {}, mean of {} placements", where, n);
      const std::string detail = fmt::format(
          "fixed sphere, body-force-driven periodic flow, Re_a ~ 0.05; K_ref = {:.4f} "
          "(Hasimoto / Sangani-Acrivos, physics.md 4.1) of the force per cell F L^3 / V_f; U "
          "superficial; K / K_ref = {:.4f} +- {:.4f} (standard error), single placements "
          "{:.4f} ... {:.4f}; particles per run, steps and seconds of all {} runs",
          K_ref, m_K / K_ref, se / K_ref, *lo / K_ref, *hi / K_ref, n);
      rows.push_back(costed(res.a_over_dx == 4 ? check_rel(name, m, m_K, K_ref, 0.05, detail)
                                               : report(name, m, m_K, K_ref, detail),
                            seconds, particles, steps));
      rows.push_back(report(name, fmt::format("{}: standard error of K / K_ref", where), se / K_ref,
                            0.0,
                            fmt::format("over the {} placements: how well they pin the mean", n)));
      rows.push_back(check_rel(
          name, fmt::format("{}: (F + dP/dt) / body force, worst", where), worst, 1.0, 0.03,
          "momentum balance of the fluid: F the SPH force on the sphere, P the fluid's momentum"));
      rows.push_back(report(name, fmt::format("{}: |K(t_end) / K(0.9 t_end) - 1|, worst", where),
                            drift, 0.0, "how steady K is at t_end"));
    }
    if (!quick && c.a_over_L == 0.2) {
      // the other regularisations of Morris's beta at a/dx = 4 (ARCHITECTURE.md "beta floor"),
      // beside the scene default, for the centred placement
      std::vector<std::pair<std::string, std::string>> variants = {{"", "scene default"}};
      variants.insert(variants.end(), kSphereExtrapolationVariants.begin(),
                      kSphereExtrapolationVariants.end());
      for (const auto& [lines, tag] : variants) {
        const DragRun u = stokes_drag(c.a_over_L, 4, lines);
        rows.push_back(costed(
            report(
                name,
                fmt::format("K / K_Hasimoto, a/L = {:g}, a/dx = 4, centred, {}", c.a_over_L, tag),
                u.K, u.K_ref, "one placement, fluid: " + tag),
            u.seconds, u.particles, u.steps));
      }
    }
    for (std::size_t k = 1; k < errs.size(); ++k) {
      const int r0 = c.res[k - 1].a_over_dx, r1 = c.res[k].a_over_dx;
      rows.push_back(report(
          name, fmt::format("a/L = {:g}: error a/dx {} -> {} (observed order)", c.a_over_L, r0, r1),
          std::log(errs[k - 1] / errs[k]) / std::log(double(r1) / r0), 1.0,
          fmt::format("log of the error ratio over log of the resolution ratio; errors {:.4f} "
                      "+- {:.4f} -> {:.4f} +- {:.4f}",
                      errs[k - 1], ses[k - 1], errs[k], ses[k])));
    }
    if (errs.size() > 1) {
      bool falling = true;
      for (std::size_t k = 1; k < errs.size(); ++k) falling = falling && errs[k] < errs[k - 1];
      rows.push_back(check_true(
          name, fmt::format("a/L = {:g}: |K / K_Hasimoto - 1| falls with resolution", c.a_over_L),
          falling, "the placement means' errors, strictly decreasing over a/dx = 3, 4, 6"));
    }
  }
  return rows;
}

// A sphere spun at a fixed rate Omega about z in a dilute periodic box (a/L = 1/8, phi = 0.008,
// where the periodic images change the torque by O(phi)): after t = 3 a^2/nu the torque against
// -8 pi eta a^3 Omega (Stokes' rotlet). Checked with the scene defaults at a/dx = 4; the sphere
// extrapolation variants (fluid.sphere_extrapolation, the beta cap) reported beside it.
std::vector<CaseResult> case_rotating_sphere(bool quick, const std::string&) {
  const std::string name = "rotating_sphere";
  std::vector<CaseResult> rows;
  struct Variant {
    int a_over_dx;
    std::string lines, tag;
    bool checked;
  };
  // the scene defaults are checked (quick and full); the other resolutions, the MCF surface
  // extrapolation and the other regularisations of beta reported beside them in the full case
  std::vector<Variant> variants = {Variant{4, "", "scene defaults", true}};
  if (!quick) {
    variants.push_back({3, "", "scene defaults", false});
    variants.push_back({6, "", "scene defaults", false});
    variants.push_back(
        {4, "sphere_extrapolation = \"surface\"", "surface extrapolation (MCF)", false});
    for (const auto& [lines, tag] : kSphereExtrapolationVariants)
      variants.push_back({4, lines, tag, false});
  }
  for (const Variant& v : variants) {
    const double omega = 0.05;  // a Omega a / nu = 0.05
    std::unique_ptr<FluidRun> keep;
    const auto t0 = std::chrono::steady_clock::now();
    FluidRun* run = one_sphere_run(0.125, v.a_over_dx, Vec3::Zero(), Vec3(0.0, 0.0, omega),
                                   "sound_speed = 1.0\n" + v.lines, keep);
    run->advance_to(3.0 / run->derived().nu);
    const double T = run->state().body_torque[0].z();
    const double ref = -8.0 * kPi * run->derived().eta * omega;
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const long parts = run->derived().n_fluid + run->derived().n_boundary;
    const std::string m =
        fmt::format("torque / (-8 pi eta a^3 Omega), a/dx = {}, {}", v.a_over_dx, v.tag);
    const std::string detail = "sphere spun about z in a periodic cube L = 8 a, t = 3 a^2/nu";
    rows.push_back(costed(v.checked ? check_rel(name, m, T / ref, 1.0, 0.05, detail)
                                    : report(name, m, T / ref, 1.0, detail),
                          secs, parts, run->step_count()));
    if (v.checked) {
      const Vec3 F = run->state().body_force[0];
      rows.push_back(costed(
          check_abs(name, fmt::format("a/dx = {}: |force| / (8 pi eta a^2 Omega)", v.a_over_dx),
                    F.norm() / (-ref), 0.0, 0.01,
                    "a spinning sphere feels no net force (symmetry)"),
          secs, parts, run->step_count()));
    }
  }
  return rows;
}

// Two spheres approaching along x at relative speed V, held at surface gap s (positions frozen:
// the quasi-steady resistance problem), in a periodic box 10 a x 6 a x 6 a; after 3 a^2/nu the
// total force on one sphere, SPH plus the lubrication correction of the sph_suspension scene
// (squeeze+log, "correction" form, h_n = 1 a, h_m = 1e-3 a; physics.md 3.2), against the exact
// two-sphere series (physics.md 4.2, reference/exact_resistance). Checked within 15 % at a/dx = 4
// for every gap; the SPH force alone is reported beside it.
std::vector<CaseResult> case_two_spheres_in_fluid(bool quick, const std::string&) {
  const std::string name = "two_spheres_in_fluid";
  std::vector<CaseResult> rows;
  const std::vector<double> gaps = quick
                                       ? std::vector<double>{0.1, 0.02}
                                       : std::vector<double>{1.0, 0.5, 0.2, 0.1, 0.05, 0.02, 0.01};
  const double V = 0.05;  // relative normal speed; V a / nu = 0.05
  // the lubrication correction of the SPH suspension scene (h_n = 1 a = r_c at a/dx = 4: the SPH
  // alone gives 0.73 of the exact force at s = 2 dx, 0.86 at 4 dx; ARCHITECTURE.md "h_n"), and
  // the same with MCF's example h_n = 0.5 a reported beside it
  const LubricationParams lp = [] {
    for (const auto& e : load_scene("sph_suspension").effects)
      if (const auto* l = dynamic_cast<const Lubrication*>(e.get())) return l->params();
    throw std::logic_error("the sph_suspension scene has no lubrication effect");
  }();
  LubricationParams lp_mcf = lp;
  lp_mcf.h_cut = 0.5;
  const Lubrication lub(lp, SolventRheology{}), lub_mcf(lp_mcf, SolventRheology{});
  for (double gap : gaps) {
    const Vec3 box(10.0, 6.0, 6.0);
    Spheres s;
    const double half = 1.0 + 0.5 * gap;
    s.add(Vec3(5.0 - half, 3.0, 3.0), 1.0, 1.0, Vec3(0.5 * V, 0.0, 0.0));
    s.add(Vec3(5.0 + half, 3.0, 3.0), 1.0, 1.0, Vec3(-0.5 * V, 0.0, 0.0));
    std::unique_ptr<FluidRun> keep;
    const auto t0 = std::chrono::steady_clock::now();
    FluidRun* run = spheres_run(box, s, 4, "sound_speed = 2.0", keep);
    run->set_prescribed(true, false);
    run->advance_to(3.0 / run->derived().nu);
    const double f_sph = -run->state().body_force[0].x();  // resisting the approach: along -x
    Geometry geo;
    geo.box.length = box;
    auto correction = [&](const Lubrication& l) {
      ForceComponent c;
      c.reset(2);
      l.compute(geo, run->spheres(), {IndexPair{0, 1}}, c);
      return -c.force[0].x();
    };
    const double f_lub = correction(lub), f_lub_mcf = correction(lub_mcf);
    const double ref = two_sphere_squeeze_exact(gap);
    const double scale = 6.0 * kPi * run->derived().eta * 1.0 * V;
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const long parts = run->derived().n_fluid + run->derived().n_boundary;
    const std::string detail = fmt::format(
        "exact F/(6 pi eta a V) = {:.4f}; lubrication correction {:.4f}, SPH {:.4f} (a/dx = 4)",
        ref, f_lub / scale, f_sph / scale);
    rows.push_back(
        costed(check_rel(name, fmt::format("s/a = {:g}: (SPH + lubrication) / exact", gap),
                         (f_sph + f_lub) / scale, ref, 0.15, detail),
               secs, parts, run->step_count()));
    rows.push_back(costed(
        report(name, fmt::format("s/a = {:g}: (SPH + correction with h_n = 0.5 a) / exact", gap),
               (f_sph + f_lub_mcf) / scale / ref, 1.0, "MCF's example cut-off"),
        secs, parts, run->step_count()));
    rows.push_back(costed(report(name, fmt::format("s/a = {:g}: SPH alone / exact", gap),
                                 f_sph / scale / ref, 1.0, detail),
                          secs, parts, run->step_count()));
  }
  return rows;
}

}  // namespace sphlub
