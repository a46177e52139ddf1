#include "sim/report.hpp"

#include "io/sphere_files.hpp"

#include <fmt/format.h>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.hpp"
#include "io/output_files.hpp"
#include "io/svg_plot.hpp"
#include "sim/summary.hpp"

namespace sphlub {

void write_file(const std::string& path, const std::string& text) {
  write_file_atomic(path, text);
}

std::string warnings_text(const RunWarnings& w, const IntegratorParams& ip) {
  if (!w.any() && w.substeps_redone == 0) return "";
  return fmt::format(
      "warnings: {} steps with unconverged sweeps (sweep_tol {:g}, max_sweeps {}), {} steps "
      "with the sub-step count capped (max_substeps {}), {} samples with a gap below the "
      "lubrication floor h_min; {} sub-steps redone to resolve closing gaps (normal)\n",
      w.unconverged_sweeps, ip.sweep_tol, ip.max_sweeps, w.substeps_capped, ip.max_substeps,
      w.gap_below_floor, w.substeps_redone);
}

std::string sections_text(const ParamSections& secs) {
  std::string o;
  for (const auto& [name, params] : secs) {
    o += "[" + name + "]\n";
    for (const ParamInfo& p : params)
      o += fmt::format("  {:<18} = {:<22} default {:<14} [{}]  {}\n", p.key, p.value, p.fallback,
                       p.dimension, p.doc);
  }
  return o;
}

namespace {

ParamSections sections(const Simulation& sim) {
  const Scene& sc = sim.scene();
  std::vector<std::pair<std::string, std::vector<ParamInfo>>> out;
  out.push_back({"box", describe_params(sc.box)});
  out.push_back({"walls", describe_params(sc.walls)});
  out.push_back({"spheres", describe_params(sc.spheres)});
  out.push_back({"solvent", describe_params(sc.solvent)});
  for (std::size_t k = 0; k < sc.effects.size(); ++k) {
    out.push_back(
        {"effects[" + std::to_string(k) + "] type = \"" + std::string(sc.effects[k]->type()) + "\"",
         sc.effects[k]->parameters()});
  }
  out.push_back({"integrator", describe_params(sc.integrator)});
  out.push_back({"neighbor", describe_params(sc.neighbor)});
  out.push_back({"run", describe_params(sc.run)});
  out.push_back({"output", describe_params(sc.output)});
  return out;
}

std::vector<std::pair<std::string, std::string>> derived_rows(const Simulation& sim) {
  const Derived& d = sim.derived();
  const Scene& sc = sim.scene();
  std::vector<std::pair<std::string, std::string>> r;
  r.push_back({"N (spheres)", fmt::format("{}", d.n)});
  r.push_back({"phi (volume fraction)", fmt::format("{:.6g}", d.phi)});
  r.push_back({"gdot (nominal 2 V_w / L_z) [F0/(eta0 a^2)]", fmt::format("{:.6g}", d.gdot)});
  r.push_back({"gdot* = 6 pi eta0 a^2 gdot / F0", fmt::format("{:.6g}", d.gdot_star)});
  r.push_back({"gdot* convention", kShearRateConvention});
  r.push_back({"V_w (wall speed) [a F0/(eta0 a^2)]", fmt::format("{:.6g}", d.wall_speed)});
  r.push_back({"dt [eta0 a^2/F0]", fmt::format("{:.6g}", d.dt)});
  r.push_back({"steps", fmt::format("{}", d.steps)});
  r.push_back({"transient steps", fmt::format("{}", d.transient_steps)});
  r.push_back({"Stokes number density a^2 gdot / eta0", fmt::format("{:.3g}", d.stokes)});
  if (d.lubrication_explicit_limit > 0.0) {
    r.push_back({"lubrication explicit limit 2 m_r/a_sq(h_min) [eta0 a^2/F0]",
                 fmt::format("{:.4g} (dt is {:.3g} x this)", d.lubrication_explicit_limit,
                             d.dt / d.lubrication_explicit_limit)});
  }
  if (sc.solvent.rheology != "newtonian") {
    r.push_back({"gdot_c*/gdot*", fmt::format("{:.6g}", d.gdot_c_star / d.gdot_star)});
  }
  return r;
}

std::string fields_text(const Simulation& sim) {
  std::string f = "x, v, radius, mass";
  f += ", omega, inertia";  // always held: spheres are rigid bodies
  for (const auto& e : sim.force_field().effects)
    f += ", force/torque/virial[" + std::string(e->type()) + "]";
  if (!sim.force_field().effects.empty()) f += ", Verlet pair list";
  return f;
}

}  // namespace

std::string describe_text(const Simulation& sim) {
  const Scene& sc = sim.scene();
  std::ostringstream o;
  o << fmt::format("sphlub {} scene: {}{}\n", SPHLUB_VERSION, sc.name,
                   sc.title.empty() ? "" : "  (" + sc.title + ")");
  o << "units: length a (sphere radius), viscosity eta0, force F0 (repulsion scale); time "
       "eta0 a^2/F0\n";
  o << "mode: lubrication dynamics (spheres without an explicit fluid)\n";
  if (sc.solvent.rheology == "power_law_cutoff") {
    o << kThinningLawNote;
  }
  o << sections_text(sections(sim));
  o << "fields allocated: " << fields_text(sim) << "\n";
  o << "cut-offs (surface gap, a):";
  for (const auto& e : sim.force_field().effects)
    o << fmt::format(" {} {:.4g};", e->type(), e->gap_cutoff());
  o << fmt::format(" neighbour list centre cut-off {:.4g} + skin {:.4g}\n",
                   sim.neighbor_list().cutoff(), sim.neighbor_list().skin());
  o << "derived:\n";
  for (const auto& [k, v] : derived_rows(sim)) o << fmt::format("  {:<58} {}\n", k, v);
  return o.str();
}

std::string describe_json(const Simulation& sim) {
  nlohmann::json j = {
      {"scene", sim.scene().name}, {"title", sim.scene().title}, {"mode", sim.mode()}};
  j.update(describe_object(sim.scene(), sections(sim), derived_rows(sim)));
  return j.dump(1);
}

std::string forces_csv(Simulation& sim) {
  sim.evaluate();
  const Spheres& s = sim.spheres();
  std::string o = "# sphlub forces; scene " + sim.scene().name +
                  "; force in F0, torque in F0 a; totals over all effects\nid,fx,fy,fz,tx,ty,tz\n";
  for (std::size_t i = 0; i < s.size(); ++i) {
    Vec3 f = Vec3::Zero(), t = Vec3::Zero();
    for (const ForceComponent& c : sim.force_field().components) {
      f += c.force[i];
      t += c.torque[i];
    }
    o += fmt::format("{},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}\n", i + 1, f.x(), f.y(),
                     f.z(), t.x(), t.y(), t.z());
  }
  return o;
}

std::string forces_json(Simulation& sim) {
  sim.evaluate();
  const auto& ff = sim.force_field();
  const Spheres& s = sim.spheres();
  auto vec = [](const Vec3& v) { return nlohmann::json{v.x(), v.y(), v.z()}; };
  auto vecs = [&](const std::vector<Vec3>& v) {
    nlohmann::json a = nlohmann::json::array();
    for (const Vec3& x : v) a.push_back(vec(x));
    return a;
  };
  std::vector<Vec3> ft(s.size(), Vec3::Zero()), tt(s.size(), Vec3::Zero());
  nlohmann::json comps = nlohmann::json::array();
  for (const ForceComponent& fc : ff.components) {
    for (std::size_t i = 0; i < s.size(); ++i) {
      ft[i] += fc.force[i];
      tt[i] += fc.torque[i];
    }
    const Mat3 st = fc.stress(sim.geometry().box.volume());
    comps.push_back({{"name", fc.name},
                     {"pair_count", fc.pair_count},
                     {"wall_count", fc.wall_count},
                     {"wall_force", {vec(fc.wall_force[0]), vec(fc.wall_force[1])}},
                     {"force", vecs(fc.force)},
                     {"torque", vecs(fc.torque)},
                     {"stress", {vec(st.row(0)), vec(st.row(1)), vec(st.row(2))}}});
  }
  const nlohmann::json j = {{"scene", sim.scene().name},
                            {"n", s.size()},
                            {"units", {{"force", "F0"}, {"torque", "F0 a"}, {"stress", "F0/a^2"}}},
                            {"components", comps},
                            {"total", {{"force", vecs(ft)}, {"torque", vecs(tt)}}},
                            {"neighbor_pairs", sim.neighbor_list().pairs().size()}};
  return j.dump() + "\n";
}

std::string forces_text(Simulation& sim) {
  sim.evaluate();
  const auto& ff = sim.force_field();
  std::ostringstream o;
  o << fmt::format("{} spheres, {} neighbour-list pairs\n", sim.spheres().size(),
                   sim.neighbor_list().pairs().size());
  for (const ForceComponent& fc : ff.components) {
    double fmax = 0.0, tmax = 0.0;
    Vec3 sum = Vec3::Zero();
    for (std::size_t i = 0; i < fc.force.size(); ++i) {
      fmax = std::max(fmax, fc.force[i].norm());
      tmax = std::max(tmax, fc.torque[i].norm());
      sum += fc.force[i];
    }
    o << fmt::format(
        "  {:<12} pairs {:>7}  wall contacts {:>5}  max|F| {:.6e} F0  max|T| {:.6e} F0 a  "
        "|sum F + F_walls| {:.2e}\n",
        fc.name, fc.pair_count, fc.wall_count, fmax, tmax,
        (sum + fc.wall_force[0] + fc.wall_force[1]).norm());
  }
  return o.str();
}

void write_gap_samples(const std::string& dir, const std::vector<GapSample>& samples, double gdot) {
  namespace fs = std::filesystem;
  std::ostringstream gs;
  gs << "# local gap shear rates of lubricated pairs after the transient; gdot_loc = "
        "(9/8)(|n.v|/s) sqrt(3a'/(2s)); nominal gdot = "
     << fmt::format("{:.10g}", gdot) << "\n";
  gs << "s,v_n,gdot_loc,gdot_loc_over_gdot\n";
  for (const GapSample& g : samples)
    gs << fmt::format("{:.8e},{:.8e},{:.8e},{:.8e}\n", g.s, g.v_n, g.gdot_loc,
                      gdot > 0 ? g.gdot_loc / gdot : 0.0);
  write_file((fs::path(dir) / "gap_samples.csv").string(), gs.str());
  if (!samples.empty() && gdot > 0) {
    PlotSpec g;
    g.title = "local gap shear rate (seed Fig. 2)";
    g.xlabel = "gap s / a";
    g.ylabel = "gdot_loc / gdot";
    g.log_x = g.log_y = true;
    PlotSeries sc;
    sc.label = "lubricated pairs";
    sc.line = false;
    sc.markers = true;
    for (const GapSample& q : samples) {
      sc.x.push_back(q.s);
      sc.y.push_back(q.gdot_loc / gdot);
    }
    g.series.push_back(sc);
    PlotSeries env;
    env.label = "V = 2 a gdot: (9/8)(a/s)(3a/s)^(1/2)";
    for (double s = 1e-4; s <= 1.0; s *= 1.5) {
      env.x.push_back(s);
      env.y.push_back((9.0 / 8.0) * (2.0 / s) * std::sqrt(3.0 * 0.5 / (2.0 * s)));
    }
    g.series.push_back(env);
    write_svg_plot((fs::path(dir) / "gap_shear_rates.svg").string(), g);
  }
}

void write_run_outputs(const std::string& dir, const Simulation& sim, const RunResult& res) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError(dir, "--out", "cannot create the output folder: " + ec.message());
  const Derived& d = sim.derived();
  const double eta0 = sim.scene().solvent.eta0;

