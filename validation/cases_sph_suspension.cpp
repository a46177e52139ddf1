// Validation cases of sheared SPH suspensions (issue 5; physics.md 2.5-2.7, 4.3-4.5): the
// embedded `sph_suspension` scene (spheres of boundary particles in the SPH solvent, plane
// Couette between particle walls, lubrication correction, repulsion, the splitting integrator)
// with the volume fraction, seed, box, shear rate and particle Reynolds number set per run.
// eta_r is the wall-stress viscosity over eta0 times the fluid's bulk shear rate (wall slip
// removed), block-averaged after the transient strain.
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "core/constants.hpp"
#include "io/scene.hpp"
#include "io/svg_plot.hpp"
#include "observables/statistics.hpp"
#include "sim/fluid_run.hpp"
#include "sim/report.hpp"
#include "sim/simulation.hpp"
#include "validation/case_util.hpp"
#include "validation/cases.hpp"

namespace sphlub {

namespace {

// One sheared SPH suspension. Units a, eta0, F0: gdot = gdot* / (6 pi). The fluid density is
// set so that the particle Reynolds number rho gdot a^2 / eta0 is re_p at every shear rate, so
// that runs at different gdot* differ only in the repulsion's strength relative to the flow.
struct SphShear {
  double lx = 8.0, ly = 8.0, lz = 8.0;
  double phi = 0.3;
  long seed = 5;
  double gdot_star = 11.3;  // a tenth of the seed's gdot*_max (113; Decision 2)
  double re_p = 0.1;
  int a_over_dx = 4;
  double strain = 3.0, transient = 1.0;
  double tau_inv = 0.0;  // repulsion range [a] (0: the scene's, 1e-2 a)
  // the studies' model (issue 15) when set: lubrication model and floor, thinning solvent
  std::string lub_model;     // "" = the scene's (squeeze+log)
  double h_min = 0.0;        // a (0: the scene's, 1e-3 a)
  double gdot_c_star = 0.0;  // > 0: power_law_cutoff solvent with this gdot_c*
  double m = 0.0;            // its slope
};

std::vector<std::string> sph_overrides(const SphShear& s) {
  const double gdot = s.gdot_star / (6.0 * kPi);
  std::vector<std::string> o = {
      fmt::format("box.length=[{:.17g}, {:.17g}, {:.17g}]", s.lx, s.ly, s.lz),
      fmt::format("spheres.phi={:.17g}", s.phi),
      fmt::format("spheres.seed={}", s.seed),
      fmt::format("walls.gdot_star={:.17g}", s.gdot_star),
      fmt::format("fluid.density={:.17g}", s.re_p / gdot),
      fmt::format("fluid.dx={:.17g}", 1.0 / s.a_over_dx),
      fmt::format("run.strain={:.17g}", s.strain),
      fmt::format("run.transient_strain={:.17g}", s.transient),
      "output.progress_interval=30"};
  if (s.tau_inv > 0.0) o.push_back(fmt::format("repulsion.tau_inv={:.17g}", s.tau_inv));
  if (!s.lub_model.empty()) o.push_back("lubrication.model=" + s.lub_model);
  if (s.h_min > 0.0) o.push_back(fmt::format("lubrication.h_min={:.17g}", s.h_min));
  if (s.gdot_c_star > 0.0) {
    o.push_back("solvent.rheology=power_law_cutoff");
    o.push_back(fmt::format("solvent.gdot_c_star={:.17g}", s.gdot_c_star));
    o.push_back(fmt::format("solvent.m={:.17g}", s.m));
  }
  return o;
}

std::string tag_of(const SphShear& s) {
  // the transient is named only where it differs from the default 1 (so the folder names of
  // the committed concentrated and mild-thickening results stay as they were; dilute runs,
  // transient 0.5, gain "_tr0.5")
  return fmt::format("phi{:g}_seed{}_gdot{:g}_L{:g}x{:g}x{:g}_adx{}_re{:g}_strain{:g}{}{}{}{}{}",
                     s.phi, s.seed, s.gdot_star, s.lx, s.ly, s.lz, s.a_over_dx, s.re_p, s.strain,
                     s.transient != 1.0 ? fmt::format("_tr{:g}", s.transient) : "",
                     s.tau_inv > 0.0 ? fmt::format("_tau{:g}", s.tau_inv) : "",
                     s.lub_model.empty() ? "" : "_" + s.lub_model,
                     s.h_min > 0.0 ? fmt::format("_hmin{:g}", s.h_min) : "",
                     s.gdot_c_star > 0.0 ? fmt::format("_gc{:g}_m{:g}", s.gdot_c_star, s.m) : "");
}

struct SphShearResult {
  FluidRunResult r;
  double phi = 0.0;  // the packing's volume fraction (N (4/3) pi a^3 / (L_x L_y L_z))
  long spheres = 0, particles = 0, steps = 0;
  double seconds = 0.0;
  double density_dev = 0.0;
};

// Runs (or returns the earlier result of the same run in this process: mild_thickening shares
// its gdot* = 11.3 point with concentrated_viscosity). Progress lines go to stderr.
const SphShearResult& run_sph_shear(const std::string& name, const SphShear& spec,
                                    const std::string& out_dir) {
  static std::map<std::string, SphShearResult> done;
  const std::string tag = tag_of(spec);
  auto it = done.find(tag);
  if (it != done.end()) return it->second;
  const Scene sc = load_scene("sph_suspension", sph_overrides(spec));
  const auto t0 = std::chrono::steady_clock::now();
  FluidRun run(sc);
  std::cerr << fmt::format(
      "  {}: {} spheres, {} particles, {} steps\n", tag, run.derived().n_spheres,
      run.derived().n_fluid + run.derived().n_wall + run.derived().n_boundary, run.derived().steps);
  SphShearResult out;
  out.r = run.run(&std::cerr);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.spheres = run.derived().n_spheres;
  out.particles = run.derived().n_fluid + run.derived().n_wall + run.derived().n_boundary;
  out.steps = run.step_count();
  out.phi = static_cast<double>(out.spheres) * 4.0 / 3.0 * kPi / (spec.lx * spec.ly * spec.lz);
  out.density_dev = out.r.density_dev_max;
  if (!out_dir.empty()) write_fluid_outputs(out_dir + "/" + name + "/" + tag, run, out.r);
  return done.emplace(tag, std::move(out)).first->second;
}

// The same packing (box, phi, seed, minimum gap of the sph_suspension scene) in lubrication
// dynamics (the ld_thinning scene's model: full Ball-Melrose lubrication with walls, repulsion
// tau^-1 = 1e-3 a, or lub_model and the spec's tau^-1 when given) with a Newtonian solvent, at
// the same gdot* and strain.
RunResult run_ld_beside(const std::string& name, const SphShear& spec, const std::string& out_dir,
                        const std::string& lub_model = "") {
  const Scene sph = load_scene("sph_suspension");
  std::vector<std::string> o = {
      fmt::format("box.length=[{:.17g}, {:.17g}, {:.17g}]", spec.lx, spec.ly, spec.lz),
      fmt::format("spheres.phi={:.17g}", spec.phi),
      fmt::format("spheres.seed={}", spec.seed),
      fmt::format("spheres.min_gap={:.17g}", sph.spheres.min_gap),
      fmt::format("walls.gdot_star={:.17g}", spec.gdot_star),
      "solvent.rheology=newtonian",
      fmt::format("run.strain={:.17g}", spec.strain),
      fmt::format("run.transient_strain={:.17g}", spec.transient),
      "output.progress=false"};
  if (!lub_model.empty()) o.push_back("lubrication.model=" + lub_model);
  if (spec.tau_inv > 0.0) o.push_back(fmt::format("repulsion.tau_inv={:.17g}", spec.tau_inv));
  const Scene sc = load_scene("ld_thinning", o);
  Simulation sim(sc);
  RunResult r = sim.run(nullptr);
  if (!out_dir.empty()) write_run_outputs(out_dir + "/" + name + "/ld_" + tag_of(spec), sim, r);
  return r;
}

std::string run_detail(const SphShear& s, const SphShearResult& x) {
  return fmt::format(
      "{} spheres, phi {:.4f} (bulk slab {:.4f}), box {:g}x{:g}x{:g} a, a/dx {}, gdot* {:g}, Re_p "
      "{:g}, strain {:g} "
      "(transient {:g}), {} samples; gdot_eff/gdot {:.3f}; min gap {:.2e} a; max |rho/rho0-1| "
      "{:.3f}",
      x.spheres, x.phi, x.r.phi_bulk, s.lx, s.ly, s.lz, s.a_over_dx, s.gdot_star, s.re_p, s.strain,
      s.transient, x.r.samples_averaged, x.r.gdot_eff / (s.gdot_star / (6.0 * kPi)), x.r.min_gap,
      x.density_dev);
}

CaseResult costed_run(CaseResult c, const SphShearResult& x) {
  return costed(std::move(c), x.seconds, x.particles, x.steps);
}

void write_plot(const std::string& out_dir, const std::string& name, const std::string& file,
                const PlotSpec& plot) {
  if (out_dir.empty()) return;
  std::filesystem::create_directories(out_dir + "/" + name);
  write_svg_plot(out_dir + "/" + name + "/" + file, plot);
}

}  // namespace

// Dilute suspensions (physics.md 4.3): eta_r at phi = 0.05 and 0.1 over several packings, in a
// gap of 10 a; the intrinsic viscosity from eta_r = 1 + [eta] phi + 5.2 phi^2 (the O(phi^2)
// term of Batchelor & Green for simple shear taken as known), per run [eta] = (eta_r - 1 -
// 5.2 phi^2) / phi with phi that of the bulk slab in which gdot_eff is fitted (the volume
// fraction of the fluid whose viscosity eta_r measures), averaged over the runs; checked
// against Einstein's 2.5 +- 0.5. The quick variant runs the same six packings to a strain of 1.5
// instead of 2.5 (~8 min on 2 cores): one packing's [eta] scatters about as much as the tolerance,
// so fewer packings would test the packing rather than the code (ARCHITECTURE.md "Tests and
// validation").
std::vector<CaseResult> case_dilute_viscosity(bool quick, const std::string& out_dir) {
  const std::string name = "dilute_viscosity";
  std::vector<CaseResult> rows;
  std::vector<SphShear> specs;
  const std::vector<double> phis = {0.05, 0.1};
  const std::vector<long> seeds = {1, 2, 3};
  for (double phi : phis)
    for (long seed : seeds) {
      SphShear s;
      s.lz = 10.0;
      s.phi = phi;
      s.seed = seed;
      s.strain = quick ? 1.5 : 2.5;
      s.transient = 0.5;
      specs.push_back(s);
    }
  std::vector<double> ys, es;
  PlotSpec plot;
  plot.title = "SPH suspension, dilute: eta_r(phi), a/dx = 4, gap 10 a, Re_p = 0.1";
  plot.xlabel = "phi of the bulk slab (where gdot_eff is fitted)";
  plot.ylabel = "eta_r";
  PlotSeries sim_s, ein, bg;
  sim_s.label = "sphlub SPH (wall stress / eta0 gdot_eff)";
  sim_s.markers = true;
  sim_s.line = false;
  ein.label = "Einstein 1 + 2.5 phi";
  bg.label = "1 + 2.5 phi + 5.2 phi^2 (Batchelor & Green, simple shear)";
  for (const SphShear& s : specs) {
    const SphShearResult& x = run_sph_shear(name, s, out_dir);
    // phi of the bulk slab where gdot_eff is fitted (the spheres' centres keep a from the
    // walls, so the bulk holds more than the nominal phi); the nominal one reported beside
    const double pb = x.r.phi_bulk;
    const double y = (x.r.eta_r - 1.0 - 5.2 * pb * pb) / pb;
    const double y_nom = (x.r.eta_r - 1.0 - 5.2 * x.phi * x.phi) / x.phi;
    ys.push_back(y);
    es.push_back(x.r.eta_r_err / pb);
    rows.push_back(costed_run(
        report(name,
               fmt::format("phi={:.3f} (bulk {:.3f}) seed {}: eta_r {:.3f}+-{:.3f}", x.phi, pb,
                           s.seed, x.r.eta_r, x.r.eta_r_err),
               x.r.eta_r, 1.0 + 2.5 * pb + 5.2 * pb * pb,
               fmt::format("reference 1 + 2.5 phi + 5.2 phi^2 at the bulk phi; [eta] of this run "
                           "{:.2f} (with the nominal phi {:.2f}); {}",
                           y, y_nom, run_detail(s, x))),
        x));
    sim_s.x.push_back(pb);
    sim_s.y.push_back(x.r.eta_r);
    sim_s.yerr.push_back(x.r.eta_r_err);
  }
  // the plain mean over the runs: the packings differ far more than a run's block error says
  // (with 8-15 spheres in the gap, where the few spheres sit, near a wall or not, dominates), so
  // weights 1/err^2 would follow whichever run happened to be quiet; the error of the mean is
  // the runs' scatter, or the block errors if those are larger
  const double n = static_cast<double>(ys.size());
  const double m = mean(ys);
  double block = 0.0;
  for (double e : es) block += e * e;
  const double err = std::max(std::sqrt(block) / n, ys.size() > 1 ? stderr_of_mean(ys) : 0.0);
  rows.push_back(
      check_abs(name, fmt::format("intrinsic viscosity [eta] = {:.2f} +- {:.2f}", m, err), m, 2.5,
                0.5, fmt::format("Einstein 2.5 (issue 5: +- 0.5); {} runs, a/dx = 4", ys.size())));
  for (double phi = 0.0; phi <= 0.12; phi += 0.01) {
    ein.x.push_back(phi);
    ein.y.push_back(1.0 + 2.5 * phi);
    bg.x.push_back(phi);
    bg.y.push_back(1.0 + 2.5 * phi + 5.2 * phi * phi);
  }
  plot.series = {sim_s, ein, bg};
  write_plot(out_dir, name, "eta_r_dilute.svg", plot);
  return rows;
}

// Concentrated suspensions (physics.md 4.3-4.4): Newtonian eta_r at phi = 0.2, 0.3, 0.4 between
// 0.8 x Krieger-Dougherty (phi_m = 0.63) and 1.25 x the Zarraga et al. fit; the lubrication-
// dynamics result of the same packings reported beside it.
std::vector<CaseResult> case_concentrated_viscosity(bool quick, const std::string& out_dir) {
  const std::string name = "concentrated_viscosity";
  std::vector<CaseResult> rows;
  const std::vector<double> phis =
      quick ? std::vector<double>{0.3} : std::vector<double>{0.2, 0.3, 0.4};
  PlotSpec plot;
  plot.title = "SPH suspension, Newtonian eta_r(phi): box 8 a, a/dx = 4, gdot* = 11.3, Re_p = 0.1";
  plot.xlabel = "phi";
  plot.ylabel = "eta_r";
  PlotSeries sim_s, ld_s, kd, kd08, zh, zh125;
  sim_s.label = "sphlub SPH suspension (at the bulk-slab phi)";
  sim_s.markers = true;
  ld_s.label = "sphlub lubrication dynamics, same packings (nominal phi)";
  ld_s.markers = true;
  kd.label = "Krieger-Dougherty phi_m = 0.63";
  kd08.label = "0.8 x Krieger-Dougherty (lower bound)";
  zh.label = "Zarraga et al. 2000 fit";
  zh125.label = "1.25 x Zarraga fit (upper bound)";
  for (double phi : phis) {
    SphShear s;
    s.phi = phi;
    if (quick) s.strain = 2.0;
    const SphShearResult& x = run_sph_shear(name, s, out_dir);
    const double e = x.r.eta_r;
    // checked at the volume fraction of the bulk slab where gdot_eff is fitted (as the dilute
    // case: sigma / (eta0 gdot_bulk) is the bulk's viscosity; ARCHITECTURE.md "bulk phi"), the
    // same band at the packing's nominal phi reported beside it
    for (const bool bulk : {true, false}) {
      const double ph = bulk ? x.r.phi_bulk : x.phi;
      const double lo = 0.8 * krieger_dougherty(ph), hi = 1.25 * zarraga_fit(ph);
      const std::string m =
          bulk ? fmt::format(
                     "phi={:.3f}: eta_r {:.3f}+-{:.3f} in [0.8 KD, 1.25 Zarraga] at the "
                     "bulk phi {:.3f}",
                     x.phi, e, x.r.eta_r_err, ph)
               : fmt::format("phi={:.3f}: band [0.8 KD, 1.25 Zarraga] at the nominal phi: {}",
                             x.phi, e >= lo && e <= hi ? "inside" : "outside");
      const std::string d = fmt::format("band [{:.3f}, {:.3f}]; {}", lo, hi, run_detail(s, x));
      CaseResult c = report(name, m, e, 0.5 * (lo + hi), d);
      if (bulk) {
        c = check_true(name, m, e >= lo && e <= hi, d);
        c.value = e;
        c.reference = 0.5 * (lo + hi);
        c.tolerance = 0.5 * (hi - lo);
      }
      rows.push_back(costed_run(c, x));
    }
    const auto t0 = std::chrono::steady_clock::now();
    const RunResult ld = run_ld_beside(name, s, out_dir);
    const double ld_secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    rows.push_back(costed(
        report(name,
               fmt::format("phi={:.3f}: lubrication dynamics eta_r {:.3f}+-{:.3f} / SPH", x.phi,
                           ld.eta_r, ld.eta_r_err),
               ld.eta_r / e, 1.0,
               fmt::format("same packing, ld_thinning model (full Ball-Melrose, walls, tau^-1 = "
                           "1e-3 a), Newtonian; LD gdot_eff/gdot {:.3g} (lubrication dynamics "
                           "has no far-field drag: a dilute packing does not follow the shear)",
                           ld.gdot_eff / (s.gdot_star / (6.0 * kPi)))),
        ld_secs, x.spheres, ld.steps));
    sim_s.x.push_back(x.r.phi_bulk);
    sim_s.y.push_back(e);
    sim_s.yerr.push_back(x.r.eta_r_err);
    ld_s.x.push_back(x.phi);
    ld_s.y.push_back(ld.eta_r);
    ld_s.yerr.push_back(ld.eta_r_err);
  }
  for (double phi = 0.0; phi <= 0.45; phi += 0.01) {
    for (auto [series, f] : {std::pair{&kd, 1.0}, std::pair{&kd08, 0.8}}) {
      series->x.push_back(phi);
      series->y.push_back(f * krieger_dougherty(phi));
    }
    for (auto [series, f] : {std::pair{&zh, 1.0}, std::pair{&zh125, 1.25}}) {
      series->x.push_back(phi);
      series->y.push_back(f * zarraga_fit(phi));
    }
  }
  plot.series = {sim_s, ld_s, kd, kd08, zh, zh125};
  write_plot(out_dir, name, "eta_r_vs_phi.svg", plot);
  return rows;
}

// Newtonian "mild shear thickening" (physics.md 4.5; the red line of seed Fig. 3): eta_r at
// phi = 0.4, box 8 a, for gdot* = 1.13, 11.3 and 113 (two decades up to the seed's
// gdot*_in,max, Decision 2; Re_p held at 0.1) in the studies' model (issue 15: translational
// lubrication, docs/ARCHITECTURE.md Decision 6; h_min = 1e-4 a; the seed's repulsion range
// tau^-1 = 1e-3 a; packing seed 1, the studies' SPH packing). The check (issue 15): eta_r at the
// top of the window exceeds eta_r at its bottom by more than the two runs' combined standard
// error; each step between neighbouring rates may not fall by more than the sum of the two
// errors; the slope per decade over the mean eta_r and the lubrication-dynamics result of the
// same packing and model reported beside.
std::vector<CaseResult> case_mild_thickening(bool quick, const std::string& out_dir) {
  const std::string name = "mild_thickening";
  std::vector<CaseResult> rows;
  const std::vector<double> rates =
      quick ? std::vector<double>{1.13, 113.0} : std::vector<double>{1.13, 11.3, 113.0};
  std::vector<double> lg, eta, err, ld_eta;
  PlotSpec plot;
  plot.title =
      "SPH suspension, Newtonian, phi = 0.4: eta_r(gdot*), box 8 a, a/dx = 4, tau^-1 = 1e-3 a";
  plot.xlabel = "gdot* = 6 pi eta0 a^2 gdot / F0";
  plot.ylabel = "eta_r";
  plot.log_x = true;
  PlotSeries sim_s, ld_s;
  sim_s.label = "sphlub SPH suspension";
  sim_s.markers = true;
  ld_s.label = "sphlub lubrication dynamics, same packing and lubrication model";
  ld_s.markers = true;
  for (double g : rates) {
    SphShear s;
    s.phi = 0.4;
    s.seed = 1;
    s.gdot_star = g;
    s.tau_inv = 1e-3;
    s.lub_model = "translational";
    s.h_min = 1e-4;
    s.strain = quick ? 2.0 : 4.0;
    s.transient = quick ? 0.5 : 1.0;
    const SphShearResult& x = run_sph_shear(name, s, out_dir);
    const auto t0 = std::chrono::steady_clock::now();
    const RunResult ld = run_ld_beside(name, s, out_dir, "translational");
    const double ld_secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    rows.push_back(costed_run(
        report(name, fmt::format("gdot*={:g}: eta_r {:.3f}+-{:.3f}", g, x.r.eta_r, x.r.eta_r_err),
               x.r.eta_r, krieger_dougherty(x.phi),
               fmt::format("reference Krieger-Dougherty; {}", run_detail(s, x))),
        x));
    rows.push_back(costed(
        report(name,
               fmt::format("gdot*={:g}: lubrication dynamics eta_r {:.3f}+-{:.3f}", g, ld.eta_r,
                           ld.eta_r_err),
               ld.eta_r, x.r.eta_r,
               fmt::format("same packing, translational lubrication with walls, h_min 1e-4 a, "
                           "tau^-1 = 1e-3 a; min gap {:.2e} a; reference: the SPH eta_r",
                           ld.min_gap)),
        ld_secs, x.spheres, ld.steps));
    lg.push_back(std::log10(g));
    eta.push_back(x.r.eta_r);
    err.push_back(x.r.eta_r_err);
    ld_eta.push_back(ld.eta_r);
    sim_s.x.push_back(g);
    sim_s.y.push_back(x.r.eta_r);
    sim_s.yerr.push_back(x.r.eta_r_err);
    ld_s.x.push_back(g);
    ld_s.y.push_back(ld.eta_r);
    ld_s.yerr.push_back(ld.eta_r_err);
  }
  const double rise = eta.back() - eta.front();
  const double rise_err = std::hypot(err.back(), err.front());
  CaseResult r = check_true(
      name, "eta_r rises over the window by more than its error bars", rise > rise_err,
      fmt::format("eta_r(gdot* = {:g}) - eta_r(gdot* = {:g}) = {:.3f} +- {:.3f} ({:.1f} sigma, "
                  "{:+.1f} %)",
                  rates.back(), rates.front(), rise, rise_err, rise / rise_err,
                  100.0 * rise / eta.front()));
  r.value = rise / rise_err;
  r.reference = 1.0;
  rows.push_back(r);
  bool mono = true;
  double worst = 0.0;
  for (std::size_t k = 1; k < eta.size(); ++k) {
    const double drop = (eta[k - 1] - eta[k]) / (err[k - 1] + err[k]);
    worst = std::max(worst, drop);
    mono = mono && eta[k] >= eta[k - 1] - (err[k - 1] + err[k]);
  }
  rows.push_back(check_true(
      name, "eta_r non-decreasing in gdot* within error bars", mono,
      fmt::format("largest fall between neighbours {:.2f} (sum of the two errors)", worst)));
  const double slope = fit_line(lg, eta).slope;
  rows.push_back(report(name, "slope per decade d eta_r / d log10 gdot* over mean eta_r",
                        slope / mean(eta), fit_line(lg, ld_eta).slope / mean(ld_eta),
                        "reference: the same slope in lubrication dynamics (same packing); "
                        "physics.md 4.5: of order 10-30 % per decade (order of magnitude only)"));
  plot.series = {sim_s, ld_s};
  write_plot(out_dir, name, "eta_r_vs_gdot.svg", plot);
  return rows;
}

// A thinning solvent in the SPH suspension (issue 15): phi = 0.4, box 8 a, gdot*_in = 113 with
// gdot_c* = gdot*_in (gdot_c*/gdot*_in,max = 1, m = 0.35: most lubricated gaps are past gdot_c),
// the studies' model (translational lubrication, docs/ARCHITECTURE.md Decision 6; h_min = 1e-4 a;
// tau^-1 = 1e-3 a), against the Newtonian run of the same packing. The thinning factor
// eta(gdot_loc)/eta0 scales the lubrication correction only (the SPH solvent stays Newtonian,
// physics.md 3.6 (iv)), so the check is that it lowers eta_r by more than 3 combined standard
// errors; the fraction of gap samples above gdot_c is reported. Criterion fixed before the run.
std::vector<CaseResult> case_sph_thinning(bool quick, const std::string& out_dir) {
  const std::string name = "sph_thinning";
  std::vector<CaseResult> rows;
  SphShear base;
  base.phi = 0.4;
  base.seed = 1;
  base.gdot_star = 113.0;
  base.tau_inv = 1e-3;
  base.lub_model = "translational";
  base.h_min = 1e-4;
  base.strain = quick ? 2.0 : 4.0;
  base.transient = 0.5;
  SphShear thin = base;
  thin.gdot_c_star = 113.0;
  thin.m = 0.35;
  const SphShearResult& n = run_sph_shear(name, base, out_dir);
  const SphShearResult& t = run_sph_shear(name, thin, out_dir);
  const double gdot_c = thin.gdot_c_star / (6.0 * kPi);
  for (const auto* x : {&n, &t}) {
    std::size_t above = 0;
    for (const GapSample& g : x->r.gap_samples) above += g.gdot_loc > gdot_c ? 1 : 0;
    const double frac =
        x->r.gap_samples.empty() ? 0.0 : static_cast<double>(above) / x->r.gap_samples.size();
    const bool thinning = x == &t;
    rows.push_back(costed_run(
        report(name,
               fmt::format("{}: eta_r {:.3f}+-{:.3f}", thinning ? "thinning" : "Newtonian",
                           x->r.eta_r, x->r.eta_r_err),
               x->r.eta_r, 0.0,
               fmt::format("{:.1f} % of {} gap samples above gdot_c* = 113; {}", 100.0 * frac,
                           x->r.gap_samples.size(), run_detail(thinning ? thin : base, *x))),
        *x));
  }
  const double diff = n.r.eta_r - t.r.eta_r;
  const double err = std::hypot(n.r.eta_r_err, t.r.eta_r_err);
  CaseResult c = check_true(
      name, "thinning lowers eta_r by more than 3 combined standard errors", diff > 3.0 * err,
      fmt::format("eta_r(Newtonian) - eta_r(thinning) = {:.3f} = {:.1f} sigma ({:.1f} %)", diff,
                  diff / err, 100.0 * diff / n.r.eta_r));
  c.value = diff / err;
  c.reference = 3.0;
  rows.push_back(c);
  return rows;
}

}  // namespace sphlub
