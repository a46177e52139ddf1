// Production-state benchmarks (issue 17): steps of sheared steady states, restarted from the
// checkpoints bench/make_states.sh writes (default folder build/bench_states, or
// $SPHLUB_BENCH_STATES), so the timing is that of the steps a study spends its hours on: dense
// gaps with many implicit sweeps, a developed SPH flow around spheres. The micro benchmarks
// (bench_lubrication, bench_sph, bench_suspension from t = 0) do not see that cost.
//
// Counters, per state:
//   seconds_per_strain   wall seconds per unit of applied strain (the unit users plan a run in):
//                        seconds per step / (gdot dt)
//   items_per_second     particle-steps/s (spheres in LD; fluid + wall + boundary particles in
//                        SPH), all threads; per_core = that over the OpenMP thread count
//   LD:  sweeps_per_step (global_implicit: conjugate-gradient iterations), substeps_per_step (the
//   splitting integrator's work), and the shares
//        of the step: share_explicit (conservative forces at the step's start), share_sweeps
//        (implicit lubrication sweeps), share_substeps (contacts, limits, drift), share_list
//   SPH: the step's parts (bench/suspension_parts.hpp: share_* and rate_* per part)
// Speed is reported, never asserted. A state that is missing is skipped with a message naming
// the script that makes it.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <string>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "core/error.hpp"
#include "sim/checkpoint.hpp"
#include "sim/fluid_run.hpp"
#include "sim/simulation.hpp"
#include "suspension_parts.hpp"

namespace {

using namespace sphlub;

std::string states_dir() {
  const char* env = std::getenv("SPHLUB_BENCH_STATES");
  return env != nullptr ? std::string(env) : std::string(SPHLUB_BENCH_STATES_DEFAULT);
}

// The run restarted from state `name` (cached: each benchmark continues where the last stopped;
// "name#tag" is a second copy of the same state).
Run* load(const std::string& name, benchmark::State& state) {
  static std::map<std::string, std::unique_ptr<Run>> cache;
  auto& slot = cache[name];
  if (slot) return slot.get();
  const std::string path = states_dir() + "/" + name.substr(0, name.find('#')) + ".h5";
  if (!std::filesystem::exists(path)) {
    state.SkipWithError(
        ("no state " + path + ": run bench/make_states.sh " + states_dir()).c_str());
    return nullptr;
  }
  try {
    slot = restart_run(path);
  } catch (const InputError& e) {
    state.SkipWithError(
        (std::string(e.what()) + ": remake it with bench/make_states.sh " + states_dir()).c_str());
    return nullptr;
  }
  return slot.get();
}

double threads() {
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1.0;
#endif
}

// `integrator`: the state's own ("") or another integrator.type from the same state (the
// global backward-Euler solve against the sweeps), optionally with its tolerance after a colon
// ("global_implicit:1e-6" sets solve_tol, "splitting:1e-3" sweep_tol).
void BM_LubricationDynamics(benchmark::State& state, const std::string& name,
                            const std::string& integrator) {
  Run* run = load(name + (integrator.empty() ? "" : "#" + integrator), state);
  if (run == nullptr) return;
  auto& sim = dynamic_cast<Simulation&>(*run);
  if (!integrator.empty()) {
    IntegratorParams p = sim.integrator().params();
    const std::size_t colon = integrator.find(':');
    p.type = integrator.substr(0, colon);
    if (colon != std::string::npos)
      (p.type == "global_implicit" ? p.solve_tol : p.sweep_tol) =
          std::stod(integrator.substr(colon + 1));
    const long sweeps = sim.integrator().sweep_count();
    sim.integrator() = Integrator(p);
    sim.integrator().set_sweep_count(sweeps);
  }
  const Integrator::Timings t0 = sim.integrator().timings();
  double sweeps = 0.0, substeps = 0.0;
  for (auto _ : state) {
    const StepStats st = sim.step();
    sweeps += static_cast<double>(st.sweeps);
    substeps += static_cast<double>(st.substeps);
  }
  const Integrator::Timings& t = sim.integrator().timings();
  const double steps = static_cast<double>(state.iterations());
  const double n = static_cast<double>(sim.spheres().size());
  const Derived& d = sim.derived();
  state.SetItemsProcessed(static_cast<int64_t>(steps * n));
  state.counters["spheres"] = n;
  state.counters["per_core"] = benchmark::Counter(steps * n, benchmark::Counter::kIsRate);
  state.counters["sweeps_per_step"] = sweeps / steps;
  state.counters["substeps_per_step"] = substeps / steps;
  // the strain done over the time taken, inverted
  state.counters["seconds_per_strain"] = benchmark::Counter(
      steps * d.gdot * d.dt, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  const double ex = t.explicit_forces - t0.explicit_forces, sw = t.sweeps - t0.sweeps,
               sb = t.substeps - t0.substeps, nb = t.neighbors - t0.neighbors;
  const double total = ex + sw + sb + nb;
  state.counters["share_explicit"] = ex / total;
  state.counters["share_sweeps"] = sw / total;
  state.counters["share_substeps"] = sb / total;
  state.counters["share_list"] = nb / total;
}

void BM_SphSuspension(benchmark::State& state, const std::string& name) {
  Run* run = load(name, state);
  if (run == nullptr) return;
  auto& fr = dynamic_cast<FluidRun&>(*run);
  const FluidDerived& d = fr.derived();
  const double n = static_cast<double>(d.n_fluid + d.n_wall + d.n_boundary);
  const FluidRun::Timings t0 = fr.timings();
  for (auto _ : state) fr.step();
  const double steps = static_cast<double>(state.iterations());
  const double nt = threads();
  state.SetItemsProcessed(static_cast<int64_t>(steps * n));
  state.counters["particles"] = n;
  state.counters["spheres"] = static_cast<double>(d.n_spheres);
  state.counters["threads"] = nt;
  state.counters["per_core"] = benchmark::Counter(steps * n / nt, benchmark::Counter::kIsRate);
  state.counters["seconds_per_strain"] = benchmark::Counter(
      steps * d.gdot * d.dt, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  sphlub_bench::suspension_part_counters(state, t0, fr.timings(), steps * n, nt);
}

}  // namespace

BENCHMARK_CAPTURE(BM_LubricationDynamics, phi04_L16, std::string("ld_phi0.4_L16"), std::string())
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_LubricationDynamics, phi04_L16_global, std::string("ld_phi0.4_L16"),
                  std::string("global_implicit"))
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_LubricationDynamics, phi04_L32, std::string("ld_phi0.4_L32"), std::string())
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
// the seed's box: the sweeps and the global solve at a few tolerances (accuracy against time)
BENCHMARK_CAPTURE(BM_LubricationDynamics, phi04_L32_sweeps_tol1em3, std::string("ld_phi0.4_L32"),
                  std::string("splitting:1e-3"))
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_LubricationDynamics, phi04_L32_global, std::string("ld_phi0.4_L32"),
                  std::string("global_implicit"))
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_LubricationDynamics, phi04_L32_global_tol1em6, std::string("ld_phi0.4_L32"),
                  std::string("global_implicit:1e-6"))
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_LubricationDynamics, phi04_L32_global_tol1em4, std::string("ld_phi0.4_L32"),
                  std::string("global_implicit:1e-4"))
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_SphSuspension, phi04_L8, std::string("sph_phi0.4_L8"))
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_SphSuspension, phi04_L16, std::string("sph_phi0.4_L16"))
    ->Iterations(40)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_MAIN();
