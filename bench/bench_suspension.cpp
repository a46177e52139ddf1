// SPH suspension cost (issue 5): the embedded scene sph_suspension (sheared between walls,
// a/dx = 4, lubrication correction and repulsion) at phi = 0.4 in a box of side L a (Arg: L = 8
// or 16; 16 is the production-like size), one step of the physics.md 2.6 order. Counters:
// items_per_second = the step's particle-steps/s (fluid + wall + boundary particles), all
// threads together; per_core = that over the OpenMP thread count (as in bench_sph); the step's
// parts: bench/suspension_parts.hpp.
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
#include "suspension_parts.hpp"

namespace {

using namespace sphlub;

FluidRun& setup(int L) {
  static std::map<int, std::unique_ptr<FluidRun>> cache;
  auto& slot = cache[L];
  if (slot) return *slot;
  const std::string l = fmt::format("{}.0", L);
  const Scene sc = load_scene("sph_suspension",
                              {"box.length=[" + l + ", " + l + ", " + l + "]", "spheres.phi=0.4",
                               "run.steps=100000", "output.progress=false"});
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
  const double steps = static_cast<double>(state.iterations()) * n;
  state.SetItemsProcessed(static_cast<int64_t>(steps));
  state.counters["particles"] = n;
  state.counters["spheres"] = static_cast<double>(d.n_spheres);
  state.counters["threads"] = nt;
  state.counters["per_core"] = benchmark::Counter(steps / nt, benchmark::Counter::kIsRate);
  sphlub_bench::suspension_part_counters(state, t0, run.timings(), steps, nt);
}

}  // namespace

BENCHMARK(BM_SuspensionStep)->Arg(8)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SuspensionStep)->Arg(16)->Iterations(3)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
