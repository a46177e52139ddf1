#include "sim/simulation.hpp"

#include <fmt/format.h>
#include <chrono>
#include <cmath>
#include <ostream>

#include "core/constants.hpp"
#include "core/error.hpp"
#include "effects/lubrication.hpp"
#include "observables/statistics.hpp"
#include "sim/run_length.hpp"

namespace sphlub {

namespace {

double pair_list_cutoff(const Spheres& s, const ForceField& ff) {
  return 2.0 * s.max_radius() + ff.max_gap_cutoff();
}

}  // namespace

Simulation::Simulation(const Scene& scene) : Simulation(scene, build_spheres(scene)) {}

Simulation::Simulation(const Scene& scene, Spheres spheres)
    : scene_(scene),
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
  if (const auto* lub = dynamic_cast<const Lubrication*>(ff_.find("lubrication"))) {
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

RunResult Simulation::run(std::ostream* progress, RunObserver* observer) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  const long k_start = rs_.k;  // > 0 when continuing from a checkpoint
  const std::size_t nc = ff_.effects.size();
  const long every = scene_.output.every;
  const Lubrication* lub = dynamic_cast<const Lubrication*>(ff_.find("lubrication"));
  const double lz = geo_.box.length.z();
  // velocity profile bins of ~1 a over the channel, accumulated at the samples after the transient
  const std::size_t nbins =
      geo_.walls.enabled ? static_cast<std::size_t>(std::max(1.0, std::round(lz))) : 0;
  if (!rs_.started) {
    rs_.started = true;
    for (const auto& e : ff_.effects) rs_.res.components.emplace_back(e->type());
    rs_.p0 = total_momentum(spheres_);
    rs_.sig_acc.assign(nc, 0.0);
    rs_.stress_acc.assign(nc, Mat3::Zero());
    rs_.res.min_gap = min_surface_gap(geo_, spheres_, nl_.pairs());
    rs_.vx_sum.assign(nbins, 0.0);
    rs_.res.profile.count.assign(nbins, 0);
    rs_.res.profile.bulk_margin = scene_.output.bulk_margin;
    if (observer) observer->on_start(*this);
  }
  // the accumulators live in rs_ so that a checkpoint holds them and a restart continues them
  RunResult& res = rs_.res;
  Vec3& wall_impulse = rs_.wall_impulse;
  double& wall_impulse_abs = rs_.wall_impulse_abs;
  std::vector<double>& sig_acc = rs_.sig_acc;
  std::vector<Mat3>& stress_acc = rs_.stress_acc;
  double &sweeps_acc = rs_.sweeps_acc, &subs_acc = rs_.subs_acc;
  long &acc_n = rs_.acc_n, &stress_n = rs_.stress_n;
  std::size_t& gap_pairs_seen = rs_.gap_pairs_seen;  // lubricated pairs at the previous sample
  VelocityProfile& prof = res.profile;
  std::vector<double>& vx_sum = rs_.vx_sum;
  long& fits = rs_.fits;
  auto last_print = t0;
  bool interrupted = false;
  for (long k = rs_.k + 1; k <= derived_.steps; ++k) {
    const StepStats st = step();
    res.max_sweeps_used = std::max(res.max_sweeps_used, st.sweeps);
    res.max_substeps_used = std::max(res.max_substeps_used, st.substeps);
    for (std::size_t c = 0; c < nc; ++c) {
      const ForceComponent& fc = ff_.components[c];
      const Vec3 fw = fc.wall_force[0] + fc.wall_force[1];
      wall_impulse += derived_.dt * fw;
      wall_impulse_abs += derived_.dt * (fc.wall_force[0].norm() + fc.wall_force[1].norm());
      if (geo_.walls.enabled) sig_acc[c] += wall_shear_stress(geo_, fc);
    }
    sweeps_acc += static_cast<double>(st.sweeps);
    subs_acc += static_cast<double>(st.substeps);
    ++acc_n;
    if (k > derived_.transient_steps) {
      for (std::size_t c = 0; c < nc; ++c)
        stress_acc[c] += ff_.components[c].stress(geo_.box.volume());
      ++stress_n;
    }
    if (k % every == 0 || k == derived_.steps) {
      Sample s;
      s.step = k;
      s.time = time_;
      s.strain = derived_.gdot * time_;
      s.sigma.resize(nc);
      for (std::size_t c = 0; c < nc; ++c) {
        s.sigma[c] = sig_acc[c] / static_cast<double>(acc_n);
        s.sigma_particles += s.sigma[c];
        sig_acc[c] = 0.0;
      }
      s.gdot_eff =
          geo_.walls.enabled ? bulk_shear_rate(geo_, spheres_, scene_.output.bulk_margin) : 0.0;
      s.min_gap = min_surface_gap(geo_, spheres_, nl_.pairs());
      res.min_gap = std::min(res.min_gap, s.min_gap);
      if (lub && s.min_gap < lub->params().h_min) ++res.warnings.gap_below_floor;
      s.sweeps = sweeps_acc / static_cast<double>(acc_n);
      s.substeps = subs_acc / static_cast<double>(acc_n);
      s.kinetic = kinetic_energy(spheres_);
      sweeps_acc = subs_acc = 0.0;
      acc_n = 0;
      res.series.push_back(s);
      if (nbins > 0 && k > derived_.transient_steps) {
        for (std::size_t i = 0; i < spheres_.size(); ++i) {
          const auto b = std::min(
              nbins - 1, static_cast<std::size_t>(std::max(0.0, spheres_.x[i].z() / lz * nbins)));
          vx_sum[b] += spheres_.v[i].x();
          ++prof.count[b];
        }
        const LineFit fit = bulk_velocity_fit(geo_, spheres_, scene_.output.bulk_margin);
        if (std::isfinite(fit.slope)) {
          prof.fit_intercept += fit.intercept;
          prof.fit_slope += fit.slope;
          ++fits;
        }
      }
      if (observer) observer->on_sample(*this, s);
      if (lub && k > derived_.transient_steps) {
        // spread the sample budget over the whole averaging window: the stride is set from the
        // pair count of the previous sample and the samples still to come
        const std::size_t budget = static_cast<std::size_t>(scene_.output.gap_samples);
        const long samples_left = std::max(1L, (derived_.steps - k) / every + 1);
        const std::size_t want =
            std::max<std::size_t>(1, (budget - std::min(budget, res.gap_samples.size())) /
                                         static_cast<std::size_t>(samples_left));
        const std::size_t stride = std::max<std::size_t>(1, gap_pairs_seen / want);
        gap_pairs_seen =
            collect_gap_samples(geo_, spheres_, nl_.pairs(), *lub, stride,
                                static_cast<std::size_t>(k / every), budget, res.gap_samples);
      }
    }
    res.warnings.add(st, scene_.integrator.sweep_tol);
    const auto now = clock::now();
    // on a terminal one line updated in place twice a second, otherwise a plain line at the
    // interval (files, CI)
    const double interval = progress_tty_ ? 0.5 : scene_.output.progress_interval;
    if (progress && (std::chrono::duration<double>(now - last_print).count() > interval ||
                     k == derived_.steps)) {
      last_print = now;
      const double el = std::chrono::duration<double>(now - t0).count();
      const double rate = static_cast<double>(k - k_start) / el;
      const Sample* last = res.series.empty() ? nullptr : &res.series.back();
      const std::string line = fmt::format(
          "  step {:>8}/{} strain {:.3f}  {:.0f} steps/s ({:.3g} sphere-steps/s)  ETA {:.0f} s  "
          "eta_r(now) {:.3f}  min gap {:.2e}",
          k, derived_.steps, derived_.gdot * time_, rate, rate * static_cast<double>(derived_.n),
          static_cast<double>(derived_.steps - k) / rate,
          last && last->gdot_eff > 0
              ? 1.0 + last->sigma_particles / (scene_.solvent.eta0 * last->gdot_eff)
              : std::nan(""),
          last ? last->min_gap : std::nan(""));
      if (progress_tty_) {
        *progress << "\r" << line << "\x1b[K" << (k == derived_.steps ? "\n" : "");
      } else {
        *progress << line << "\n";
      }
      progress->flush();
    }
    rs_.k = k;
    if (observer) observer->on_step(*this, k);  // the run state is complete for step k here
    if (k < derived_.steps && ((stop_flag_ && *stop_flag_) || (stop_at_ > 0 && k >= stop_at_))) {
      interrupted = true;
      if (progress && progress_tty_) *progress << "\n";
      break;
    }
  }
  // the results below are computed on a copy, so that the run state can still be continued
  RunResult out = res;
  out.interrupted = interrupted;
  out.steps_done = rs_.k;
  if (observer) observer->on_end(*this);
  finish_result(out, t0);
  return out;
}

void Simulation::finish_result(RunResult& res, std::chrono::steady_clock::time_point t0) const {
  using clock = std::chrono::steady_clock;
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
  res.wall_seconds = std::chrono::duration<double>(clock::now() - t0).count();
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