  ParticleCounts counts;
  counts.spheres = d.n;
  nlohmann::json j = summary_head(sim, res, counts, static_cast<double>(d.n));
  nlohmann::json tensors = nlohmann::json::object();
  for (std::size_t c = 0; c < res.components.size(); ++c) {
    const Mat3& m = res.stress_component[c];
    tensors[res.components[c]] = {
        {m(0, 0), m(0, 1), m(0, 2)}, {m(1, 0), m(1, 1), m(1, 2)}, {m(2, 0), m(2, 1), m(2, 2)}};
  }
  if (sim.scene().walls.enabled) {
    RheologyContext r;
    r.definition = "1 + sigma_xz(particles on walls) / (eta0 gdot_eff)";
    r.gdot_nominal = d.gdot;
    r.gdot_eff_err = res.gdot_eff_err;
    r.eta0 = eta0;
    r.phi = d.phi;
    r.transient_strain = sim.scene().run.transient_strain;
    j["rheology"] = rheology_object(res, r);
  }
  j["integrator"] = integrator_object(res.warnings, res.max_sweeps_used, res.max_substeps_used);
  j["lubrication_dynamics"] = {{"sigma_xz", res.sigma_particles + eta0 * res.gdot_eff},
                               {"sigma_xz_particles", res.sigma_particles},
                               {"sigma_xz_particles_err", res.sigma_particles_err},
                               {"stress_tensor_by_effect", tensors},
                               {"min_gap", res.min_gap},
                               {"momentum_residual", res.momentum_residual}};
  j["describe"] = describe_object(sim.scene(), sections(sim), derived_rows(sim));
  write_summary(dir, j);

