#include "sim/simulation.hpp"

#include <fmt/format.h>
#include <chrono>
#include <cmath>
#include <limits>
#include <ostream>

#include "core/constants.hpp"
#include "core/error.hpp"
#include "effects/lubrication.hpp"
#include "observables/statistics.hpp"
#include "setup/build_spheres.hpp"
#include "sim/report.hpp"
#include "sim/run_length.hpp"

namespace sphlub {

namespace {

double pair_list_cutoff(const Spheres& s, const ForceField& ff) {
  return 2.0 * s.max_radius() + ff.max_gap_cutoff();
}

}  // namespace

Simulation::Simulation(const Scene& scene) : Simulation(scene, build_spheres(scene)) {}

Simulation::Simulation(const Scene& scene, Spheres spheres)
    : Run(scene),
      geo_(scene.geometry()),
      spheres_(std::move(spheres)),
      nl_(std::max(pair_list_cutoff(spheres_, ForceField{scene.effects, {}}), 1e-9),
          scene.neighbor.skin),
      integrator_(scene.integrator) {
  init();
}

void Simulation::init() {
  ff_.effects = scene_.effects;
  if (spheres_.image.size() != spheres_.size()) spheres_.image.assign(spheres_.size(), {0, 0, 0});
  if (spheres_.orientation.size() != spheres_.size())
    spheres_.orientation.assign(spheres_.size(), {1.0, 0.0, 0.0, 0.0});
  const std::string& file = scene_.name;
  // periodic lengths must hold the minimum image of the interaction range
  for (int k = 0; k < 3; ++k) {
    if (geo_.box.periodic[k] && geo_.box.length[k] < 2.0 * (nl_.cutoff() + nl_.skin())) {
      throw InputError(
          file, "box.length",
          fmt::format("periodic length {} = {:.6g} a is below 2 (interaction range + "
                      "skin) = {:.6g} a: enlarge the box",
                      "xyz"[k], geo_.box.length[k], 2.0 * (nl_.cutoff() + nl_.skin())));
    }
  }
  Derived& d = derived_;
  d.n = spheres_.size();
  double vs = 0.0;
  for (double r : spheres_.radius) vs += 4.0 / 3.0 * kPi * r * r * r;
  d.phi = vs / geo_.box.volume();
  d.gdot = geo_.nominal_shear_rate();
  d.gdot_star = shear_rate_to_star(d.gdot, scene_.solvent.eta0);
  d.wall_speed = geo_.walls.speed;
  d.dt = scene_.integrator.dt > 0.0 ? scene_.integrator.dt
                                    : scene_.integrator.strain_per_step / d.gdot;
  const char* dt_key = scene_.integrator.dt > 0.0 ? "integrator.dt" : "integrator.strain_per_step";
  d.steps = scene_.run.steps > 0 ? scene_.run.steps
            : scene_.run.time > 0.0
                ? checked_step_count(scene_.run.time / d.dt, file, "run.time",
                                     fmt::format("run.time / {}", dt_key))
                : checked_step_count(scene_.run.strain / (d.gdot * d.dt), file, "run.strain",
                                     fmt::format("run.strain / {}", dt_key));
  d.transient_steps =
      d.gdot > 0.0 ? checked_step_count(scene_.run.transient_strain / (d.gdot * d.dt), file,
                                        "run.transient_strain",
                                        fmt::format("run.transient_strain / {}", dt_key), 0.0)
                   : 0;
  if (d.gdot > 0.0 && d.transient_steps >= d.steps) {
    throw InputError(file, "run.transient_strain",
                     fmt::format("the transient ({} steps, strain {:g}) is not shorter than the "
                                 "run ({} steps): no sample would be averaged; lower "
                                 "run.transient_strain or lengthen the run",
                                 d.transient_steps, scene_.run.transient_strain, d.steps));
  }
  d.pair_cutoff = nl_.cutoff();
  d.stokes = spheres_.size() > 0
                 ? spheres_.mass[0] / (4.0 / 3.0 * kPi) * d.gdot / scene_.solvent.eta0
                 : 0.0;
  d.gdot_c_star = scene_.solvent.gdot_c_star;
  lub_ = dynamic_cast<const Lubrication*>(ff_.find("lubrication"));
  if (const Lubrication* lub = lub_) {
    double m = 0.0;
    for (double mi : spheres_.mass) m += mi;
    m /= std::max<std::size_t>(1, spheres_.size());
    d.lubrication_explicit_limit = lub->explicit_limit(spheres_.max_radius(), m);
  }
  nl_.update(geo_.box, spheres_.x, true);
  evaluate();
}

void Simulation::evaluate() {
  Integrator::evaluate_all(geo_, spheres_, ff_, nl_.pairs());
}

StepStats Simulation::step() {
  StepStats st = integrator_.step(geo_, spheres_, ff_, nl_, derived_.dt);
  time_ += derived_.dt;
  ++step_count_;
  return st;
}

void Simulation::start() {
  const std::size_t nc = ff_.effects.size();
  const double lz = geo_.box.length.z();
  // velocity profile bins of ~1 a over the channel, accumulated at the samples after the transient
  const std::size_t nbins =
      geo_.walls.enabled ? static_cast<std::size_t>(std::max(1.0, std::round(lz))) : 0;
  for (const auto& e : ff_.effects) rs_.res.components.emplace_back(e->type());
  rs_.p0 = total_momentum(spheres_);
  rs_.sig_acc.assign(nc, 0.0);
  rs_.stress_acc.assign(nc, Mat3::Zero());
  rs_.res.min_gap = min_surface_gap(geo_, spheres_, nl_.pairs());
  rs_.vx_sum.assign(nbins, 0.0);
  rs_.res.profile.count.assign(nbins, 0);
  rs_.res.profile.bulk_margin = scene_.output.bulk_margin;
}

// The accumulators live in rs_ so that a checkpoint holds them and a restart continues them.
bool Simulation::advance(long k) {
  const std::size_t nc = ff_.effects.size();
  const long every = scene_.output.every;
  const Lubrication* lub = lub_;
  const double lz = geo_.box.length.z();
  RunResult& res = rs_.res;
  VelocityProfile& prof = res.profile;
  const std::size_t nbins = rs_.vx_sum.size();
  const StepStats st = step();
  res.max_sweeps_used = std::max(res.max_sweeps_used, st.sweeps);
  res.max_substeps_used = std::max(res.max_substeps_used, st.substeps);
  for (std::size_t c = 0; c < nc; ++c) {
    const ForceComponent& fc = ff_.components[c];
    const Vec3 fw = fc.wall_force[0] + fc.wall_force[1];
    rs_.wall_impulse += derived_.dt * fw;
    rs_.wall_impulse_abs += derived_.dt * (fc.wall_force[0].norm() + fc.wall_force[1].norm());
    if (geo_.walls.enabled) rs_.sig_acc[c] += wall_shear_stress(geo_, fc);
  }
  rs_.sweeps_acc += static_cast<double>(st.sweeps);
  rs_.subs_acc += static_cast<double>(st.substeps);
  ++rs_.acc_n;
  if (k > derived_.transient_steps) {
    for (std::size_t c = 0; c < nc; ++c)
      rs_.stress_acc[c] += ff_.components[c].stress(geo_.box.volume());
    ++rs_.stress_n;
  }
  const bool sampled = k % every == 0 || k == derived_.steps;
  if (sampled) {
    Sample s;
    s.step = k;
    s.time = time_;
    s.strain = derived_.gdot * time_;
    s.sigma.resize(nc);
    for (std::size_t c = 0; c < nc; ++c) {
      s.sigma[c] = rs_.sig_acc[c] / static_cast<double>(rs_.acc_n);
      s.sigma_particles += s.sigma[c];
      rs_.sig_acc[c] = 0.0;
    }
    s.gdot_eff =
        geo_.walls.enabled ? bulk_shear_rate(geo_, spheres_, scene_.output.bulk_margin) : 0.0;
    s.min_gap = min_surface_gap(geo_, spheres_, nl_.pairs());
    res.min_gap = std::min(res.min_gap, s.min_gap);
    if (lub && s.min_gap < lub->params().h_min) ++res.warnings.gap_below_floor;
    s.sweeps = rs_.sweeps_acc / static_cast<double>(rs_.acc_n);
    s.substeps = rs_.subs_acc / static_cast<double>(rs_.acc_n);
    s.kinetic = kinetic_energy(spheres_);
    rs_.sweeps_acc = rs_.subs_acc = 0.0;
    rs_.acc_n = 0;
    res.series.push_back(s);
    if (nbins > 0 && k > derived_.transient_steps) {
      for (std::size_t i = 0; i < spheres_.size(); ++i) {
        const auto b = std::min(
            nbins - 1, static_cast<std::size_t>(std::max(0.0, spheres_.x[i].z() / lz * nbins)));
        rs_.vx_sum[b] += spheres_.v[i].x();
        ++prof.count[b];
      }
      const LineFit fit = bulk_velocity_fit(geo_, spheres_, scene_.output.bulk_margin);
      if (std::isfinite(fit.slope)) {
        prof.fit_intercept += fit.intercept;
        prof.fit_slope += fit.slope;
        ++rs_.fits;
      }
    }
    if (lub && k > derived_.transient_steps) {
      // spread the sample budget over the whole averaging window: the stride is set from the
      // pair count of the previous sample and the samples still to come
      const std::size_t budget = static_cast<std::size_t>(scene_.output.gap_samples);
      const long samples_left = std::max(1L, (derived_.steps - k) / every + 1);
      const std::size_t want =
          std::max<std::size_t>(1, (budget - std::min(budget, res.gap_samples.size())) /
                                       static_cast<std::size_t>(samples_left));
      const std::size_t stride = std::max<std::size_t>(1, rs_.gap_pairs_seen / want);
      rs_.gap_pairs_seen =
          collect_gap_samples(geo_, spheres_, nl_.pairs(), *lub, stride,
                              static_cast<std::size_t>(k / every), budget, res.gap_samples);
    }
  }
  res.warnings.add(st, scene_.integrator.sweep_tol);
  return sampled;
}

std::string Simulation::progress_status() const {
  const Sample* last = last_sample();
  return fmt::format("strain {:.3f}  eta_r(now) {:.3f}  min gap {:.2e}", derived_.gdot * time_,
                     last && last->gdot_eff > 0
                         ? 1.0 + last->sigma_particles / (scene_.solvent.eta0 * last->gdot_eff)
                         : std::nan(""),
                     last ? last->min_gap : std::nan(""));
}

RunResult Simulation::run(std::ostream* progress, RunObserver* observer) {
  const auto t0 = std::chrono::steady_clock::now();
  const bool interrupted = drive(progress, observer);
  // the results below are computed on a copy, so that the run state can still be continued
  RunResult out = rs_.res;
  out.interrupted = interrupted;
  out.steps_done = loop_steps();
  finish_result(out, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return out;
}

std::vector<Observable> Simulation::observables() const {
  std::vector<Observable> out;
  // the sample of this step if one was taken (its interval averages), else NaN for them
  const Sample* last = last_sample();
  Sample none;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  none.strain = derived().gdot * time_;
  none.sigma_particles = none.gdot_eff = none.min_gap = none.kinetic = nan;
  none.sweeps = none.substeps = nan;
  none.sigma.assign(ff_.components.size(), nan);
  const Sample* s = last && last->step == step_count_ ? last : &none;
  const double eta0 = scene_.solvent.eta0;
  const double vol = geo_.box.volume();
  auto scalar = [&](const std::string& name, double v, const std::string& unit) {
    out.push_back({name, {v}, {}, unit});
  };
  scalar("strain", s->strain, "1");
  scalar("sigma_xz_particles", s->sigma_particles, "F0/a^2");
  scalar("gdot_eff", s->gdot_eff, "F0/(eta0 a^2)");
  scalar("eta_r", s->gdot_eff != 0.0 ? 1.0 + s->sigma_particles / (eta0 * s->gdot_eff) : 0.0, "1");
  scalar("min_gap", s->min_gap, "a");
  scalar("sweeps_per_step", s->sweeps, "1");
  scalar("substeps_per_step", s->substeps, "1");
  scalar("kinetic_energy", s->kinetic, "F0 a");
  const auto& comps = ff_.components;
  Vec3 fw0 = Vec3::Zero(), fw1 = Vec3::Zero();
  for (std::size_t c = 0; c < comps.size() && c < s->sigma.size(); ++c) {
    scalar("sigma_xz_" + comps[c].name, s->sigma[c], "F0/a^2");
    const Mat3 st = comps[c].stress(vol);
    std::vector<double> flat;
    for (int r = 0; r < 3; ++r)
      for (int q = 0; q < 3; ++q) flat.push_back(st(r, q));
    out.push_back({"stress_" + comps[c].name, flat, {3, 3}, "F0/a^2"});
    fw0 += comps[c].wall_force[0];
    fw1 += comps[c].wall_force[1];
  }
  if (geo_.walls.enabled) {
    out.push_back({"wall_force_bottom", {fw0.x(), fw0.y(), fw0.z()}, {3}, "F0"});
    out.push_back({"wall_force_top", {fw1.x(), fw1.y(), fw1.z()}, {3}, "F0"});
  }
  return out;
}

std::string Simulation::describe() const {
  return describe_text(*this);
}

void Simulation::finish_result(RunResult& res, double wall_seconds) const {
  const std::size_t nc = ff_.effects.size();
  const double lz = geo_.box.length.z();
  VelocityProfile& prof = res.profile;
  const Vec3& p0 = rs_.p0;
  const Vec3& wall_impulse = rs_.wall_impulse;
  const double wall_impulse_abs = rs_.wall_impulse_abs;
  const std::vector<Mat3>& stress_acc = rs_.stress_acc;
  const long stress_n = rs_.stress_n, fits = rs_.fits;
  const std::size_t nbins = rs_.vx_sum.size();
  for (std::size_t b = 0; b < nbins; ++b) {
    prof.z.push_back((static_cast<double>(b) + 0.5) * lz / static_cast<double>(nbins));
    prof.vx_mean.push_back(prof.count[b] ? rs_.vx_sum[b] / static_cast<double>(prof.count[b])
                                         : std::nan(""));
  }
  if (fits > 0) {
    prof.fit_intercept /= static_cast<double>(fits);
    prof.fit_slope /= static_cast<double>(fits);
  }
  res.steps = derived_.steps;
  res.wall_seconds = wall_seconds;
  const Vec3 dp = total_momentum(spheres_) - p0 + wall_impulse;
  res.momentum_residual =
      dp.norm() / std::max(wall_impulse_abs + total_momentum(spheres_).norm() + p0.norm(), 1e-300);

  // averages after the transient: eta_r per block as a ratio of block means
  std::vector<double> sig, gd;
  for (const Sample& s : res.series) {
    if (s.step <= derived_.transient_steps) continue;
    sig.push_back(s.sigma_particles);
    gd.push_back(s.gdot_eff);
  }
  res.samples_averaged = static_cast<long>(sig.size());
  res.sigma_component.assign(nc, 0.0);
  for (const Sample& s : res.series) {
    if (s.step <= derived_.transient_steps) continue;
    for (std::size_t c = 0; c < nc; ++c)
      res.sigma_component[c] += s.sigma[c] / static_cast<double>(sig.size());
  }
  res.stress_component.resize(nc);
  for (std::size_t c = 0; c < nc; ++c)
    res.stress_component[c] =
        stress_n > 0 ? Mat3(stress_acc[c] / static_cast<double>(stress_n)) : Mat3::Zero();
  if (!sig.empty() && geo_.walls.enabled) {
    const BlockAverage bs = block_average(sig, static_cast<std::size_t>(scene_.output.blocks));
    const BlockAverage bg = block_average(gd, static_cast<std::size_t>(scene_.output.blocks));
    res.sigma_particles = bs.mean;
    res.sigma_particles_err = bs.stderr_mean;
    res.gdot_eff = bg.mean;
    res.gdot_eff_err = bg.stderr_mean;
    const std::size_t nb = bs.blocks;
    const std::size_t per = sig.size() / nb;
    std::vector<double> eta_blocks;
    for (std::size_t b = 0; b < nb; ++b) {
      double ss = 0.0, gg = 0.0;
      for (std::size_t q = b * per; q < (b + 1) * per; ++q) {
        ss += sig[q];
        gg += gd[q];
      }
      eta_blocks.push_back(1.0 + ss / (scene_.solvent.eta0 * gg));
    }
    const BlockAverage be = block_average(eta_blocks, nb);
    res.eta_r = 1.0 + res.sigma_particles / (scene_.solvent.eta0 * res.gdot_eff);
    res.eta_r_err = be.stderr_mean;
  }
}

}  // namespace sphlub
