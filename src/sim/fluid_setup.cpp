// FluidRun's set-up: derived quantities, the particles (setup/fluid_lattice.hpp: lattice, wall
// layers, reference density, sphere carving), the solver's parameters and the time step
// (physics.md 2.6).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/constants.hpp"
#include "core/error.hpp"
#include "effects/lubrication.hpp"
#include "io/sphere_files.hpp"
#include "setup/build_spheres.hpp"
#include "setup/fluid_lattice.hpp"
#include "sim/fluid_run.hpp"
#include "sim/fluid_solver.hpp"
#include "sim/run_length.hpp"

namespace sphlub {

FluidRun::~FluidRun() = default;

FluidRun::FluidRun(const Scene& scene, Build build) : Run(scene) {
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
  const double skin = f.model.skin_over_dx * f.dx;
  for (int k = 0; k < 2 + (walls ? 0 : 1); ++k) {
    if (L[k] < 2.0 * (d.support + skin) * (1.0 - 1e-12)) {
      throw InputError(file, "box.length",
                       fmt::format("periodic length L_{} = {:.6g} a is below 2 (r_c + skin) = "
                                   "{:.6g} a (r_c = fluid.rc_over_dx * fluid.dx): enlarge it",
                                   "xyz"[k], L[k], 2.0 * (d.support + skin)));
    }
  }
  const bool body_x_only = f.model.body_force.y() == 0.0 && f.model.body_force.z() == 0.0;
  if (walls && body_x_only) {
    d.flow = FluidFlow::kChannel;
    d.flow_name = d.wall_speed != 0.0 && f.model.body_force.x() != 0.0
                      ? "Couette + Poiseuille start-up from rest (series solution)"
                  : d.wall_speed != 0.0 ? "plane Couette start-up from rest (series solution)"
                                        : "plane Poiseuille start-up from rest (series solution)";
  } else if (!walls && f.initial == "taylor_green" && f.model.body_force.isZero()) {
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
  if (walls)
    d.u_ref = std::max(d.u_ref, std::abs(f.model.body_force.x()) * L.z() * L.z() / (8.0 * d.nu));
  if (!walls && !f.model.body_force.isZero() && scene_.run.time > 0.0)
    d.u_ref = std::max(d.u_ref, f.model.body_force.norm() * scene_.run.time);
  if (with_spheres && !f.model.body_force.isZero())  // a body force past spheres: the speed of an
    d.u_ref = std::max(d.u_ref, f.model.body_force.norm() * d.rho * L.prod() /  // isolated sphere's
                                    (6.0 * kPi * d.eta * sp_.max_radius()));    // Stokes flow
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
                    std::sqrt(f.model.body_force.norm() * a / delta)});
  }
  if (d.u_ref == 0.0) d.u_ref = d.c * 0.1;  // only scales the background pressure then
  d.mach = d.u_ref / d.c;
  d.reynolds = d.u_ref * (walls ? L.z() : L.x()) / d.nu;

  // particles: the fluid lattice, then the wall layers (setup/fluid_lattice.hpp)
  FluidLatticeSpec spec;
  spec.length = L;
  spec.dx = f.dx;
  spec.walls = walls;
  spec.wall_layers = d.wall_layers;
  spec.wall_speed = d.wall_speed;
  spec.initial = f.initial;
  spec.initial_speed = f.initial_speed;
  spec.gdot = d.gdot;
  spec.nu = d.nu;
  z_offset_ = d.wall_layers * f.dx;  // as the lattice's

  FluidParams fp;
  fp.model = f.model;
  d.mass = d.rho * f.dx * f.dx * f.dx;
  fp.mass = d.mass;
  fp.eta = d.eta;
  fp.walls = walls;
  fp.wall_z[0] = z_offset_;
  fp.wall_z[1] = z_offset_ + L.z();
  fp.wall_speed = d.wall_speed;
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
  // fluid starts at p = p_b
  d.rho_ref = fp.mass * lattice_number_density(spec, f.kernel, d.h);
  fp.eos.rho_ref = d.rho_ref;
  const double shell = f.sphere_shell > 0.0 ? f.sphere_shell : d.support;

  // time step (physics.md 2.6; Morris, Fox & Zhu 1997)
  DtCriteria crit;
  if (build == Build::kDescribe) {
    // the counts without the particles; the force criterion from the body force alone (the
    // initial pair forces need the particles: FluidDerived::force_limit_from_body_force)
    const LatticeCounts n = count_fluid_lattice(spec, sp_, shell, f.sphere_fluid_gap);
    d.n_fluid = n.fluid;
    d.n_wall = n.wall;
    d.n_boundary = n.boundary;
    d.force_limit_from_body_force = true;
    crit = dt_criteria_for(d.h, d.c, d.rho, d.eta, f.model.body_force.norm());
  } else {
    FluidLattice lat = build_fluid_lattice(spec);
    if (with_spheres) {  // after the reference density: on the full lattice
      BoundaryParticles bp = carve_fluid_lattice(lat, sp_, shell, f.sphere_fluid_gap);
      boundary_ = std::move(bp.index);
      offset_ = std::move(bp.offset);
    }
    s_ = std::move(lat.state);
    for (std::size_t i = 0; i < s_.x.size(); ++i)
      (s_.is_sphere(i) ? d.n_boundary : s_.is_wall(i) ? d.n_wall : d.n_fluid) += 1;
    box_ = lat.box;
    if (f.kernel == "quintic")
      solver_ = std::make_unique<Solver>(std::in_place_index<0>, fp,
                                         QuinticSpline(d.support / QuinticSpline::kSupportInH),
                                         box_, f.dx);
    else
      solver_ = std::make_unique<Solver>(
          std::in_place_index<1>, fp, WendlandC2(d.support / WendlandC2::kSupportInH), box_, f.dx);
    if (with_spheres) {
      geo_ = geo;
      coupling_ = std::make_shared<SphCoupling>();
      ff_.effects = scene_.effects;
      ff_.effects.push_back(coupling_);
      lub_ = dynamic_cast<const Lubrication*>(ff_.find("lubrication"));
      integ_ = std::make_unique<Integrator>(scene_.integrator);
      snl_ = std::make_unique<VerletList>(
          std::max(2.0 * sp_.max_radius() + ff_.max_gap_cutoff(), 1e-9), scene_.neighbor.skin);
      snl_->update(geo_.box, sp_.x, true);
      Integrator::evaluate_all(geo_, sp_, ff_, snl_->pairs());
      prescribed_ = scene_.spheres.motion == "prescribed";
      place_boundary();
    }
    solver_->visit([&](auto& sph) { sph.accelerations(s_, acc_); });
    crit = solver_->visit([&](auto& sph) { return sph.dt_criteria(d.c, d.rho, acc_); });
  }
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
  d.transient_steps =
      d.gdot > 0.0 ? static_cast<long>(scene_.run.transient_strain / (d.gdot * d.dt)) : 0;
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

}  // namespace sphlub
