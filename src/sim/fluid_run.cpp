#include "sim/fluid_run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <variant>

#include "core/constants.hpp"
#include "core/error.hpp"
#include "effects/lubrication.hpp"
#include "io/h5md.hpp"
#include "observables/statistics.hpp"
#include "sim/fluid_solver.hpp"

namespace sphlub {

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

void FluidRun::place_boundary() {
  const Vec3 shift(0.0, 0.0, z_offset_);
  std::vector<Eigen::Matrix3d> rot(sp_.size());
  for (std::size_t k = 0; k < sp_.size(); ++k) {
    const std::array<double, 4>& q = sp_.orientation[k];
    rot[k] = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
    FluidBody& b = s_.bodies[k];
    b.x = box_.wrap(sp_.x[k] + shift);
    b.v = sp_.v[k];
    b.w = sp_.omega[k];
    b.a = sp_.radius[k];
  }
  for (std::size_t q = 0; q < boundary_.size(); ++q) {
    const std::size_t i = boundary_[q];
    const int k = s_.sphere[i];
    const Vec3 r = rot[k] * offset_[q];
    s_.x[i] = box_.wrap(s_.bodies[k].x + r);
    s_.v[i] = s_.bodies[k].surface_velocity(r);
  }
}

void FluidRun::place_spheres() {
  if (sp_.size() == 0) return;
  place_boundary();
  solver_->visit([&](auto& sph) { sph.accelerations(s_, acc_); });
}

// The suspension step of physics.md 2.6: fluid half kick and drift; spheres: kick by the SPH
// force and torque of the last force pass, implicit lubrication sweeps, repulsion, positions
// (the splitting integrator with the SphCoupling effect); boundary particles placed; forces;
// fluid half kick.
void FluidRun::advance_by(double dt) {
  using clock = std::chrono::steady_clock;
  auto lap = [](clock::time_point& t0, double& acc) {
    const clock::time_point t1 = clock::now();
    acc += std::chrono::duration<double>(t1 - t0).count();
    t0 = t1;
  };
  // the fluid's own pass timers, added as they advance over fn()
  auto fluid_parts = [&](auto& sph, auto&& fn) {
    const FluidPassTimes a = sph.pass_times();
    const std::size_t builds = sph.neighbor_builds();
    fn();
    const FluidPassTimes& b = sph.pass_times();
    timings_.fluid_list_builds += sph.neighbor_builds() - builds;
    timings_.fluid_neighbors += b.neighbors - a.neighbors;
    timings_.fluid_density += b.density - a.density;
    timings_.fluid_forces += b.forces - a.forces;
  };
  clock::time_point t = clock::now();
  if (sp_.size() == 0) {
    solver_->visit([&](auto& sph) { fluid_parts(sph, [&] { sph.step(s_, acc_, dt); }); });
    lap(t, timings_.fluid);
    return;
  }
  solver_->visit([&](auto& sph) { sph.kick_drift(s_, acc_, dt); });
  lap(t, timings_.fluid);
  if (prescribed_) {
    for (std::size_t k = 0; k < sp_.size() && prescribed_move_; ++k) {
      sp_.x[k] = geo_.box.wrap(sp_.x[k] + dt * sp_.v[k], sp_.image[k]);
      rotate_orientation(sp_.orientation[k], sp_.omega[k], dt);
    }
  } else {
    coupling_->set(s_.body_force, s_.body_torque);
    integ_->refresh_conservative();
    const Integrator::Timings a = integ_->timings();
    last_stats_ = integ_->step(geo_, sp_, ff_, *snl_, dt);
    const Integrator::Timings& b = integ_->timings();
    timings_.sphere_sweeps += b.sweeps - a.sweeps;
    timings_.sphere_substeps += b.substeps - a.substeps;
    timings_.sphere_neighbors += b.neighbors - a.neighbors;
  }
  lap(t, timings_.spheres);
  place_boundary();
  lap(t, timings_.coupling);
  solver_->visit([&](auto& sph) {
    fluid_parts(sph, [&] { sph.accelerations(s_, acc_); });
    sph.kick(s_, acc_, dt);
  });
  lap(t, timings_.fluid);
}

void FluidRun::step() {
  advance_by(d_.dt);
  time_ += d_.dt;
  ++step_count_;
}

void FluidRun::advance_to(double t) {
  if (t <= time_) return;
  const long n = std::max(1L, static_cast<long>(std::ceil((t - time_) / d_.dt - 1e-9)));
  const double dt = (t - time_) / n;
  for (long q = 0; q < n; ++q) advance_by(dt);
  time_ = t;
  step_count_ += n;
}

void FluidRun::start() {
  if (!solver_) throw std::logic_error("a FluidRun built for describe has no particles to run");
  rs_.res.series.push_back(sample());
}

bool FluidRun::advance(long k) {
  FluidRunResult& res = rs_.res;
  const long every = scene_.output.every, np = scene_.output.profiles;
  const Lubrication* lub = lub_;
  step();
  if (snl_) res.warnings.add(last_stats_, scene_.integrator.sweep_tol);
  const bool sampled = k % every == 0 || k == d_.steps;
  if (sampled) {
    res.series.push_back(sample());
    if (lub && snl_ && res.series.back().min_gap < lub->params().h_min)
      ++res.warnings.gap_below_floor;
    if (lub && snl_ && k > d_.transient_steps) {
      // spread the sample budget over the samples still to come (as Simulation::advance)
      const std::size_t budget = static_cast<std::size_t>(scene_.output.gap_samples);
      const long left = std::max(1L, (d_.steps - k) / every + 1);
      const std::size_t want = std::max<std::size_t>(
          1, (budget - std::min(budget, res.gap_samples.size())) / static_cast<std::size_t>(left));
      rs_.gap_pairs_seen = collect_gap_samples(
          geo_, sp_, snl_->pairs(), *lub, std::max<std::size_t>(1, rs_.gap_pairs_seen / want),
          static_cast<std::size_t>(k / every), budget, res.gap_samples);
    }
  }
  while (rs_.next_profile <= np && k >= (d_.steps * rs_.next_profile + np - 1) / np) {
    res.profiles.push_back(profile());
    ++rs_.next_profile;
  }
  return sampled;
}

std::string FluidRun::progress_status() const {
  const FluidSample* q = rs_.res.series.empty() ? nullptr : &rs_.res.series.back();
  if (sp_.size() > 0 && d_.gdot > 0.0)
    return fmt::format("strain {:.3f}  eta_r(now) {:.3f}  min gap {:.2e}", d_.gdot * time_,
                       q ? q->eta_r : kNaN, q ? q->min_gap : kNaN);
  return fmt::format("t = {:.4g}", time_);
}

FluidRunResult FluidRun::run(std::ostream* progress, RunObserver* observer) {
  const auto t0 = std::chrono::steady_clock::now();
  const bool interrupted = drive(progress, observer);
  // the results below are computed on a copy, so that the run state can still be continued
  FluidRunResult res = rs_.res;
  res.interrupted = interrupted;
  res.steps_done = loop_steps();
  if (interrupted && (res.series.empty() || res.series.back().step != step_count_))
    res.series.push_back(sample());
  if (res.profiles.empty() || res.profiles.back().time != time_) res.profiles.push_back(profile());
  res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  finish_result(res);
  return res;
}

void FluidRun::finish_result(FluidRunResult& res) const {
  const FluidProfile& last = res.profiles.back();
  res.profile_error = last.max_error() / d_.u_ref;
  for (const FluidSample& q : res.series) {
    if (q.density_dev >= res.density_dev_max) {
      res.density_dev_max = q.density_dev;
      res.density_dev_sphere_dist = q.density_dev_sphere_dist;
      res.density_dev_wall_dist = q.density_dev_wall_dist;
    }
    res.density_dev_p99_mean += q.density_dev_p99 / static_cast<double>(res.series.size());
  }
  const FluidSample& fin = res.series.back();
  res.wall_stress_ratio = 0.5 * (fin.sigma[0] + fin.sigma[1]) / fin.sigma_analytic;
  res.decay_rate_ratio = kNaN;
  if (d_.flow == FluidFlow::kTaylorGreen) {
    std::vector<double> ts, le;
    for (const FluidSample& q : res.series)
      if (q.time >= 0.1 * d_.run_time) {
        ts.push_back(q.time);
        le.push_back(std::log(q.kinetic));
      }
    if (ts.size() >= 2)
      res.decay_rate_ratio = -fit_line(ts, le).slope / taylor_green().energy_rate();
  }
  if (sp_.size() > 0 && scene_.walls.enabled) {
    // one pass over the samples after the transient: eta_r and gdot_eff series, and the means of
    // the stress by component and of the bulk phi
    for (const auto& e : ff_.effects) res.components.emplace_back(e->type());
    res.sigma_component.assign(res.components.size() + 1, 0.0);
    res.virial_xz_component.assign(res.components.size(), 0.0);
    res.components.insert(res.components.begin(), "sph_fluid");
    std::vector<double> eta, gd;
    res.min_gap = std::numeric_limits<double>::infinity();
    double pb = 0.0;
    for (const FluidSample& q : res.series) {
      res.min_gap = std::min(res.min_gap, q.min_gap);
      if (d_.gdot * q.time < scene_.run.transient_strain || q.step == 0) continue;
      eta.push_back(q.eta_r);
      gd.push_back(q.gdot_eff);
      pb += q.phi_bulk;
      res.sigma_component[0] += 0.5 * (q.sigma[0] + q.sigma[1]);
      for (std::size_t c = 0; c < q.sigma_by_effect.size(); ++c) {
        res.sigma_component[c + 1] += q.sigma_by_effect[c];
        res.virial_xz_component[c] += q.virial_xz_by_effect[c];
      }
    }
    const double n_avg = static_cast<double>(std::max<std::size_t>(1, eta.size()));
    for (double& v : res.sigma_component) v /= n_avg;
    for (double& v : res.virial_xz_component) v /= n_avg;
    res.samples_averaged = static_cast<long>(eta.size());
    if (eta.size() >= 2) {
      const BlockAverage b =
          block_average(eta, std::min<std::size_t>(eta.size(), scene_.output.blocks));
      res.eta_r = b.mean;
      res.eta_r_err = b.stderr_mean;
      res.gdot_eff = block_average(gd, 2).mean;
      res.phi_bulk = pb / n_avg;
    } else {
      res.eta_r = res.eta_r_err = res.gdot_eff = kNaN;
    }
  }
  res.bulk_shear_rate = kNaN;
  if (scene_.walls.enabled) {
    const double lz = scene_.box.length.z(), m = scene_.output.bulk_margin;
    std::vector<double> z, v;
    for (std::size_t l = 0; l < last.coord.size(); ++l)
      if (last.count[l] && last.coord[l] > m * lz && last.coord[l] < (1.0 - m) * lz) {
        z.push_back(last.coord[l]);
        v.push_back(last.value[l]);
      }
    if (z.size() >= 2) res.bulk_shear_rate = fit_line(z, v).slope;
  }
}

// ---- what the trajectory records ----

Box FluidRun::trajectory_box() const {
  // the scene's box, periodic as the solver treats it (x, y always; z unless there are walls)
  Box box;
  box.length = scene_.box.length;
  box.periodic = {true, true, !scene_.walls.enabled};
  return box;
}

std::vector<std::int64_t> FluidRun::fluid_species() const {
  std::vector<std::int64_t> species(s_.x.size(), H5mdTrajectory::kFluid);
  for (std::size_t i = 0; i < species.size(); ++i) {
    if (s_.is_wall(i))
      species[i] = s_.wall[i] == 0 ? H5mdTrajectory::kBottomWall : H5mdTrajectory::kTopWall;
    else if (s_.is_sphere(i))
      species[i] = H5mdTrajectory::kSphereBoundary;
  }
  return species;
}

void FluidRun::fluid_frame(FluidFrame& out) const {
  const std::size_t n = s_.x.size();
  out.x.resize(n);
  out.density.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    out.x[i] = position(i);
    out.density[i] = d_.mass * s_.d[i];  // the mass density is the particle mass times d
  }
  out.v = s_.v;
  out.pressure = s_.p;
}

