// The parts of an SPH suspension step (FluidRun::Timings between t0 and t) as Google Benchmark
// counters, shared by bench_suspension and bench_production: share_fluid and share_spheres, and
// for each part its share of the step (share_<part>) and the particle-steps/s per core over its
// time alone (rate_<part>). Parts:
//   fluid:    fluid_list (neighbour list check or rebuild), fluid_density, fluid_forces,
//             fluid_other (kicks, drift);
//   spheres:  the splitting integrator: spheres_explicit (the SPH force and the explicit forces
//             at the step's start), spheres_sweeps (lubrication), spheres_repulsion (repulsion
//             sub-steps), spheres_list (their neighbour list);
//   coupling: placing the boundary particles.
// list_builds: the fluid neighbour-list builds in the timed steps.
#pragma once
#include <benchmark/benchmark.h>

#include <string>

#include "sim/fluid_run.hpp"

namespace sphlub_bench {

// particle_steps: particles times steps timed; threads: the OpenMP thread count.
inline void suspension_part_counters(benchmark::State& state, const sphlub::FluidRun::Timings& t0,
                                     const sphlub::FluidRun::Timings& t, double particle_steps,
                                     double threads) {
  using T = sphlub::FluidRun::Timings;
  auto dt = [&](double T::*m) { return t.*m - t0.*m; };
  const double fl = dt(&T::fluid), sp = dt(&T::spheres), cp = dt(&T::coupling);
  const double total = fl + sp + cp;
  const double fl_list = dt(&T::fluid_neighbors), fl_dens = dt(&T::fluid_density),
               fl_force = dt(&T::fluid_forces);
  const double sp_sweeps = dt(&T::sphere_sweeps), sp_rep = dt(&T::sphere_substeps),
               sp_list = dt(&T::sphere_neighbors);
  state.counters["share_fluid"] = fl / total;
  state.counters["share_spheres"] = sp / total;
  auto part = [&](const char* name, double seconds) {
    state.counters[std::string("share_") + name] = seconds / total;
    state.counters[std::string("rate_") + name] =
        seconds > 0.0 ? particle_steps / (threads * seconds) : 0.0;
  };
  part("fluid_list", fl_list);
  part("fluid_density", fl_dens);
  part("fluid_forces", fl_force);
  part("fluid_other", fl - fl_list - fl_dens - fl_force);
  part("spheres_explicit", sp - sp_sweeps - sp_rep - sp_list);
  part("spheres_sweeps", sp_sweeps);
  part("spheres_repulsion", sp_rep);
  part("spheres_list", sp_list);
  part("coupling", cp);
  // fluid neighbour-list builds per step (steps = particle_steps over the particles)
  state.counters["list_builds"] = static_cast<double>(t.fluid_list_builds - t0.fluid_list_builds);
}

}  // namespace sphlub_bench
