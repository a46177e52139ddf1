// FluidRun's describe text and JSON, and the outputs of an SPH run: summary.json,
// timeseries.csv, profiles.csv, describe.txt, scene.toml and the SVG plots.
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

#include "core/constants.hpp"
#include "io/sphere_files.hpp"
#include "io/svg_plot.hpp"
#include "sim/fluid_run.hpp"
#include "sim/report.hpp"
#include "sim/summary.hpp"

namespace sphlub {

double FluidRun::spheres_volume_fraction() const {
  double vs = 0.0;
  for (double a : sp_.radius) vs += 4.0 / 3.0 * kPi * a * a * a;
  return vs / scene_.box.length.prod();
}

std::vector<std::pair<std::string, std::string>> FluidRun::derived_rows() const {
  const FluidDerived& d = d_;
  std::vector<std::pair<std::string, std::string>> r;
  auto g = [](double x) { return fmt::format("{:.6g}", x); };
  r.push_back({"fluid particles", fmt::format("{}", d.n_fluid)});
  r.push_back(
      {"wall particles (layers per wall)", fmt::format("{} ({})", d.n_wall, d.wall_layers)});
  if (d.n_spheres > 0) {
    r.push_back(
        {"spheres (boundary particles)", fmt::format("{} ({})", d.n_spheres, d.n_boundary)});
    r.push_back({"phi (volume fraction)", g(spheres_volume_fraction())});
    r.push_back({"a/dx (sphere radius in lattice spacings)", g(sp_.max_radius() / d.dx)});
    r.push_back({"sphere motion", prescribed_ ? "prescribed" : "free rigid bodies"});
    r.push_back({"gdot (nominal 2 V_w / L_z) [F0/(eta0 a^2)]", g(d.gdot)});
    r.push_back({"gdot* = 6 pi eta0 a^2 gdot / F0", g(shear_rate_to_star(d.gdot, d.eta))});
    r.push_back({"gdot* convention", kShearRateConvention});
    r.push_back({"Re_p = rho gdot a^2 / eta0", g(d.rho * d.gdot / d.eta)});
    if (scene_.solvent.rheology != "newtonian" && d.gdot > 0.0)
      r.push_back(
          {"gdot_c*/gdot*", g(scene_.solvent.gdot_c_star / shear_rate_to_star(d.gdot, d.eta))});
  }
  r.push_back({"kernel h, support r_c [a]", fmt::format("{:.6g}, {:.6g}", d.h, d.support)});
  r.push_back({"rho_ref = m d_lattice [eta0^2/(F0 a^2)]", g(d.rho_ref)});
  r.push_back({"nu = eta0 / rho [a^2/t0]", g(d.nu)});
  r.push_back({"U_ref [a/t0]", g(d.u_ref)});
  r.push_back({"sound speed c [a/t0]", g(d.c)});
  r.push_back({"Mach U_ref/c", g(d.mach)});
  r.push_back({"Reynolds U_ref L / nu", g(d.reynolds)});
  r.push_back({"background pressure p_b [F0/a^2]", g(d.p_background)});
  r.push_back({"V_w (wall speed) [a/t0]", g(d.wall_speed)});
  r.push_back({"dt limit, sound 0.25 h/c [t0]", g(d.dt_sound)});
  r.push_back({"dt limit, viscous 0.125 rho h^2/eta [t0]", g(d.dt_viscous)});
  if (d.force_limit_from_body_force)
    r.push_back({"dt limit, force 0.25 sqrt(h/|g|): body force only, the run's may be shorter [t0]",
                 g(d.dt_force)});
  else
    r.push_back({"dt limit, force 0.25 sqrt(h/|a|max) at t = 0 [t0]", g(d.dt_force)});
  r.push_back({"dt used [t0]", g(d.dt)});
  r.push_back({"steps", fmt::format("{}", d.steps)});
  r.push_back({"run time [t0]", g(d.run_time)});
  r.push_back({"analytic reference", d.flow_name});
  return r;
}

namespace {

ParamSections fluid_sections(const Scene& sc) {
  ParamSections out;
  out.push_back({"box", describe_params(sc.box)});
  out.push_back({"walls", describe_params(sc.walls)});
  if (sc.spheres.source != "none") out.push_back({"spheres", describe_params(sc.spheres)});
  out.push_back({"solvent", describe_params(sc.solvent)});
  out.push_back({"fluid", describe_params(sc.fluid)});
  for (std::size_t k = 0; k < sc.effects.size(); ++k)
    out.push_back(
        {"effects[" + std::to_string(k) + "] type = \"" + std::string(sc.effects[k]->type()) + "\"",
         sc.effects[k]->parameters()});
  if (sc.spheres.source != "none") {
    out.push_back({"integrator", describe_params(sc.integrator)});
    out.push_back({"neighbor", describe_params(sc.neighbor)});
  }
  out.push_back({"run", describe_params(sc.run)});
  out.push_back({"output", describe_params(sc.output)});
  return out;
}

}  // namespace

std::string FluidRun::describe_text() const {
  const Scene& sc = scene_;
  std::ostringstream o;
  o << fmt::format("sphlub {} scene: {}{}\n", SPHLUB_VERSION, sc.name,
                   sc.title.empty() ? "" : "  (" + sc.title + ")");
  o << "units: length a, viscosity eta0, force F0; time t0 = eta0 a^2/F0, velocity a/t0\n";
  o << fmt::format(
      "mode: {} (physics.md 2): {} kernel, number-density summation, {} "
      "equation of state, {} viscous force, velocity Verlet{}{}\n",
      sp_.size() > 0 ? "SPH suspension, rigid spheres of boundary particles"
                     : "SPH fluid without spheres",
      sc.fluid.kernel, sc.fluid.eos,
      sc.fluid.model.viscous == "morris" ? "Morris-Fox-Zhu 1997" : "Espanol-Revenga 2003",
      sc.walls.enabled ? fmt::format("; walls of particles, Morris extrapolation beta <= {:g}",
                                     sc.fluid.model.wall_beta_max)
                       : "; fully periodic",
      sp_.size() > 0
          ? fmt::format("; sphere no-slip by Morris extrapolation ({}, beta <= {:g}, d_f >= "
                        "{:g} dx); splitting integrator for the spheres (physics.md 2.6)",
                        sc.fluid.model.sphere_extrapolation, sc.fluid.model.sphere_beta_max,
                        sc.fluid.model.sphere_floor_over_dx)
          : "");
  if (sp_.size() > 0 && sc.solvent.rheology == "power_law_cutoff") o << kThinningLawNote;
  o << sections_text(fluid_sections(sc));
  o << "time step: " << (sc.integrator.dt > 0.0 ? "integrator.dt" : "min of the criteria below")
    << ", shortened so that whole steps end at the run time\n";
  o << "derived:\n";
  for (const auto& [k, v] : derived_rows()) o << fmt::format("  {:<58} {}\n", k, v);
  return o.str();
}

std::string FluidRun::describe_json() const {
  nlohmann::json j = {{"scene", scene_.name}, {"title", scene_.title}, {"mode", mode()}};
  j.update(describe_object(scene_, fluid_sections(scene_), derived_rows()));
  return j.dump(1);
}

void write_fluid_outputs(const std::string& dir, const FluidRun& run, const FluidRunResult& res) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);  // a failure shows as the first file's write error
  const FluidDerived& d = run.derived();
  const auto path = [&](const char* f) { return (fs::path(dir) / f).string(); };
  ParticleCounts counts;
  counts.spheres = d.n_spheres;
  counts.fluid = d.n_fluid;
  counts.wall = d.n_wall;
  counts.sphere_boundary = d.n_boundary;
  nlohmann::json j =
      summary_head(run, res, counts, static_cast<double>(d.n_fluid + d.n_wall + d.n_boundary));
  nlohmann::json sph = {{"profile_error_over_u_ref", res.profile_error},
                        {"wall_stress_over_analytic", res.wall_stress_ratio},
                        {"bulk_shear_rate", res.bulk_shear_rate},
                        {"decay_rate_over_analytic", res.decay_rate_ratio},
                        {"density_deviation",
                         {{"max", res.density_dev_max},
                          {"p99_mean", res.density_dev_p99_mean},
                          {"max_sphere_distance", res.density_dev_sphere_dist},
                          {"max_wall_distance", res.density_dev_wall_dist}}}};
  if (d.n_spheres > 0) {
    // rheology: the mean wall stress after the transient by component (the fluid "sph" and each
    // effect) and its share of eta_r
    if (run.scene().walls.enabled) {
      RheologyContext r;
      r.definition = "sigma_xz(fluid and effects on walls) / (eta0 gdot_eff)";
      r.gdot_nominal = d.gdot;
      r.gdot_eff_err = std::numeric_limits<double>::quiet_NaN();  // not estimated (null)
      r.eta0 = d.eta;
      r.phi = run.spheres_volume_fraction();
      r.transient_strain = run.scene().run.transient_strain;
      j["rheology"] = rheology_object(res, r);
    }
    j["integrator"] = integrator_object(res.warnings, -1, -1);
    // the effects' pair stresses (sphere-sphere lubrication, repulsion): the part of the
    // suspension stress they carry, and over eta0 gdot_eff
    nlohmann::json vir = nlohmann::json::object(), vir_eta = nlohmann::json::object();
    for (std::size_t c = 1; c < res.components.size(); ++c) {
      vir[res.components[c]] = res.virial_xz_component[c - 1];
      vir_eta[res.components[c]] = res.virial_xz_component[c - 1] / (d.eta * res.gdot_eff);
    }
    sph["phi_bulk"] = res.phi_bulk;
    sph["virial_xz_by_effect"] = vir;
    sph["virial_eta_r_by_effect"] = vir_eta;
    // the SPH force and torque on each sphere at the end (at most 100 spheres listed)
    const FluidState& st = run.state();
    nlohmann::json ft = nlohmann::json::array();
    for (std::size_t k = 0; k < st.body_force.size() && k < 100; ++k) {
      const Vec3 &f = st.body_force[k], &t = st.body_torque[k];
      ft.push_back({f.x(), f.y(), f.z(), t.x(), t.y(), t.z()});
    }
    sph["force_torque_on_spheres"] = ft;
  }
  j["sph"] = sph;
  j["describe"] = describe_object(run.scene(), fluid_sections(run.scene()), run.derived_rows());
  write_summary(dir, j);

  std::ostringstream ts;
  ts << "# SPH fluid time series; scene " << run.scene().name << "; " << d.flow_name
     << "\n# time in t0 = eta0 a^2/F0, energy in F0 a, stress in F0/a^2; sigma = eta du/dz at "
        "each wall from the fluid's pair forces on the wall particles\n";
  const bool susp = d.n_spheres > 0;
  ts << "step,time,kinetic,kinetic_analytic,density_dev,max_speed,sigma_bottom,sigma_top,"
        "sigma_analytic"
     << (susp ? ",strain,sigma_effects_bottom,sigma_effects_top,gdot_eff,eta_r,min_gap,phi_bulk"
              : "")
     << "\n";
  for (const FluidSample& q : res.series) {
    ts << fmt::format("{},{:.10g},{:.10g},{:.10g},{:.6e},{:.8g},{:.10g},{:.10g},{:.10g}", q.step,
                      q.time, q.kinetic, q.kinetic_analytic, q.density_dev, q.max_speed, q.sigma[0],
                      q.sigma[1], q.sigma_analytic);
    if (susp)
      ts << fmt::format(",{:.8g},{:.10g},{:.10g},{:.10g},{:.10g},{:.6e},{:.6g}", d.gdot * q.time,
                        q.sigma_effects[0], q.sigma_effects[1], q.gdot_eff, q.eta_r, q.min_gap,
                        q.phi_bulk);
    ts << "\n";
  }
  write_file(path("timeseries.csv"), ts.str());

  std::ostringstream ps;
  const FluidProfile& p0 = res.profiles.front();
  ps << "# SPH velocity profiles against the analytic solution (" << d.flow_name << "); "
     << p0.quantity << " in layers of dx = " << d.dx << " a along " << p0.coordinate
     << "; velocity in a/t0\n";
  ps << "time," << p0.coordinate << ",value,analytic,count\n";
  for (const FluidProfile& p : res.profiles)
    for (std::size_t l = 0; l < p.coord.size(); ++l)
      ps << fmt::format("{:.10g},{:.8g},{:.10g},{:.10g},{}\n", p.time, p.coord[l], p.value[l],
                        p.analytic[l], p.count[l]);
  write_file(path("profiles.csv"), ps.str());
  write_file(path("scene.toml"),
             "# resolved scene (after --set)\n" + run.scene().source_text + "\n");
  write_file(path("describe.txt"), run.describe_text());
  if (d.n_spheres > 0) {  // loadable as a scene's spheres (source = "csv", velocities = "file")
    write_sphere_csv(path("spheres_final.csv"), run.spheres());
    if (d.gdot > 0.0) write_gap_samples(dir, res.gap_samples, d.gdot);
    PlotSpec ep;
    ep.title = fmt::format("{}: eta_r = wall stress / (eta0 gdot_eff)", run.scene().name);
    ep.xlabel = "strain";
    ep.ylabel = "eta_r";
    PlotSeries es;
    es.label = fmt::format("eta_r (mean after strain {:g}: {:.3f} +- {:.3f})",
                           run.scene().run.transient_strain, res.eta_r, res.eta_r_err);
    for (const FluidSample& q : res.series) {
      if (q.step == 0 || !std::isfinite(q.eta_r)) continue;
      es.x.push_back(d.gdot * q.time);
      es.y.push_back(q.eta_r);
    }
    ep.series.push_back(es);
    write_svg_plot(path("eta_r_vs_strain.svg"), ep);
  }

  PlotSpec pl;
  pl.title = fmt::format("{}: SPH (markers) vs analytic (lines)", run.scene().name);
  pl.xlabel = p0.coordinate + " / a";
  pl.ylabel = p0.quantity;
  for (const FluidProfile& p : res.profiles) {
    PlotSeries sph, an;
    sph.label = fmt::format("SPH t = {:.3g}", p.time);
    sph.line = false;
    sph.markers = true;
    an.label = "";
    for (std::size_t l = 0; l < p.coord.size(); ++l) {
      sph.x.push_back(p.coord[l]);
      sph.y.push_back(p.value[l]);
      an.x.push_back(p.coord[l]);
      an.y.push_back(p.analytic[l]);
    }
    pl.series.push_back(sph);
    if (d.flow != FluidFlow::kNone) pl.series.push_back(an);
  }
  write_svg_plot(path("profiles.svg"), pl);
  PlotSpec tp;
  const bool tg = d.flow == FluidFlow::kTaylorGreen;
  tp.title = tg ? "kinetic energy: SPH vs E0 exp(-4 nu k^2 t)"
                : "wall shear stress eta du/dz: SPH (each wall) vs analytic";
  tp.xlabel = "t / t0";
  tp.ylabel = tg ? "kinetic energy [F0 a]" : "sigma_xz [F0/a^2]";
  tp.log_y = tg;
  PlotSeries a, b, c;
  a.label = tg ? "SPH" : "SPH bottom wall";
  b.label = "SPH top wall";
  c.label = "analytic";
  for (const FluidSample& q : res.series) {
    if (q.time <= 0.0 && !tg) continue;
    a.x.push_back(q.time);
    a.y.push_back(tg ? q.kinetic : q.sigma[0]);
    b.x.push_back(q.time);
    b.y.push_back(q.sigma[1]);
    c.x.push_back(q.time);
    c.y.push_back(tg ? q.kinetic_analytic : q.sigma_analytic);
  }
  tp.series.push_back(a);
  if (!tg) tp.series.push_back(b);
  if (d.flow != FluidFlow::kNone) tp.series.push_back(c);
  write_svg_plot(path(tg ? "energy.svg" : "wall_stress.svg"), tp);
}

}  // namespace sphlub
