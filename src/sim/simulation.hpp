// A Simulation owns the pieces of one run (geometry, spheres, effects, neighbour list,
// integrator) and passes each call what it needs.
#pragma once
#include <iosfwd>
#include <string>
#include <vector>

#include "integrators/integrator.hpp"
#include "io/scene.hpp"
#include "neighbor/verlet_list.hpp"
#include "observables/rheometry.hpp"
#include "sim/run.hpp"
#include "sim/run_result.hpp"

namespace sphlub {

class Lubrication;

// Quantities derived from the scene, as printed by `describe` and stored with every result.
// (RunLength: dt, steps, transient_steps, wall_speed, gdot)
struct Derived : RunLength {
  std::size_t n = 0;
  double phi = 0.0;
  double gdot_star = 0.0;    // 6 pi eta0 a^2 gdot / F0
  double pair_cutoff = 0.0;  // centre-centre distance of the neighbour list (without skin)
  double stokes = 0.0;       // density a^2 gdot / eta0
  double lubrication_explicit_limit = 0.0;  // 0 if no lubrication
  double gdot_c_star = 0.0;
};

// (SampleBase: step, time, kinetic, gdot_eff from the wall impulse, min_gap)
struct Sample : SampleBase {
  double strain = 0.0;
  std::vector<double> sigma;  // wall shear stress per component, mean over the interval
  double sigma_particles = 0.0;
  double sweeps = 0.0, substeps = 0.0;  // mean per step over the interval
};

// Bulk velocity profile averaged over the samples after the transient (runs with walls).
struct VelocityProfile {
  std::vector<double> z;        // bin centres (a)
  std::vector<double> vx_mean;  // mean sphere velocity along x in the bin (a F0/(eta0 a^2))
  std::vector<long> count;      // sphere samples in the bin
  double fit_intercept = 0.0, fit_slope = 0.0;  // mean of the per-sample bulk fits vx = A + B z
  double bulk_margin = 0.0;
};

// (RunOutcome: steps_done, wall_seconds, interrupted, warnings, eta_r, eta_r_err, gdot_eff,
// min_gap, samples_averaged, components, sigma_component, gap_samples)
struct RunResult : RunOutcome {
  std::vector<Sample> series;
  double sigma_particles = 0.0, sigma_particles_err = 0.0;
  double gdot_eff_err = 0.0;
  std::vector<Mat3> stress_component;  // mean virial stress tensor per component
  long steps = 0;
  double momentum_residual = 0.0;  // |P_end - P_0 + sum dt F_walls| / (sum dt |F_walls| + |P|)
  long max_sweeps_used = 0;
  long max_substeps_used = 0;
  VelocityProfile profile;
};

// Everything Simulation::run accumulates, kept between calls so that a run can be checkpointed
// and continued (sim/checkpoint.hpp) with bitwise the same result as an uninterrupted one.
struct RunState {
  Vec3 p0 = Vec3::Zero(), wall_impulse = Vec3::Zero();
  double wall_impulse_abs = 0.0;
  std::vector<double> sig_acc;
  std::vector<Mat3> stress_acc;
  double sweeps_acc = 0.0, subs_acc = 0.0;
  long acc_n = 0, stress_n = 0;
  std::size_t gap_pairs_seen = 0;
  std::vector<double> vx_sum;
  long fits = 0;
  RunResult res;  // series, gap samples, extremes, warnings, profile sums so far
};

class Simulation final : public Run {
 public:
  explicit Simulation(const Scene& scene);
  Simulation(const Scene& scene, Spheres spheres);

  const Derived& derived() const { return derived_; }
  const Geometry& geometry() const { return geo_; }
  Spheres& spheres() { return spheres_; }
  const Spheres& spheres() const { return spheres_; }
  ForceField& force_field() { return ff_; }
  const ForceField& force_field() const { return ff_; }
  const VerletList& neighbor_list() const { return nl_; }

  // Evaluates every effect on the current state (no stepping).
  void evaluate();
  // One step; returns its statistics.
  StepStats step();
  // Runs the scene's length with sampling (Run::drive); progress lines go to `progress` if not
  // null. The result is computed on a copy of the run state, which can still be continued.
  RunResult run(std::ostream* progress, RunObserver* observer = nullptr);
  RunState& run_state() { return rs_; }
  const RunState& run_state() const { return rs_; }
  Integrator& integrator() { return integrator_; }
  const Integrator& integrator() const { return integrator_; }
  // The last sample taken by the run loop.
  const Sample* last_sample() const {
    return rs_.res.series.empty() ? nullptr : &rs_.res.series.back();
  }

  // Run
  long planned_steps() const override { return derived_.steps; }
  double time_step() const override { return derived_.dt; }
  const char* mode() const override { return "lubrication_dynamics"; }
  std::string describe() const override;
  Box trajectory_box() const override { return geo_.box; }
  const Spheres* frame_spheres() const override { return &spheres_; }
  std::vector<Observable> observables() const override;
  void save(h5::File& f) const override;
  void load(const h5::File& f) override;

 protected:
  void start() override;
  bool advance(long k) override;
  std::string progress_status() const override;
  double progress_particles() const override { return static_cast<double>(derived_.n); }
  const char* progress_unit() const override { return "sphere"; }

 private:
  void init();
  Geometry geo_;
  Spheres spheres_;
  ForceField ff_;
  const Lubrication* lub_ = nullptr;  // the lubrication effect of ff_, if any (gap samples)
  VerletList nl_;
  Integrator integrator_;
  Derived derived_;
  RunState rs_;
  // Averages, errors and the profile of a (possibly partial) run from rs_ into res.
  void finish_result(RunResult& res, double wall_seconds) const;
};

}  // namespace sphlub
