// A run of an SPH scene (fluid.enabled): the SPH solvent alone, or with spheres the SPH
// suspension of the seed paper. Builds the lattice of fluid particles and the wall layers from
// the scene (sim/fluid_setup.cpp), cuts the spheres from it, picks the time step from the SPH
// criteria, advances with velocity Verlet (src/sph/fluid.hpp; with spheres the step order of
// physics.md 2.6), and measures (sim/fluid_sample.cpp) what the analytic flows of
// src/observables/analytic_flows.hpp predict: velocity profiles, wall shear stress, kinetic
// energy, density fluctuation; with spheres eta_r from the wall stress, the stress by effect and
// the gap samples. Its run loop is Run::drive (sim/run.hpp), shared with lubrication dynamics,
// so SPH runs checkpoint, restart and stop on signals as every run does. Used by `sphlub run` /
// `describe` and by the SPH validation cases, so the shipped example scenes are the validated
// configurations. Outputs: sim/fluid_report.cpp.
//
// Coordinates: scene coordinates (walls at z = 0 and z = L_z); the solver works in a box shifted
// by the wall thickness along z, which the accessors undo.
#pragma once
#include <iosfwd>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "boundary/geometry.hpp"
#include "core/spheres.hpp"
#include "effects/sph_coupling.hpp"
#include "integrators/integrator.hpp"
#include "io/scene.hpp"
#include "neighbor/verlet_list.hpp"
#include "observables/analytic_flows.hpp"
#include "observables/rheometry.hpp"
#include "sim/run.hpp"
#include "sim/run_result.hpp"
#include "sph/fluid.hpp"