  std::ostringstream ts;
  ts << "# sphlub time series; scene " << sim.scene().name
     << "; sigma in F0/a^2, gdot in F0/(eta0 a^2)\n";
  ts << "step,strain,time,gdot_eff,sigma_particles,eta_r_inst";
  for (const std::string& c : res.components) ts << ",sigma_" << c;
  ts << ",min_gap,sweeps,substeps,kinetic\n";
  for (const Sample& s : res.series) {
    ts << fmt::format("{},{:.8g},{:.8g},{:.10g},{:.10g},{:.10g}", s.step, s.strain, s.time,
                      s.gdot_eff, s.sigma_particles,
                      s.gdot_eff != 0.0 ? 1.0 + s.sigma_particles / (eta0 * s.gdot_eff) : 0.0);
    for (double v : s.sigma) ts << fmt::format(",{:.10g}", v);
    ts << fmt::format(",{:.6e},{:.3g},{:.3g},{:.6e}\n", s.min_gap, s.sweeps, s.substeps, s.kinetic);
  }
  write_file((fs::path(dir) / "timeseries.csv").string(), ts.str());

  write_gap_samples(dir, res.gap_samples, d.gdot);
  const VelocityProfile& vp = res.profile;
  if (!vp.z.empty()) {
    std::ostringstream vs;
    vs << "# mean sphere velocity along x per z bin, over the samples after the transient; z in a, "
          "vx in a F0/(eta0 a^2); scene "
       << sim.scene().name << "\n";
    vs << fmt::format("# fit: vx = A + B z over the bulk, A = {:.10g}, B = {:.10g}\n",
                      vp.fit_intercept, vp.fit_slope);
    vs << fmt::format("# bulk: {:.6g} < z < {:.6g} (bulk_margin {:.3g})\n",
                      vp.bulk_margin * sim.geometry().box.length.z(),
                      (1.0 - vp.bulk_margin) * sim.geometry().box.length.z(), vp.bulk_margin);
    vs << "z,vx_mean,count,in_bulk,vx_fit\n";
    const double lz = sim.geometry().box.length.z();
    for (std::size_t b = 0; b < vp.z.size(); ++b) {
      if (vp.count[b] == 0) continue;  // no sphere centre there (e.g. within a of a wall)
      const bool bulk = vp.z[b] > vp.bulk_margin * lz && vp.z[b] < (1.0 - vp.bulk_margin) * lz;
      vs << fmt::format("{:.8g},{:.10g},{},{},{:.10g}\n", vp.z[b], vp.vx_mean[b], vp.count[b],
                        bulk ? 1 : 0, vp.fit_intercept + vp.fit_slope * vp.z[b]);
    }
    write_file((fs::path(dir) / "velocity_profile.csv").string(), vs.str());
  }
  // the final state, loadable as a scene's spheres (source = "csv", velocities = "file")
  write_sphere_csv((fs::path(dir) / "spheres_final.csv").string(), sim.spheres());
  write_file((fs::path(dir) / "scene.toml").string(),
             "# resolved scene (after --set)\n" + sim.scene().source_text + "\n");
  write_file((fs::path(dir) / "describe.txt").string(), describe_text(sim));

  // plots
  PlotSpec p;
  p.title = fmt::format("eta_r vs strain (phi = {:.3f}, gdot* = {:.3g}); mean {:.4g} +- {:.2g}",
                        d.phi, d.gdot_star, res.eta_r, res.eta_r_err);
  p.xlabel = "strain";
  p.ylabel = "eta_r (instantaneous)";
  PlotSeries ser;
  ser.label = "1 + sigma_xz / (eta0 gdot_eff)";
  for (const Sample& s : res.series) {
    if (s.gdot_eff == 0.0) continue;
    ser.x.push_back(s.strain);
    ser.y.push_back(1.0 + s.sigma_particles / (eta0 * s.gdot_eff));
  }
  p.series.push_back(ser);
  write_svg_plot((fs::path(dir) / "eta_r_vs_strain.svg").string(), p);
}

}  // namespace sphlub
