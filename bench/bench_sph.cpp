// SPH fluid cost (src/sph): N fluid particles on a jittered simple cubic lattice (dx = 1, jitter
// +-0.2 dx, seed 3) in a fully periodic cube, quintic kernel with r_c = 4 dx, linear EOS (c = 10,
// small background), Espanol-Revenga viscosity, random velocities. One thread (no OpenMP yet).
//   BM_SphNeighbor/N  VerletList rebuild (cutoff r_c, skin 0.3 dx)
//   BM_SphDensity/N   number-density pass
//   BM_SphForces/N    SphFluid::accelerations: density + EOS + fused pressure/viscous pass
//   BM_SphStep/N      one velocity-Verlet step (list check, drift, accelerations, kicks)
// Counters: items/s = particle-steps (particle-evaluations) per second; pairs/s = listed pairs
// per second; bytes_per_particle = positions, velocities, d, p, accelerations and the pair list
// (capacities) over N. Speed is reported, never asserted.
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <memory>
#include <random>

#include "kernels/kernels.hpp"
#include "neighbor/verlet_list.hpp"
#include "sph/fluid.hpp"
#include "sph/sph_pressure.hpp"

namespace {

using namespace sphlub;

struct Setup {
  Box box;
  FluidState s;
  std::unique_ptr<SphFluid<QuinticSpline>> fluid;
  std::vector<Vec3> acc;
};

Setup& setup(int n_target) {
  static std::map<int, std::unique_ptr<Setup>> cache;
  auto& slot = cache[n_target];
  if (slot) return *slot;
  slot = std::make_unique<Setup>();
  Setup& st = *slot;
  const int n = static_cast<int>(std::lround(std::cbrt(static_cast<double>(n_target))));
  const double dx = 1.0;
  st.box.length = Vec3::Constant(n * dx);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.2, 0.2), uv(-0.1, 0.1);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        st.s.x.push_back(st.box.wrap(Vec3(i + 0.5 + u(rng), j + 0.5 + u(rng), k + 0.5 + u(rng))));
        st.s.v.emplace_back(uv(rng), uv(rng), uv(rng));
      }
  FluidParams fp;
  fp.mass = 1.0;
  fp.eta = 0.1;
  fp.eos.c = 10.0;
  fp.eos.rho_ref = 1.0;
  fp.eos.p_background = 0.01;
  st.fluid =
      std::make_unique<SphFluid<QuinticSpline>>(fp, QuinticSpline(4.0 * dx / 3.0), st.box, dx);
  st.fluid->accelerations(st.s, st.acc);
  return st;
}

template <class T>
double cap_bytes(const std::vector<T>& v) {
  return static_cast<double>(v.capacity() * sizeof(T));
}

void BM_SphNeighbor(benchmark::State& state) {
  Setup& st = setup(static_cast<int>(state.range(0)));
  VerletList nl(st.fluid->kernel().support(), 0.3);
  nl.update(st.box, st.s.x, true);
  for (auto _ : state) {
    nl.update(st.box, st.s.x, true);
    benchmark::DoNotOptimize(nl.pairs().data());
  }
  const auto n = static_cast<int64_t>(st.s.x.size());
  state.SetItemsProcessed(state.iterations() * n);
  state.counters["pairs_per_particle"] = static_cast<double>(nl.pairs().size()) / n;
  state.counters["list_bytes_per_particle"] = static_cast<double>(nl.memory_bytes()) / n;
}

void BM_SphDensity(benchmark::State& state) {
  Setup& st = setup(static_cast<int>(state.range(0)));
  VerletList nl(st.fluid->kernel().support(), 0.3);
  nl.update(st.box, st.s.x, true);
  std::vector<double> d;
  for (auto _ : state) {
    sph_number_density(st.box, st.s.x, nl.pairs(), st.fluid->kernel(), d);
    benchmark::DoNotOptimize(d.data());
  }
  const auto n = static_cast<int64_t>(st.s.x.size());
  state.SetItemsProcessed(state.iterations() * n);
  state.counters["pairs/s"] = benchmark::Counter(
      static_cast<double>(nl.pairs().size()) * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate);
}

void BM_SphForces(benchmark::State& state) {
  Setup& st = setup(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    st.fluid->accelerations(st.s, st.acc);
    benchmark::DoNotOptimize(st.acc.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(st.s.x.size()));
}

void BM_SphStep(benchmark::State& state) {
  Setup& st = setup(static_cast<int>(state.range(0)));
  FluidState s = st.s;
  std::vector<Vec3> acc = st.acc;
  for (auto _ : state) {
    st.fluid->step(s, acc, 1e-3);
    benchmark::DoNotOptimize(acc.data());
  }
  const auto n = static_cast<int64_t>(s.x.size());
  state.SetItemsProcessed(state.iterations() * n);
  VerletList nl(st.fluid->kernel().support(), 0.3);
  nl.update(st.box, s.x, true);
  const double bytes = cap_bytes(s.x) + cap_bytes(s.v) + cap_bytes(s.d) + cap_bytes(s.p) +
                       cap_bytes(acc) + static_cast<double>(nl.memory_bytes());
  state.counters["bytes_per_particle"] = bytes / static_cast<double>(n);
}

// "/1000/" (the smoke filter) selects N = 1000.
void sizes(benchmark::internal::Benchmark* b) {
  b->Arg(1000)->Arg(10000)->Arg(100000)->UseRealTime()->Unit(benchmark::kMillisecond);
}
BENCHMARK(BM_SphNeighbor)->Apply(sizes);
BENCHMARK(BM_SphDensity)->Apply(sizes);
BENCHMARK(BM_SphForces)->Apply(sizes);
BENCHMARK(BM_SphStep)->Apply(sizes);

}  // namespace

BENCHMARK_MAIN();