namespace sphlub {

class Lubrication;

// Which analytic solution the scene's set-up has (none: reported without a reference).
enum class FluidFlow { kNone, kChannel, kTaylorGreen };

// (RunLength: dt, steps, transient_steps, wall_speed, gdot)
struct FluidDerived : RunLength {
  long n_fluid = 0, n_wall = 0, wall_layers = 0;
  long n_spheres = 0, n_boundary = 0;  // rigid spheres and their boundary particles
  double dx = 0.0, h = 0.0, support = 0.0;
  double mass = 0.0;  // per particle: rho dx^3 (fluid, wall and sphere boundary particles alike)
  double rho = 0.0, eta = 0.0, nu = 0.0;  // density, shear viscosity, kinematic viscosity
  double c = 0.0, u_ref = 0.0, p_background = 0.0, rho_ref = 0.0;
  double dt_sound = 0.0, dt_viscous = 0.0, dt_force = 0.0;  // the three criteria (physics.md 2.6)
  double run_time = 0.0;
  double reynolds = 0.0, mach = 0.0;  // u_ref L / nu (L = L_z with walls, L_x without), u_ref / c
  // describe without particles: dt_force is 0.25 sqrt(h/|g|) from the body force alone (the
  // run's, from the initial accelerations, can only be shorter)
  bool force_limit_from_body_force = false;
  FluidFlow flow = FluidFlow::kNone;
  std::string flow_name;  // e.g. "plane Couette start-up (series solution)"
};

// A velocity profile: channel flows <v_x> in layers of thickness dx along z; the Taylor-Green
// vortex the least-squares amplitude of v_x = A sin kx in layers along y, sum v_x sin kx /
// sum sin^2 kx (analytic U e^{-2 nu k^2 t} cos ky).
struct FluidProfile {
  double time = 0.0;
  std::string coordinate, quantity;
  std::vector<double> coord, value, analytic;  // analytic NaN without a reference
  std::vector<long> count;
  double max_error() const;  // max |value - analytic| over layers (NaN without a reference)
};

// (SampleBase: step, time, kinetic (the fluid's), gdot_eff and min_gap (suspensions, below))
struct FluidSample : SampleBase {
  double kinetic_analytic = 0.0;  // Taylor-Green
  double density_dev = 0.0;       // max |rho / rho_ref - 1| over fluid particles
  // where it is (issue 15): the 99th percentile of |rho / rho_ref - 1| over the fluid particles,
  // and the particle with the largest deviation's distance to the nearest sphere surface and
  // to the nearest wall (a; infinity when there are none)
  double density_dev_p99 = 0.0, density_dev_sphere_dist = 0.0, density_dev_wall_dist = 0.0;
  double sigma[2] = {0.0, 0.0};  // wall shear stress from the fluid's pair forces, each wall
  double sigma_analytic = 0.0;   // eta du/dz at the wall (mean of the two walls)
  double max_speed = 0.0;
  // suspensions (spheres in the fluid): the spheres' effects' forces on the walls per area
  // (repulsion, lubrication) added to sigma; the bulk shear rate of the fluid (line fit of
  // v_x(z) over the fluid particles away from the walls, output.bulk_margin) and
  // eta_r = <sigma> / (eta0 gdot_eff); the smallest sphere-sphere / sphere-wall surface gap
  double sigma_effects[2] = {0.0, 0.0};
  std::vector<double> sigma_by_effect;      // each effect's wall stress (mean of the two walls)
  std::vector<double> virial_xz_by_effect;  // each effect's pair stress -W_xz / V (tension +)
  double eta_r = 0.0;
  // the spheres' volume fraction in the bulk slab where gdot_eff is fitted (exact sphere-slab
  // intersections): the phi that goes with eta_r there (spheres are excluded from a layer of
  // about a at each wall, so the bulk holds more than the nominal phi)
  double phi_bulk = 0.0;
};

// (RunOutcome: steps_done, wall_seconds, interrupted, warnings; for suspensions eta_r, eta_r_err,
// gdot_eff, min_gap, samples_averaged over the samples after run.transient_strain, gap_samples,
// and the mean wall stress by component: the SPH fluid's pair forces ("sph"), then each effect)
struct FluidRunResult : RunOutcome {
  std::vector<FluidSample> series;
  std::vector<FluidProfile> profiles;
  // summaries (NaN where the flow has none)
  double profile_error = 0.0;      // max layer error of the last profile over u_ref
  double decay_rate_ratio = 0.0;   // Taylor-Green: fitted energy decay rate over 4 nu k^2
  double wall_stress_ratio = 0.0;  // last sample: mean wall stress over the analytic one
  double bulk_shear_rate = 0.0;    // channel: slope of a line fit of the middle 60 % of the profile
  double density_dev_max = 0.0;
  // at the sample of the largest deviation: its distances (FluidSample); the mean of the
  // samples' 99th percentiles
  double density_dev_sphere_dist = 0.0, density_dev_wall_dist = 0.0, density_dev_p99_mean = 0.0;
  double phi_bulk = 0.0;                    // suspensions: mean over the samples of eta_r
  std::vector<double> virial_xz_component;  // per effect (components[1..]): -W_xz / V
};

// Everything FluidRun's run loop accumulates, kept between calls so that a run can be
// checkpointed and continued bit for bit.
struct FluidRunState {
  FluidRunResult res;  // series, profiles, gap samples, warnings so far
  long next_profile = 1;
  std::size_t gap_pairs_seen = 0;
};

class FluidRun final : public Run {
 public:
  // kParticles: ready to run. kDescribe: the derived quantities only, for `describe` (no
  // particles, no solver: the counts from setup/fluid_lattice's count_fluid_lattice, the force
  // criterion from the body force alone); such a FluidRun cannot be run.
  enum class Build { kParticles, kDescribe };
  explicit FluidRun(const Scene& scene, Build build = Build::kParticles);
  ~FluidRun() override;

  const FluidDerived& derived() const { return d_; }
  const FluidState& state() const { return s_; }
  const std::vector<Vec3>& accelerations() const { return acc_; }  // at the last force pass
  // Wall seconds spent per part of the step so far: the fluid (neighbour list, density, forces,
  // kicks and drift), the spheres (the splitting integrator: SPH kick, lubrication sweeps,
  // repulsion sub-steps, their neighbour list) and the coupling (placing boundary particles).
  // The parts of fluid: fluid_neighbors (list check or rebuild), fluid_density (density pass,
  // EOS), fluid_forces (force pass, sphere sums); the kicks and drift are the rest. The parts of
  // spheres (Integrator::Timings): sphere_sweeps (lubrication sweeps with the kicks between
  // them), sphere_substeps (repulsion sub-steps: contacts, step limits, drift, forces at the
  // new positions), sphere_neighbors (their neighbour list); the rest (the SPH force handed
  // over, the explicit forces at the step's start, checks) is the SPH kick / explicit part.
  struct Timings {
    double fluid = 0.0, spheres = 0.0, coupling = 0.0;
    double fluid_neighbors = 0.0, fluid_density = 0.0, fluid_forces = 0.0;
    double sphere_sweeps = 0.0, sphere_substeps = 0.0, sphere_neighbors = 0.0;
    std::size_t fluid_list_builds = 0;  // fluid neighbour-list builds (a count, not seconds)
  };
  const Timings& timings() const { return timings_; }
  // the rigid spheres (scene coordinates) of a suspension; empty for a fluid alone
  const Spheres& spheres() const { return sp_; }
  Spheres& spheres() { return sp_; }
  // prescribed motion: the spheres keep their velocities and angular velocities (set through
  // spheres(), then call place_spheres()); free rigid bodies otherwise (scene spheres.motion)
  // `move` = false freezes the positions too (a resistance problem at a fixed configuration).
  void set_prescribed(bool on, bool move = true) {
    prescribed_ = on;
    prescribed_move_ = move;
  }
  // Places the boundary particles and the fluid's view of the spheres from their state, and
  // re-evaluates the forces (after the caller has changed spheres()).
  void place_spheres();
  // scene coordinates of particle i (z measured from the bottom wall)
  Vec3 position(std::size_t i) const;

