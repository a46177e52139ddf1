// Validation cases on sheared or periodic suspensions.
#include <fmt/format.h>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/constants.hpp"
#include "core/error.hpp"
#include "effects/lubrication.hpp"
#include "effects/repulsion.hpp"
#include "io/svg_plot.hpp"
#include "sim/report.hpp"
#include "validation/case_util.hpp"
#include "validation/cases.hpp"

namespace sphlub {

namespace {

struct ShearSpec {
  double length = 10.0;
  double phi = 0.4;
  double gdot_star = 10.0;
  std::string rheology = "newtonian";
  double gdot_c_star = 1000.0;
  double m = 0.35;
  double strain = 2.0;
  double transient = 0.5;
  long seed = 1;
  double h_cut = 0.5;
  double strain_per_step = 2e-4;
};

std::string shear_scene(const ShearSpec& s) {
  return fmt::format(R"(
[box]
length = [{L}, {L}, {L}]
periodic = [true, true, false]
[walls]
enabled = true
gdot_star = {g}
[spheres]
phi = {phi}
seed = {seed}
[solvent]
rheology = "{rh}"
gdot_c_star = {gc}
m = {m}
[[effects]]
type = "lubrication"
h_cut = {hc}
[[effects]]
type = "repulsion"
[integrator]
strain_per_step = {sps}
[run]
strain = {st}
transient_strain = {tr}
[output]
progress = false
every = 10
)",
                     fmt::arg("L", s.length), fmt::arg("g", s.gdot_star), fmt::arg("phi", s.phi),
                     fmt::arg("seed", s.seed), fmt::arg("rh", s.rheology),
                     fmt::arg("gc", s.gdot_c_star), fmt::arg("m", s.m), fmt::arg("hc", s.h_cut),
                     fmt::arg("sps", s.strain_per_step), fmt::arg("st", s.strain),
                     fmt::arg("tr", s.transient));
}

RunResult run_shear(const std::string& name, const ShearSpec& spec, const std::string& out_dir,
                    const std::string& tag) {
  Scene sc = inline_scene(name, shear_scene(spec));
  Simulation sim(sc);
  RunResult r = sim.run(nullptr);
  if (!out_dir.empty()) write_run_outputs(out_dir + "/" + name + "/" + tag, sim, r);
  return r;
}

}  // namespace

std::vector<CaseResult> case_dense_shear_stability(bool quick, const std::string& out_dir) {
  const std::string name = "dense_shear_stability";
  std::vector<CaseResult> rows;
  std::vector<double> rates =
      quick ? std::vector<double>{10, 1e2} : std::vector<double>{10, 1e2, 1e3, 1e4};
  for (double g : rates) {
    ShearSpec s;
    s.length = quick ? 7.0 : 9.0;
    s.phi = 0.55;
    s.gdot_star = g;
    s.strain = quick ? 0.2 : 2.0;
    s.transient = quick ? 0.1 : 0.5;
    s.strain_per_step = 3e-5;  // dense packings: the sweeps converge in a few passes at this step
    RunResult r;
    bool ok = true;
    std::string why;
    try {
      r = run_shear(name, s, out_dir, fmt::format("gdot_star_{}", g));
    } catch (const SimulationError& e) {
      ok = false;
      why = e.what();
    }
    rows.push_back(check_true(name, fmt::format("gdot*={:g}: finite run, eta_r {:.3g}", g, r.eta_r),
                              ok && std::isfinite(r.eta_r), why));
    RepulsionParams rp;
    rows.push_back(check_true(
        name, fmt::format("gdot*={:g}: min gap {:.2e} >= s_min {:.0e}", g, r.min_gap, rp.s_min),
        ok && r.min_gap >= rp.s_min, "no overlap below the repulsion's s_min"));
    rows.push_back(check_abs(name, fmt::format("gdot*={:g}: momentum balance residual", g),
                             ok ? r.momentum_residual : 1.0, 0.0, 1e-10,
                             "|P_end - P_0 + sum dt F_walls| / sum dt |F_walls|"));
  }
  return rows;
}

