#include "sim/fluid_run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <ostream>
#include <sstream>
#include <variant>

#include "boundary/sphere_lattice.hpp"
#include "core/constants.hpp"
#include "core/error.hpp"
#include "effects/lubrication.hpp"
#include "io/json.hpp"
#include "io/sphere_files.hpp"
#include "io/svg_plot.hpp"
#include "kernels/kernels.hpp"
#include "observables/statistics.hpp"
#include "sim/report.hpp"
#include "sim/run_length.hpp"

namespace sphlub {

struct FluidRun::Solver {
  std::variant<SphFluid<QuinticSpline>, SphFluid<WendlandC2>> f;
  template <class... A>
  explicit Solver(A&&... a) : f(std::forward<A>(a)...) {}
  template <class Fn>
  auto visit(Fn&& fn) {
    return std::visit(std::forward<Fn>(fn), f);
  }
};

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

double FluidProfile::max_error() const {
  double e = 0.0;
  bool any = false;
  for (std::size_t l = 0; l < value.size(); ++l) {
    if (count[l] == 0 || std::isnan(analytic[l])) continue;
    e = std::max(e, std::abs(value[l] - analytic[l]));
    any = true;
  }
  return any ? e : kNaN;
}

FluidRun::~FluidRun() = default;

FluidRun::FluidRun(const Scene& scene) : scene_(scene) {
  const std::string& file = scene_.name;
  const FluidSceneParams& f = scene_.fluid;
  if (!f.enabled) throw InputError(file, "fluid.enabled", "not a fluid scene");
  const Geometry geo = scene_.geometry();
  const bool walls = geo.walls.enabled;
  FluidDerived& d = d_;
  d.dx = f.dx;
  d.support = f.rc_over_dx * f.dx;
  d.h = d.support / (f.kernel == "quintic" ? QuinticSpline::kSupportInH : WendlandC2::kSupportInH);
  d.eta = scene_.solvent.eta0;
  d.wall_speed = walls ? geo.walls.speed : 0.0;
  d.gdot = walls ? geo.nominal_shear_rate() : 0.0;
  // Re_p = rho gdot a^2 / eta0 with a = 1 (the length unit)
  d.rho = f.reynolds > 0.0 ? f.reynolds * d.eta / d.gdot : f.density;
  d.nu = d.eta / d.rho;
  d.wall_layers = walls ? static_cast<long>(std::ceil(d.support / f.dx - 1e-9)) : 0;
  const Vec3 L = scene_.box.length;
  const double skin = f.skin_over_dx * f.dx;
  for (int k = 0; k < 2 + (walls ? 0 : 1); ++k) {
    if (L[k] < 2.0 * (d.support + skin) * (1.0 - 1e-12)) {
      throw InputError(file, "box.length",
                       fmt::format("periodic length L_{} = {:.6g} a is below 2 (r_c + skin) = "
                                   "{:.6g} a (r_c = fluid.rc_over_dx * fluid.dx): enlarge it",
                                   "xyz"[k], L[k], 2.0 * (d.support + skin)));
    }
  }
  const bool body_x_only = f.body_force.y() == 0.0 && f.body_force.z() == 0.0;
  if (walls && body_x_only) {
    d.flow = FluidFlow::kChannel;
    d.flow_name = d.wall_speed != 0.0 && f.body_force.x() != 0.0
                      ? "Couette + Poiseuille start-up from rest (series solution)"
                  : d.wall_speed != 0.0 ? "plane Couette start-up from rest (series solution)"
                                        : "plane Poiseuille start-up from rest (series solution)";
  } else if (!walls && f.initial == "taylor_green" && f.body_force.isZero()) {
    d.flow = FluidFlow::kTaylorGreen;
    d.flow_name = "decaying Taylor-Green vortex (Taylor & Green 1937)";
  } else {
    d.flow = FluidFlow::kNone;
    d.flow_name = "no analytic reference for this set-up";
  }
  const bool with_spheres = scene_.spheres.source != "none";
  if (with_spheres) {
    sp_ = build_spheres(scene_);
    // neutrally buoyant rigid bodies (physics.md 2.5): M = rho (4/3) pi a^3, I = (2/5) M a^2
    for (std::size_t k = 0; k < sp_.size(); ++k) {
      const double a = sp_.radius[k];
      sp_.mass[k] = d.rho * 4.0 / 3.0 * kPi * a * a * a;
      sp_.inertia[k] = 0.4 * sp_.mass[k] * a * a;
    }
    d.n_spheres = static_cast<long>(sp_.size());
    d.flow = FluidFlow::kNone;
    d.flow_name = "suspension (spheres in the SPH fluid): no analytic reference";
  }
  // reference speed for the sound speed and the background pressure
  d.u_ref = std::abs(d.wall_speed);
  if (f.initial == "taylor_green" || f.initial == "uniform")
    d.u_ref = std::max(d.u_ref, f.initial_speed);
  if (walls) d.u_ref = std::max(d.u_ref, std::abs(f.body_force.x()) * L.z() * L.z() / (8.0 * d.nu));
  if (!walls && !f.body_force.isZero() && scene_.run.time > 0.0)
    d.u_ref = std::max(d.u_ref, f.body_force.norm() * scene_.run.time);
  if (with_spheres && !f.body_force.isZero())  // a body force past spheres: the speed of an
    d.u_ref = std::max(d.u_ref, f.body_force.norm() * d.rho * L.prod() /      // isolated sphere's
                                    (6.0 * kPi * d.eta * sp_.max_radius()));  // Stokes flow
  if (f.sound_speed > 0.0) {
    d.c = f.sound_speed;
  } else {
    if (d.u_ref == 0.0)
      throw InputError(file, "fluid.sound_speed",
                       "no reference speed to set the sound speed from fluid.mach (walls at rest, "
                       "no body force, fluid at rest): give fluid.sound_speed > 0");
    d.c = d.u_ref / f.mach;
  }
  if (with_spheres && f.sound_speed == 0.0) {
    const double a = sp_.max_radius();
    // weakly compressible at low Reynolds number (Morris, Fox & Zhu 1997, eq. 8): density
    // fluctuations delta = mach^2 need c^2 >= max(U^2, nu U / a, |g| a) / delta, with the sphere
    // radius as the length of the flow's gradients
    const double delta = f.mach * f.mach;
    d.c = std::max({d.u_ref / f.mach, std::sqrt(d.nu * d.u_ref / (a * delta)),
                    std::sqrt(f.body_force.norm() * a / delta)});
  }
  if (d.u_ref == 0.0) d.u_ref = d.c * 0.1;  // only scales the background pressure then
  d.mach = d.u_ref / d.c;
  d.reynolds = d.u_ref * (walls ? L.z() : L.x()) / d.nu;

  // particles: the fluid lattice, then the wall layers (solver z = scene z + offset)
  z_offset_ = d.wall_layers * f.dx;
  const long nx = std::lround(L.x() / f.dx), ny = std::lround(L.y() / f.dx),
             nz = std::lround(L.z() / f.dx);
  Box box;
  box.length = Vec3(L.x(), L.y(), L.z() + 2.0 * z_offset_);
  box.periodic = {true, true, !walls};
  const TaylorGreen tg{L.x(), f.initial_speed, d.nu};
  for (long i = 0; i < nx; ++i)
    for (long j = 0; j < ny; ++j)
      for (long l = -d.wall_layers; l < nz + d.wall_layers; ++l) {
        const Vec3 x((i + 0.5) * f.dx, (j + 0.5) * f.dx, (l + 0.5) * f.dx);
        const int side = l < 0 ? 0 : (l >= nz ? 1 : -1);
        Vec3 v = Vec3::Zero();
        if (side >= 0) v.x() = side == 0 ? -d.wall_speed : d.wall_speed;
        if (f.initial == "affine" && side < 0) v.x() = d.gdot * (x.z() - 0.5 * L.z());
        if (f.initial == "uniform" && side < 0) v.x() = f.initial_speed;
        if (f.initial == "taylor_green") {
          const double k = tg.k();
          v = f.initial_speed * Vec3(std::sin(k * x.x()) * std::cos(k * x.y()),
                                     -std::cos(k * x.x()) * std::sin(k * x.y()), 0.0);
        }
        s_.x.push_back(Vec3(x.x(), x.y(), x.z() + z_offset_));
        s_.v.push_back(v);
        if (walls) s_.wall.push_back(side);
      }

  FluidParams fp;
  d.mass = d.rho * f.dx * f.dx * f.dx;
  fp.mass = d.mass;
  fp.eta = d.eta;
  fp.zeta = f.bulk_viscosity;
  fp.body_force = f.body_force;
  fp.skin_over_dx = f.skin_over_dx;
  fp.walls = walls;
  fp.wall_z[0] = z_offset_;
  fp.wall_z[1] = z_offset_ + L.z();
  fp.wall_speed = d.wall_speed;
  fp.beta_max = f.wall_beta_max;
  fp.viscous = f.viscous == "morris" ? ViscousForm::kMorris : ViscousForm::kEspanolRevenga;
  d.p_background = f.background_pressure * d.rho * d.u_ref * d.u_ref;
  fp.eos.p_background = d.p_background;
  if (f.eos == "tait") {
    fp.eos.kind = EquationOfState::Kind::kTait;
    fp.eos.gamma = f.tait_gamma;
    fp.eos.p0 = d.rho * d.c * d.c / f.tait_gamma;  // sound speed c at rho_ref
  } else {
    fp.eos.c = d.c;
  }
  // the lattice's own number density (an interior fluid particle) is the reference, so the
  // fluid starts at p = p_b: one particle's kernel sum over the lattice (no pair list, which at
  // production sizes would cost more memory than the run)
  {
    const Vec3& xp = s_.x[static_cast<std::size_t>(d.wall_layers + nz / 2)];  // column 0
    auto density_at = [&](const auto& k) {
      double nd = 0.0;
      for (const Vec3& xj : s_.x) {
        const double r = box.min_image(xp - xj).norm();
        if (r < k.support()) nd += k.w(r);
      }
      return nd;
    };
    d.rho_ref = fp.mass * (f.kernel == "quintic" ? density_at(QuinticSpline(d.h))
                                                 : density_at(WendlandC2(d.h)));
  }
  fp.eos.rho_ref = d.rho_ref;
  fp.sphere_beta_max = f.sphere_beta_max;
  fp.sphere_dfs_floor = f.sphere_floor_over_dx * f.dx;
  fp.rigid_pairs = f.sphere_sph_pairs;
  fp.sphere_rigid_extrapolation = f.sphere_extrapolation == "rigid";
  if (with_spheres) carve(box);  // after the reference density: on the full lattice
  for (std::size_t i = 0; i < s_.x.size(); ++i)
    (s_.is_sphere(i) ? d.n_boundary : s_.is_wall(i) ? d.n_wall : d.n_fluid) += 1;
  if (f.kernel == "quintic")
    solver_ =
        std::make_unique<Solver>(std::in_place_index<0>, fp,
                                 QuinticSpline(d.support / QuinticSpline::kSupportInH), box, f.dx);
  else
    solver_ = std::make_unique<Solver>(std::in_place_index<1>, fp,
                                       WendlandC2(d.support / WendlandC2::kSupportInH), box, f.dx);
  box_ = box;
  if (with_spheres) {
    geo_ = geo;
    coupling_ = std::make_shared<SphCoupling>();
    ff_.effects = scene_.effects;
    ff_.effects.push_back(coupling_);
    integ_ = std::make_unique<Integrator>(scene_.integrator);
    snl_ = std::make_unique<VerletList>(
        std::max(2.0 * sp_.max_radius() + ff_.max_gap_cutoff(), 1e-9), scene_.neighbor.skin);
    snl_->update(geo_.box, sp_.x, true);
    Integrator::evaluate_all(geo_, sp_, ff_, snl_->pairs());
    prescribed_ = scene_.spheres.motion == "prescribed";
    place_boundary();
  }
  solver_->visit([&](auto& sph) { sph.accelerations(s_, acc_); });

  // time step (physics.md 2.6; Morris, Fox & Zhu 1997)
  const DtCriteria crit =
      solver_->visit([&](auto& sph) { return sph.dt_criteria(d.c, d.rho, acc_); });
  d.dt_sound = crit.sound;
  d.dt_viscous = crit.viscous;
  d.dt_force = crit.force;
  const double dt_max = scene_.integrator.dt > 0.0 ? scene_.integrator.dt : crit.min();
  const RunParams& r = scene_.run;
  if (r.steps > 0) {
    d.steps = r.steps;
    d.dt = dt_max;
    d.run_time = d.steps * d.dt;
  } else {
    d.run_time = r.time > 0.0 ? r.time : r.strain / d.gdot;
    d.steps = std::max(1L, checked_step_count(d.run_time / dt_max, scene_.name,
                                              r.time > 0.0 ? "run.time" : "run.strain",
                                              r.time > 0.0 ? "run.time / dt" : "run.strain / dt"));
    d.dt = d.run_time / d.steps;  // whole steps ending exactly at the run time
  }
  if (with_spheres && d.gdot > 0.0 && scene_.run.transient_strain >= d.gdot * d.run_time) {
    throw InputError(scene_.name, "run.transient_strain",
                     fmt::format("the transient (strain {:g}) is not shorter than the run (strain "
                                 "{:g}): no sample would be averaged; lower run.transient_strain "
                                 "or lengthen the run",
                                 scene_.run.transient_strain, d.gdot * d.run_time));
  }
}

Vec3 FluidRun::position(std::size_t i) const {
  return Vec3(s_.x[i].x(), s_.x[i].y(), s_.x[i].z() - z_offset_);
}

void FluidRun::carve(const Box& box) {
  const FluidSceneParams& f = scene_.fluid;
  Spheres shifted = sp_;
  for (Vec3& x : shifted.x) x.z() += z_offset_;
  const double shell = f.sphere_shell > 0.0 ? f.sphere_shell : d_.support;
  const SphereCarving c = carve_spheres(box, s_.x, shifted, shell, f.sphere_fluid_gap);
  FluidState t;
  for (std::size_t p = 0; p < s_.x.size(); ++p) {
    const int o = c.owner[p];
    if (o == SphereCarving::kRemoved) continue;
    if (o >= 0) {
      boundary_.push_back(t.x.size());
      // the body frame: the lab offset rotated back by the sphere's orientation at start
      const std::array<double, 4>& q = sp_.orientation[o];
      const Eigen::Quaterniond qe(q[0], q[1], q[2], q[3]);
      offset_.push_back(qe.conjugate() * c.offset[p]);
    } else {
      offset_.push_back(Vec3::Zero());
    }
    t.x.push_back(s_.x[p]);
    t.v.push_back(s_.v[p]);
    if (!s_.wall.empty()) t.wall.push_back(o >= 0 ? -1 : s_.wall[p]);
    t.sphere.push_back(o >= 0 ? o : -1);
  }
  // offsets only for the boundary particles, in boundary_ order
  std::vector<Vec3> off;
  for (std::size_t i : boundary_) off.push_back(offset_[i]);
  offset_ = std::move(off);
  t.bodies.resize(sp_.size());
  s_ = std::move(t);
}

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
void FluidRun::advance(double dt) {
  using clock = std::chrono::steady_clock;
  auto lap = [](clock::time_point& t0, double& acc) {
    const clock::time_point t1 = clock::now();
    acc += std::chrono::duration<double>(t1 - t0).count();
    t0 = t1;
  };
  // the fluid's own pass timers, added as they advance over fn()
  auto fluid_parts = [&](auto& sph, auto&& fn) {
    const FluidPassTimes a = sph.pass_times();
    fn();
    const FluidPassTimes& b = sph.pass_times();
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
  advance(d_.dt);
  time_ += d_.dt;
  ++step_count_;
}

void FluidRun::advance_to(double t) {
  if (t <= time_) return;
  const long n = std::max(1L, static_cast<long>(std::ceil((t - time_) / d_.dt - 1e-9)));
  const double dt = (t - time_) / n;
  for (long q = 0; q < n; ++q) advance(dt);
  time_ = t;
  step_count_ += n;
}

ChannelFlow FluidRun::channel() const {
  return ChannelFlow{scene_.box.length.z(), d_.wall_speed, scene_.fluid.body_force.x(), d_.nu};
}

TaylorGreen FluidRun::taylor_green() const {
  return TaylorGreen{scene_.box.length.x(), scene_.fluid.initial_speed, d_.nu};
}

FluidProfile FluidRun::profile() const {
  FluidProfile p;
  p.time = time_;
  const double dx = d_.dx;
  const bool tg = d_.flow == FluidFlow::kTaylorGreen;
  const int axis = tg ? 1 : 2;
  p.coordinate = tg ? "y" : "z";
  p.quantity = tg ? "sum v_x sin kx / sum sin^2 kx (Taylor-Green mode amplitude)" : "<v_x>";
  const long nl = std::lround(scene_.box.length[axis] / dx);
  std::vector<double> sum(nl, 0.0), norm(nl, 0.0);
  p.count.assign(nl, 0);
  const TaylorGreen tgf = taylor_green();
  for (std::size_t i = 0; i < s_.x.size(); ++i) {
    if (s_.is_rigid(i)) continue;
    const Vec3 x = position(i);
    const long l = std::clamp(static_cast<long>(std::floor(x[axis] / dx)), 0L, nl - 1);
    // Taylor-Green: least-squares amplitude of v_x = A sin kx in the layer (unbiased however the
    // particles have moved)
    const double sk = tg ? std::sin(tgf.k() * x.x()) : 1.0;
    sum[l] += s_.v[i].x() * sk;
    norm[l] += sk * sk;
    ++p.count[l];
  }
  const ChannelFlow ch = channel();
  for (long l = 0; l < nl; ++l) {
    const double c = (l + 0.5) * dx;
    p.coord.push_back(c);
    p.value.push_back(p.count[l] && norm[l] > 0.0 ? sum[l] / norm[l] : kNaN);
    p.analytic.push_back(d_.flow == FluidFlow::kChannel ? ch.velocity(c, time_)
                         : tg ? tgf.amplitude(time_) * std::cos(tgf.k() * c)
                              : kNaN);
  }
  return p;
}

FluidSample FluidRun::sample() const {
  FluidSample q;
  q.step = step_count_;
  q.time = time_;
  const double m = solver_->visit([](auto& sph) { return sph.params().mass; });
  std::vector<double> dev;
  dev.reserve(s_.x.size());
  std::size_t i_max = 0;
  for (std::size_t i = 0; i < s_.x.size(); ++i) {
    if (s_.is_rigid(i)) continue;
    q.kinetic += 0.5 * m * s_.v[i].squaredNorm();
    const double di = std::abs(m * s_.d[i] / d_.rho_ref - 1.0);
    dev.push_back(di);
    if (di > q.density_dev || dev.size() == 1) {
      q.density_dev = di;
      i_max = i;
    }
    q.max_speed = std::max(q.max_speed, s_.v[i].norm());
  }
  if (!dev.empty()) {
    const std::size_t k = static_cast<std::size_t>(0.99 * static_cast<double>(dev.size() - 1));
    std::nth_element(dev.begin(), dev.begin() + static_cast<std::ptrdiff_t>(k), dev.end());
    q.density_dev_p99 = dev[k];
    const Vec3 xm = s_.x[i_max];
    q.density_dev_sphere_dist = std::numeric_limits<double>::infinity();
    for (std::size_t b = 0; b < sp_.size(); ++b)
      q.density_dev_sphere_dist = std::min(
          q.density_dev_sphere_dist, geo_.box.min_image(xm - sp_.x[b]).norm() - sp_.radius[b]);
    q.density_dev_wall_dist = scene_.walls.enabled
                                  ? std::min(xm.z(), scene_.box.length.z() - xm.z())
                                  : std::numeric_limits<double>::infinity();
  }
  q.kinetic_analytic = kNaN;
  q.sigma_analytic = kNaN;
  if (d_.flow == FluidFlow::kTaylorGreen) {
    const TaylorGreen tg = taylor_green();
    const double e0 = 0.25 * d_.rho * tg.U * tg.U * scene_.box.length.prod();  // <|u|^2>/2 = U^2/4
    q.kinetic_analytic = e0 * std::exp(-tg.energy_rate() * time_);
  }
  if (scene_.walls.enabled) {
    const double area = scene_.box.length.x() * scene_.box.length.y();
    // eta du/dz as the fluid's pull on each wall: bottom F_x / A, top -F_x / A
    q.sigma[0] = s_.wall_force[0].x() / area;
    q.sigma[1] = -s_.wall_force[1].x() / area;
    if (d_.flow == FluidFlow::kChannel && time_ > 0.0) {
      const ChannelFlow ch = channel();
      q.sigma_analytic = 0.5 * d_.eta * (ch.wall_gradient(0, time_) + ch.wall_gradient(1, time_));
    }
    if (sp_.size() > 0) {
      for (const ForceComponent& c : ff_.components) {
        q.sigma_effects[0] += c.wall_force[0].x() / area;
        q.sigma_effects[1] -= c.wall_force[1].x() / area;
        q.sigma_by_effect.push_back(0.5 * (c.wall_force[0].x() - c.wall_force[1].x()) / area);
        q.virial_xz_by_effect.push_back(c.stress(area * scene_.box.length.z())(0, 2));
      }
      // the fluid's bulk shear rate (physics.md 2.7): v_x(z) of the fluid particles farther than
      // bulk_margin L_z from both walls
      const double lz = scene_.box.length.z(), mg = scene_.output.bulk_margin;
      double sz = 0.0, sv = 0.0, szz = 0.0, szv = 0.0, n = 0.0;
      for (std::size_t i = 0; i < s_.x.size(); ++i) {
        if (s_.is_rigid(i)) continue;
        const double z = s_.x[i].z() - z_offset_;
        if (z < mg * lz || z > (1.0 - mg) * lz) continue;
        sz += z;
        sv += s_.v[i].x();
        szz += z * z;
        szv += z * s_.v[i].x();
        n += 1.0;
      }
      q.gdot_eff = n > 1.0 ? (szv - sz * sv / n) / (szz - sz * sz / n) : kNaN;
      // sphere volume inside the slab [z0, z1]: pi (a^2 u - u^3/3) between the clipped ends
      const double z0 = mg * lz, z1 = (1.0 - mg) * lz;
      double vol = 0.0;
      for (std::size_t k = 0; k < sp_.size(); ++k) {
        const double a = sp_.radius[k], zc = sp_.x[k].z();
        const double u0 = std::max(z0 - zc, -a), u1 = std::min(z1 - zc, a);
        if (u1 > u0) vol += kPi * (a * a * (u1 - u0) - (u1 * u1 * u1 - u0 * u0 * u0) / 3.0);
      }
      q.phi_bulk = vol / (area * (z1 - z0));
      const double sigma =
          0.5 * (q.sigma[0] + q.sigma_effects[0] + q.sigma[1] + q.sigma_effects[1]);
      q.eta_r = sigma / (d_.eta * q.gdot_eff);
    }
  }
  if (sp_.size() > 0) {
    q.min_gap = std::numeric_limits<double>::infinity();
    for (const IndexPair& p : snl_->pairs())
      q.min_gap = std::min(q.min_gap, (geo_.box.min_image(sp_.x[p.i] - sp_.x[p.j])).norm() -
                                          sp_.radius[p.i] - sp_.radius[p.j]);
    if (scene_.walls.enabled)
      for (std::size_t k = 0; k < sp_.size(); ++k)
        q.min_gap = std::min({q.min_gap, geo_.wall_gap(sp_.x[k], sp_.radius[k], 0),
                              geo_.wall_gap(sp_.x[k], sp_.radius[k], 1)});
  }
  return q;
}

FluidRunResult FluidRun::run(std::ostream* progress, const volatile std::sig_atomic_t* stop,
                             bool progress_tty, const FrameHook& on_frame) {
  FluidRunResult res;
  const auto t0 = std::chrono::steady_clock::now();
  auto last_print = t0;
  const long every = scene_.output.every, np = scene_.output.profiles;
  const long n_particles = d_.n_fluid + d_.n_wall + d_.n_boundary;
  res.series.push_back(sample());
  const long frame_every = scene_.output.trajectory_every;
  if (on_frame && frame_every > 0) on_frame(*this);
  long next_profile = 1;
  const auto* lub = dynamic_cast<const Lubrication*>(ff_.find("lubrication"));
  const long transient_steps =
      d_.gdot > 0.0 ? static_cast<long>(scene_.run.transient_strain / (d_.gdot * d_.dt)) : 0;
  std::size_t gap_pairs_seen = 0;
  for (long k = 1; k <= d_.steps; ++k) {
    step();
    if (snl_) res.warnings.add(last_stats_, scene_.integrator.sweep_tol);
    if (k % every == 0 || k == d_.steps) {
      res.series.push_back(sample());
      if (lub && snl_ && res.series.back().min_gap < lub->params().h_min)
        ++res.warnings.gap_below_floor;
      if (lub && snl_ && k > transient_steps) {
        // spread the sample budget over the samples still to come (as Simulation::run)
        const std::size_t budget = static_cast<std::size_t>(scene_.output.gap_samples);
        const long left = std::max(1L, (d_.steps - k) / every + 1);
        const std::size_t want =
            std::max<std::size_t>(1, (budget - std::min(budget, res.gap_samples.size())) /
                                         static_cast<std::size_t>(left));
        gap_pairs_seen = collect_gap_samples(
            geo_, sp_, snl_->pairs(), *lub, std::max<std::size_t>(1, gap_pairs_seen / want),
            static_cast<std::size_t>(k / every), budget, res.gap_samples);
      }
    }
    const bool last = k == d_.steps || (stop && *stop);
    if (on_frame && frame_every > 0 && (k % frame_every == 0 || last)) on_frame(*this);
    while (next_profile <= np && k >= (d_.steps * next_profile + np - 1) / np) {
      res.profiles.push_back(profile());
      ++next_profile;
    }
    const auto now = std::chrono::steady_clock::now();
    const double interval = progress_tty ? 0.5 : scene_.output.progress_interval;
    if (progress &&
        (std::chrono::duration<double>(now - last_print).count() > interval || k == d_.steps)) {
      last_print = now;
      const double el = std::chrono::duration<double>(now - t0).count();
      const double rate = k / std::max(el, 1e-9);
      const std::string line = fmt::format(
          "  step {:>8}/{} t = {:.4g} ({:.0f} %)  {:.0f} steps/s ({:.3g} particle-steps/s)  ETA "
          "{:.0f} s",
          k, d_.steps, time_, 100.0 * k / d_.steps, rate, rate * n_particles,
          (d_.steps - k) / rate);
      if (progress_tty)
        *progress << "\r" << line << "\x1b[K" << (k == d_.steps ? "\n" : "");
      else
        *progress << line << "\n";
      progress->flush();
    }
    res.steps_done = k;
    if (stop && *stop) {
      res.interrupted = true;
      if (k % every != 0 && k != d_.steps) res.series.push_back(sample());
      if (progress && progress_tty) *progress << "\n";
      break;
    }
  }
  if (res.profiles.empty() || res.profiles.back().time != time_) res.profiles.push_back(profile());
  res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // summaries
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
  return res;
}

std::vector<std::pair<std::string, std::string>> FluidRun::derived_rows() const {
  const FluidDerived& d = d_;
  std::vector<std::pair<std::string, std::string>> r;
  auto g = [](double x) { return fmt::format("{:.6g}", x); };
  r.push_back({"fluid particles", fmt::format("{}", d.n_fluid)});
  r.push_back(
      {"wall particles (layers per wall)", fmt::format("{} ({})", d.n_wall, d.wall_layers)});
  if (d.n_spheres > 0) {
    double vs = 0.0;
    for (double a : sp_.radius) vs += 4.0 / 3.0 * kPi * a * a * a;
    r.push_back(
        {"spheres (boundary particles)", fmt::format("{} ({})", d.n_spheres, d.n_boundary)});
    r.push_back({"phi (volume fraction)", g(vs / scene_.box.length.prod())});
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
      sc.fluid.viscous == "morris" ? "Morris-Fox-Zhu 1997" : "Espanol-Revenga 2003",
      sc.walls.enabled ? fmt::format("; walls of particles, Morris extrapolation beta <= {:g}",
                                     sc.fluid.wall_beta_max)
                       : "; fully periodic",
      sp_.size() > 0
          ? fmt::format("; sphere no-slip by Morris extrapolation ({}, beta <= {:g}, d_f >= "
                        "{:g} dx); splitting integrator for the spheres (physics.md 2.6)",
                        sc.fluid.sphere_extrapolation, sc.fluid.sphere_beta_max,
                        sc.fluid.sphere_floor_over_dx)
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
  std::string o = "{\"scene\":" + json_string(scene_.name) +
                  ",\"title\":" + json_string(scene_.title) + ",\"mode\":\"sph_fluid\"";
  o += ",\"units\":\"length a, viscosity eta0, force F0, time eta0 a^2/F0\",\"sections\":";
  o += sections_json(fluid_sections(scene_));
  o += ",\"derived\":{";
  bool first = true;
  for (const auto& [k, v] : derived_rows()) {
    o += std::string(first ? "" : ",") + json_string(k) + ":" + json_string(v);
    first = false;
  }
  o += "},\"scene_toml\":" + json_string(scene_.source_text) + "}";
  return o;
}

void write_fluid_outputs(const std::string& dir, const FluidRun& run, const FluidRunResult& res) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);  // a failure shows as the first file's write error
  const FluidDerived& d = run.derived();
  const auto path = [&](const char* f) { return (fs::path(dir) / f).string(); };
  const double n_part = static_cast<double>(d.n_fluid + d.n_wall);
  std::string j = "{\"describe\":" + run.describe_json();
  j += ",\"results\":{";
  j += "\"steps_done\":" + std::to_string(res.steps_done);
  j += ",\"time\":" + json_number(run.time());
  j += ",\"interrupted\":" + std::string(res.interrupted ? "true" : "false");
  if (d.n_spheres > 0) {
    j += ",\"warnings\":" + warnings_json(res.warnings);
  }
  j += ",\"wall_seconds\":" + json_number(res.wall_seconds);
  j += ",\"particle_steps_per_second\":" +
       json_number(res.steps_done * n_part / std::max(res.wall_seconds, 1e-9));
  j += ",\"profile_error_over_u_ref\":" + json_number(res.profile_error);
  j += ",\"wall_stress_over_analytic\":" + json_number(res.wall_stress_ratio);
  j += ",\"bulk_shear_rate\":" + json_number(res.bulk_shear_rate);
  j += ",\"decay_rate_over_analytic\":" + json_number(res.decay_rate_ratio);
  j += ",\"density_deviation_max\":" + json_number(res.density_dev_max);
  j += ",\"density_deviation_p99_mean\":" + json_number(res.density_dev_p99_mean);
  j += ",\"density_deviation_max_sphere_distance\":" + json_number(res.density_dev_sphere_dist);
  j += ",\"density_deviation_max_wall_distance\":" + json_number(res.density_dev_wall_dist);
  if (d.n_spheres > 0) {
    j += ",\"eta_r\":" + json_number(res.eta_r) + ",\"eta_r_err\":" + json_number(res.eta_r_err);
    j += ",\"gdot_eff\":" + json_number(res.gdot_eff) + ",\"gdot\":" + json_number(d.gdot);
    j += ",\"samples_averaged\":" + std::to_string(res.samples_averaged);
    j += ",\"min_gap\":" + json_number(res.min_gap);
    j += ",\"phi_bulk\":" + json_number(res.phi_bulk);
    // mean wall stress after the transient by component, and its share of eta_r
    j += ",\"sigma_by_component\":{";
    for (std::size_t c = 0; c < res.components.size(); ++c)
      j += (c ? "," : "") + json_string(res.components[c]) + ":" +
           json_number(res.sigma_component[c]);
    j += "},\"eta_r_by_component\":{";
    for (std::size_t c = 0; c < res.components.size(); ++c)
      j += (c ? "," : "") + json_string(res.components[c]) + ":" +
           json_number(res.sigma_component[c] / (d.eta * res.gdot_eff));
    // the effects' pair stresses (sphere-sphere lubrication, repulsion): the part of the
    // suspension stress they carry, over eta0 gdot_eff
    j += "},\"virial_xz_by_effect\":{";
    for (std::size_t c = 1; c < res.components.size(); ++c)
      j += (c > 1 ? "," : "") + json_string(res.components[c]) + ":" +
           json_number(res.virial_xz_component[c - 1]);
    j += "},\"virial_eta_r_by_effect\":{";
    for (std::size_t c = 1; c < res.components.size(); ++c)
      j += (c > 1 ? "," : "") + json_string(res.components[c]) + ":" +
           json_number(res.virial_xz_component[c - 1] / (d.eta * res.gdot_eff));
    j += "}";
    // the SPH force and torque on each sphere at the end (at most 100 spheres listed)
    const FluidState& st = run.state();
    j += ",\"sph_force_torque\":[";
    for (std::size_t k = 0; k < st.body_force.size() && k < 100; ++k) {
      const Vec3 &f = st.body_force[k], &t = st.body_torque[k];
      j += fmt::format("{}[{},{},{},{},{},{}]", k ? "," : "", json_number(f.x()),
                       json_number(f.y()), json_number(f.z()), json_number(t.x()),
                       json_number(t.y()), json_number(t.z()));
    }
    j += "]";
  }
  j += "}}\n";
  write_file(path("summary.json"), j);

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