  void step();                // one step of derived().dt
  void advance_to(double t);  // whole steps of at most dt ending exactly at t
  FluidProfile profile() const;
  FluidSample sample() const;
  ChannelFlow channel() const;  // the analytic channel flow (walls only)
  TaylorGreen taylor_green() const;

  // The full run of the scene (Run::drive): samples every output.every steps, `output.profiles`
  // profiles; progress (rate, ETA) to `progress` if given; stops early, flagged, on a stop
  // request (set_stop). The result is computed on a copy of the run state, which can still be
  // continued.
  FluidRunResult run(std::ostream* progress, RunObserver* observer = nullptr);
  const FluidRunState& run_state() const { return rs_; }

  std::string describe_text() const;
  std::string describe_json() const;
  double spheres_volume_fraction() const;  // sphere volume over the box volume
  std::vector<std::pair<std::string, std::string>> derived_rows() const;

  // Run
  long planned_steps() const override { return d_.steps; }
  double time_step() const override { return d_.dt; }
  const char* mode() const override { return sp_.size() > 0 ? "sph_suspension" : "sph_fluid"; }
  std::string describe() const override { return describe_text(); }
  Box trajectory_box() const override;
  const Spheres* frame_spheres() const override { return sp_.size() > 0 ? &sp_ : nullptr; }
  std::vector<std::int64_t> fluid_species() const override;
  void fluid_frame(FluidFrame& out) const override;
  std::vector<Observable> observables() const override;
  void save(h5::File& f) const override;
  void load(const h5::File& f) override;

 protected:
  void start() override;
  bool advance(long k) override;
  std::string progress_status() const override;
  double progress_particles() const override {
    return static_cast<double>(d_.n_fluid + d_.n_wall + d_.n_boundary);
  }
  const char* progress_unit() const override { return "particle"; }

 private:
  // The summaries of a (possibly partial) run from the run state into res.
  void finish_result(FluidRunResult& res) const;
  struct Solver;               // the SphFluid of the scene's kernel
  void place_boundary();       // boundary particles and bodies from the sphere state
  void advance_by(double dt);  // one step (fluid alone, or the suspension order)
  FluidDerived d_;
  FluidState s_;
  std::vector<Vec3> acc_;
  std::unique_ptr<Solver> solver_;
  double z_offset_ = 0.0;  // solver z = scene z + z_offset_
  Box box_;                // the solver's box
  // suspensions
  Spheres sp_;
  Geometry geo_;  // the spheres' geometry (scene coordinates)
  ForceField ff_;
  const Lubrication* lub_ = nullptr;  // the lubrication effect of ff_, if any (gap samples)
  std::shared_ptr<SphCoupling> coupling_;
  std::unique_ptr<Integrator> integ_;
  std::unique_ptr<VerletList> snl_;
  std::vector<std::size_t> boundary_;  // indices of the boundary particles
  std::vector<Vec3> offset_;           // their offsets from the centre in the body frame
  bool prescribed_ = false, prescribed_move_ = true;
  Timings timings_;
  StepStats last_stats_;
  FluidRunState rs_;
};

// Writes summary.json, timeseries.csv, profiles.csv, describe.txt, scene.toml and SVG plots.
void write_fluid_outputs(const std::string& dir, const FluidRun& run, const FluidRunResult& res);

}  // namespace sphlub
