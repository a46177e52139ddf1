// SPH suspension cost (issue 5): the embedded scene sph_suspension (sheared between walls,
// a/dx = 4, lubrication correction and repulsion) at phi = 0.4 in a box of side L a (Arg: L = 8
// or 16; 16 is the production-like size), one step of the physics.md 2.6 order. Counters:
// items_per_second = the step's particle-steps/s (fluid + wall + boundary particles), all
// threads together; per_core = that over the OpenMP thread count (as in bench_sph); for each
// part of the step (FluidRun::Timings) share_<part>, its share of the step's time, and
// rate_<part>, the particle-steps/s per core over the part's time alone. Parts:
//   fluid:    fluid_list (neighbour list check or rebuild), fluid_density, fluid_forces,
//             fluid_other (kicks, drift);
//   spheres:  the splitting integrator: spheres_explicit (the SPH force and the explicit forces
//             at the step's start), spheres_sweeps (lubrication), spheres_repulsion (repulsion
//             sub-steps), spheres_list (their neighbour list);
//   coupling: placing the boundary particles.
// share_fluid and share_spheres sum their parts. Speed is reported, never asserted.
#include <benchmark/benchmark.h>

#include <fmt/format.h>

#include <map>
#include <memory>
#include <string>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "io/scene.hpp"
#include "sim/fluid_run.hpp"

namespace {

using namespace sphlub;

FluidRun& setup(int L) {
  static std::map<int, std::unique_ptr<FluidRun>> cache;
  auto& slot = cache[L];
  if (slot) return *slot;
  const std::string l = fmt::format("{}.0", L);
  const Scene sc =
      load_scene("sph_suspension", {"box.length=[" + l + ", " + l + ", " + l + "]",
                                    "spheres.phi=0.4", "run.steps=1000", "output.progress=false"});
  slot = std::make_unique<FluidRun>(sc);
  return *slot;
}

int threads() {
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}

void BM_SuspensionStep(benchmark::State& state) {
  FluidRun& run = setup(static_cast<int>(state.range(0)));
  const FluidDerived& d = run.derived();
  const double n = static_cast<double>(d.n_fluid + d.n_wall + d.n_boundary);
  const double nt = threads();
  const FluidRun::Timings t0 = run.timings();
  for (auto _ : state) run.step();
  const FluidRun::Timings& t = run.timings();
  auto dt = [&](double FluidRun::Timings::*m) { return t.*m - t0.*m; };
  const double fl = dt(&FluidRun::Timings::fluid), sp = dt(&FluidRun::Timings::spheres),
               cp = dt(&FluidRun::Timings::coupling);
  const double total = fl + sp + cp;
  const double fl_list = dt(&FluidRun::Timings::fluid_neighbors),
               fl_dens = dt(&FluidRun::Timings::fluid_density),
               fl_force = dt(&FluidRun::Timings::fluid_forces);
  const double sp_sweeps = dt(&FluidRun::Timings::sphere_sweeps),
               sp_rep = dt(&FluidRun::Timings::sphere_substeps),
               sp_list = dt(&FluidRun::Timings::sphere_neighbors);
  const double steps = static_cast<double>(state.iterations()) * n;
  state.SetItemsProcessed(static_cast<int64_t>(steps));
  state.counters["particles"] = n;
  state.counters["spheres"] = static_cast<double>(d.n_spheres);
  state.counters["threads"] = nt;
  state.counters["per_core"] = benchmark::Counter(steps / nt, benchmark::Counter::kIsRate);
  state.counters["share_fluid"] = fl / total;
  state.counters["share_spheres"] = sp / total;
  // each part: its share of the step, and particle-steps per second per core over its time
  auto part = [&](const char* name, double seconds) {
    state.counters[std::string("share_") + name] = seconds / total;
    state.counters[std::string("rate_") + name] = seconds > 0.0 ? steps / (nt * seconds) : 0.0;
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
}

}  // namespace

BENCHMARK(BM_SuspensionStep)->Arg(8)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SuspensionStep)->Arg(16)->Iterations(3)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