std::vector<CaseResult> case_momentum_conservation(bool quick, const std::string&) {
  const std::string name = "momentum_conservation";
  Scene sc = inline_scene(name, fmt::format(R"(
[box]
length = [10.0, 10.0, 10.0]
[spheres]
phi = 0.35
velocities = "random"
velocity_scale = 1.0
seed = 7
[[effects]]
type = "lubrication"
[[effects]]
type = "repulsion"
[integrator]
dt = 1e-3
[run]
steps = {}
[output]
progress = false
)",
                                            quick ? 300 : 3000));
  Simulation sim(sc);
  const Vec3 p0 = total_momentum(sim.spheres());
  double scale = 0.0;
  for (std::size_t i = 0; i < sim.spheres().size(); ++i)
    scale += sim.spheres().mass[i] * sim.spheres().v[i].norm();
  for (long k = 0; k < sim.derived().steps; ++k) sim.step();
  const double drift = (total_momentum(sim.spheres()) - p0).norm() / scale;
  return {check_abs(name, "|P_end - P_0| / sum m|v_0|", drift, 0.0, 1e-12,
                    fmt::format("{} spheres, {} steps, ball_melrose + repulsion", sim.derived().n,
                                sim.derived().steps))};
}

std::vector<CaseResult> case_thinning_limits(bool quick, const std::string& out_dir) {
  const std::string name = "thinning_limits";
  std::vector<CaseResult> rows;
  // (a) limits: identical results (bitwise) with gdot_c -> inf or m = 0
  ShearSpec base;
  base.length = quick ? 8.0 : 10.0;
  base.strain = quick ? 0.1 : 0.5;
  base.transient = 0.0;
  const RunResult newt = run_shear(name, base, "", "");
  ShearSpec inf = base;
  inf.rheology = "power_law_cutoff";
  inf.gdot_c_star = std::numeric_limits<double>::infinity();
  ShearSpec m0 = base;
  m0.rheology = "power_law_cutoff";
  m0.gdot_c_star = 1.0;
  m0.m = 0.0;
  const RunResult r_inf = run_shear(name, inf, "", "");
  const RunResult r_m0 = run_shear(name, m0, "", "");
  rows.push_back(check_abs(name, "gdot_c = inf: eta_r - eta_r(newtonian)", r_inf.eta_r - newt.eta_r,
                           0.0, 0.0, "must be identical (bitwise)"));
  rows.push_back(check_abs(name, "m = 0: eta_r - eta_r(newtonian)", r_m0.eta_r - newt.eta_r, 0.0,
                           0.0, "must be identical (bitwise)"));
  // (b) thinning: gdot_c*/gdot* = 10, m = 0.35 at phi = 0.4 lowers eta_r by > 3 standard errors
  ShearSpec n2;
  n2.length = quick ? 10.0 : 12.0;
  n2.strain = quick ? 4.5 : 8.0;
  n2.transient = quick ? 0.5 : 1.0;
  ShearSpec t2 = n2;
  t2.rheology = "power_law_cutoff";
  t2.gdot_c_star = 10.0 * n2.gdot_star;
  t2.m = 0.35;
  const RunResult rn = run_shear(name, n2, out_dir, "newtonian");
  const RunResult rt = run_shear(name, t2, out_dir, "thinning");
  const double err = std::sqrt(rn.eta_r_err * rn.eta_r_err + rt.eta_r_err * rt.eta_r_err);
  CaseResult c = check_true(
      name,
      fmt::format("eta_r newtonian {:.3f}+-{:.3f} > thinning {:.3f}+-{:.3f} by > 3 sigma", rn.eta_r,
                  rn.eta_r_err, rt.eta_r, rt.eta_r_err),
      rn.eta_r - rt.eta_r > 3.0 * err,
      fmt::format("difference {:.4f}, 3 sigma = {:.4f}", rn.eta_r - rt.eta_r, 3.0 * err));
  c.value = (rn.eta_r - rt.eta_r) / err;
  c.reference = 3.0;
  rows.push_back(c);
  // (c) V^(1-m) scaling of the pair force in the thinning regime (two spheres at s = 0.01)
  SolventParams sp;
  sp.rheology = "power_law_cutoff";
  sp.gdot_c_star = 1.0;
  sp.m = 0.35;
  LubricationParams lp;
  lp.model = "squeeze";
  Lubrication lub(lp, SolventRheology(sp));
  std::vector<double> lv, lf;
  for (double V : {1.0, 10.0, 100.0, 1000.0}) {
    Geometry geo;
    geo.box.length = Vec3(20, 20, 20);
    Spheres s2;
    s2.add(Vec3(8.995, 10, 10), 1.0, 1.0, Vec3(0.5 * V, 0, 0));
    s2.add(Vec3(11.005, 10, 10), 1.0, 1.0, Vec3(-0.5 * V, 0, 0));
    ForceComponent fc;
    fc.reset(2);
    lub.compute(geo, s2, {{0, 1}}, fc);
    lv.push_back(std::log(V));
    lf.push_back(std::log(std::abs(fc.force[0].x())));
  }
  const double slope = (lf.back() - lf.front()) / (lv.back() - lv.front());
  rows.push_back(check_abs(name, "d ln F / d ln V in the thinning regime", slope, 1.0 - sp.m, 1e-10,
                           "F = eta(gdot_loc) a_sq V with gdot_loc ~ V: exponent 1 - m"));
  return rows;
}

