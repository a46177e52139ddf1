// One family of result types for every mode. Each mode's types (sim/simulation.hpp: Derived,
// Sample, RunResult; sim/fluid_run.hpp: FluidDerived, FluidSample, FluidRunResult) derive from
// these and add only what that mode alone measures, so a quantity both modes have is one field
// with one meaning, and the code that reports it (sim/summary.hpp) takes the shared part.
// Units: reduced (a, eta0, F0; time t0 = eta0 a^2/F0).
#pragma once
#include <string>
#include <vector>

#include "integrators/integrator.hpp"
#include "observables/rheometry.hpp"

namespace sphlub {

// The time step and length of a run, derived from its scene.
struct RunLength {
  double dt = 0.0;
  long steps = 0;            // planned
  long transient_steps = 0;  // steps before run.transient_strain (averages start after)
  double wall_speed = 0.0;   // V_w (a/t0): top wall at +V_w e_x, bottom at -V_w e_x
  double gdot = 0.0;         // nominal shear rate 2 V_w / L_z (1/t0; 0 without walls)
};

// What every sample holds.
struct SampleBase {
  long step = 0;
  double time = 0.0;
  double kinetic = 0.0;   // kinetic energy (spheres in LD, fluid particles in SPH)
  double gdot_eff = 0.0;  // the bulk's measured shear rate (1/t0; 0 where not measured)
  double min_gap = 0.0;   // smallest sphere-sphere or sphere-wall surface gap (a)
};

// What every run's result holds: how the run ended and, for sheared spheres, the rheology over
// the samples after the transient.
struct RunOutcome {
  long steps_done = 0;
  double wall_seconds = 0.0;
  bool interrupted = false;             // stopped before the scene's length (signal or stop step)
  RunWarnings warnings;                 // the sphere integrator's
  double eta_r = 0.0, eta_r_err = 0.0;  // relative viscosity and its block error
  double gdot_eff = 0.0;                // mean measured bulk shear rate (1/t0)
  double min_gap = 0.0;                 // smallest surface gap over the run (a)
  long samples_averaged = 0;
  std::vector<std::string> components;  // the stress components' names
  std::vector<double> sigma_component;  // mean wall shear stress per component (F0/a^2)
  // (s, |n.v|, gdot_loc) of lubricated pairs after the transient (output.gap_samples at most)
  std::vector<GapSample> gap_samples;
};

}  // namespace sphlub