std::vector<Observable> FluidRun::observables() const {
  std::vector<Observable> out;
  // the sample of this step if the run took one, else one of the current state (the SPH samples
  // are instantaneous, so the same at any step)
  const bool have = !rs_.res.series.empty() && rs_.res.series.back().step == step_count_;
  const FluidSample fresh = have ? FluidSample{} : sample();
  const FluidSample& q = have ? rs_.res.series.back() : fresh;
  out.push_back({"kinetic_energy", {q.kinetic}, {}, "F0 a"});
  out.push_back({"density_deviation", {q.density_dev}, {}, "1"});
  if (scene_.walls.enabled) {
    out.push_back({"sigma_xz_wall_bottom", {q.sigma[0]}, {}, "F0/a^2"});
    out.push_back({"sigma_xz_wall_top", {q.sigma[1]}, {}, "F0/a^2"});
  }
  if (sp_.size() > 0 && scene_.walls.enabled) {
    out.push_back({"strain", {d_.gdot * q.time}, {}, "1"});
    out.push_back({"eta_r", {q.eta_r}, {}, "1"});
    out.push_back({"gdot_eff", {q.gdot_eff}, {}, "F0/(eta0 a^2)"});
    out.push_back({"min_gap", {q.min_gap}, {}, "a"});
    out.push_back({"phi_bulk", {q.phi_bulk}, {}, "1"});
    for (std::size_t c = 0; c < ff_.effects.size() && c < q.sigma_by_effect.size(); ++c)
      out.push_back({"sigma_xz_" + std::string(ff_.effects[c]->type()),
                     {q.sigma_by_effect[c]},
                     {},
                     "F0/a^2"});
  }
  return out;
}

}  // namespace sphlub