std::vector<CaseResult> case_ld_viscosity_phi(bool quick, const std::string& out_dir) {
  const std::string name = "ld_viscosity_phi";
  std::vector<CaseResult> rows;
  const std::vector<double> phis =
      quick ? std::vector<double>{0.3, 0.4} : std::vector<double>{0.3, 0.4, 0.45};
  std::vector<double> eta, err;
  PlotSpec plot;
  plot.title = "lubrication dynamics eta_r(phi), Newtonian, h_cut = 0.5 a, gdot* = 10";
  plot.xlabel = "phi";
  plot.ylabel = "eta_r";
  PlotSeries sim_s, kd, zh;
  sim_s.label = "sphlub (wall stress)";
  sim_s.markers = true;
  kd.label = "Krieger-Dougherty phi_m = 0.63";
  zh.label = "Zarraga et al. 2000 fit";
  for (double phi : phis) {
    ShearSpec s;
    s.length = quick ? 10.0 : 14.0;
    s.phi = phi;
    s.strain = quick ? 1.5 : 5.0;
    s.transient = quick ? 0.5 : 1.0;
    const RunResult r = run_shear(name, s, out_dir, fmt::format("phi_{}", phi));
    const double kdv = krieger_dougherty(phi);
    const double zv = zarraga_fit(phi);
    rows.push_back(report(
        name,
        fmt::format("phi={}: eta_r {:.3f}+-{:.3f} / Krieger-Dougherty", phi, r.eta_r, r.eta_r_err),
        r.eta_r / kdv, 1.0, "physics.md 4.3, phi_m = 0.63; LD cut-off h_cut = 0.5 a"));
    rows.push_back(report(name, fmt::format("phi={}: eta_r / Zarraga fit", phi), r.eta_r / zv, 1.0,
                          "exp(-2.34 phi)(1 - phi/0.62)^-3"));
    eta.push_back(r.eta_r);
    err.push_back(r.eta_r_err);
    sim_s.x.push_back(phi);
    sim_s.y.push_back(r.eta_r);
    sim_s.yerr.push_back(r.eta_r_err);
  }
  for (double phi = 0.0; phi <= 0.5; phi += 0.01) {
    kd.x.push_back(phi);
    kd.y.push_back(krieger_dougherty(phi));
    zh.x.push_back(phi);
    zh.y.push_back(zarraga_fit(phi));
  }
  bool mono = true;
  for (std::size_t k = 1; k < eta.size(); ++k) mono = mono && eta[k] > eta[k - 1];
  rows.push_back(check_true(name, "eta_r increases with phi", mono, "physical requirement"));
  bool above = true;
  for (std::size_t k = 0; k < eta.size(); ++k) above = above && eta[k] > 1.0 + 2.5 * phis[k];
  rows.push_back(check_true(name, "eta_r above Einstein 1 + 2.5 phi", above,
                            "lubrication adds to the dilute limit"));
  if (!out_dir.empty()) {
    plot.series = {sim_s, kd, zh};
    std::filesystem::create_directories(out_dir + "/" + name);
    write_svg_plot(out_dir + "/" + name + "/eta_r_vs_phi.svg", plot);
  }
  return rows;
}

}  // namespace sphlub
