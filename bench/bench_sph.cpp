// SPH fluid cost (src/sph): N fluid particles on a jittered simple cubic lattice (dx = 1, jitter
// +-0.2 dx, seed 3) in a fully periodic cube, quintic kernel with r_c = 4 dx, linear EOS (c = 10,
// small background), Espanol-Revenga viscosity, random velocities; skin 0.3 dx.
//   BM_SphNeighbor/N/T  FluidNeighbors rebuild (cell sort + CSR half list within r_c + skin)
//   BM_SphDensity/N/T   SphFluid::densities: list check + number density + EOS
//   BM_SphForces/N/T    SphFluid::accelerations: densities + pressure/viscous pass
//   BM_SphStep/N/T      one velocity-Verlet step (drift, accelerations, kicks; dt = 1e-3, so the
//                       list is rebuilt rarely: BM_SphNeighbor gives that cost)
//   BM_SphVerletList/N  the generic VerletList rebuild on the same particles (for comparison)
// T = OpenMP threads (1, 2). Counters: items_per_second = particle-steps (particle evaluations)
// per second, all threads together; per_core = that over T; pairs/s = listed pairs (within
// r_c + skin) per second (one visit per pass); bytes_per_particle = positions, velocities,
// accelerations, d, p (capacities) plus SphFluid::memory_bytes() (list, packed data, per-thread
// buffers), over N. N = 1e6 runs a few iterations only. Speed is reported, never asserted.
// SPHLUB_FLUID_SIMD=4 caps the pair passes at AVX2, =2 at SSE2 (default: the widest the CPU has,
// AVX-512 where present); the simd_lanes counter says which ran.
#include <benchmark/benchmark.h>

#include <cmath>
#include <iterator>
#include <map>
#include <memory>
#include <random>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "kernels/kernels.hpp"
#include "neighbor/fluid_neighbors.hpp"
#include "neighbor/verlet_list.hpp"
#include "sph/fluid.hpp"
#include "sph/fluid_pairs.hpp"

namespace {

using namespace sphlub;

struct Setup {
  Box box;
  FluidState s;
  std::unique_ptr<SphFluid<QuinticSpline>> fluid;
  std::vector<Vec3> acc;
};

void set_threads(benchmark::State& state) {
#ifdef _OPENMP
  omp_set_num_threads(static_cast<int>(state.range(1)));
#else
  if (state.range(1) != 1) state.SkipWithError("built without OpenMP");
#endif
}

Setup& setup(int n_target) {
  static std::map<int, std::unique_ptr<Setup>> cache;
  auto& slot = cache[n_target];
  if (slot) return *slot;
  // the N = 1e6 system (~1 GB) is kept alone
  for (auto it = cache.begin(); it != cache.end();)
    it = (it->first != n_target && (it->first >= 1000000 || n_target >= 1000000)) ? cache.erase(it)
                                                                                  : std::next(it);
  auto& fresh = cache[n_target];
  fresh = std::make_unique<Setup>();
  Setup& st = *fresh;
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

void counters(benchmark::State& state, std::size_t n, std::size_t pairs) {
  const double it = static_cast<double>(state.iterations()), threads = state.range(1);
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(n));
  state.counters["per_core"] =
      benchmark::Counter(it * static_cast<double>(n) / threads, benchmark::Counter::kIsRate);
  state.counters["pairs/s"] =
      benchmark::Counter(it * static_cast<double>(pairs), benchmark::Counter::kIsRate);
  state.counters["simd_lanes"] = fluid_pairs::simd_lanes();
}

void BM_SphNeighbor(benchmark::State& state) {
  Setup& st = setup(static_cast<int>(state.range(0)));
  set_threads(state);
  FluidNeighbors nb(st.fluid->kernel().support(), 0.3);
  std::vector<double> y(4 * st.s.x.size());
  nb.update(st.box, st.s.x, y.data(), 4, true);
  for (auto _ : state) {
    nb.update(st.box, st.s.x, y.data(), 4, true);
    benchmark::DoNotOptimize(nb.entries().data());
  }
  const auto n = st.s.x.size();
  counters(state, n, nb.pairs());
  state.counters["pairs_per_particle"] = static_cast<double>(nb.pairs()) / n;
  state.counters["list_bytes_per_particle"] = static_cast<double>(nb.memory_bytes()) / n;
}

void BM_SphVerletList(benchmark::State& state) {
  Setup& st = setup(static_cast<int>(state.range(0)));
  VerletList nl(st.fluid->kernel().support(), 0.3);
  nl.update(st.box, st.s.x, true);
  for (auto _ : state) {
    nl.update(st.box, st.s.x, true);
    benchmark::DoNotOptimize(nl.pairs().data());
  }
  const auto n = static_cast<int64_t>(st.s.x.size());
  state.SetItemsProcessed(state.iterations() * n);
  state.counters["list_bytes_per_particle"] = static_cast<double>(nl.memory_bytes()) / n;
}

void BM_SphDensity(benchmark::State& state) {
  Setup& st = setup(static_cast<int>(state.range(0)));
  set_threads(state);
  for (auto _ : state) {
    st.fluid->densities(st.s);
    benchmark::DoNotOptimize(st.s.d.data());
  }
  counters(state, st.s.x.size(), st.fluid->listed_pairs());
}

void BM_SphForces(benchmark::State& state) {
  Setup& st = setup(static_cast<int>(state.range(0)));
  set_threads(state);
  const std::size_t builds0 = st.fluid->neighbor_builds();
  for (auto _ : state) {
    st.fluid->accelerations(st.s, st.acc);
    benchmark::DoNotOptimize(st.acc.data());
  }
  counters(state, st.s.x.size(), 2 * st.fluid->listed_pairs());  // two passes
  state.counters["list_builds"] = static_cast<double>(st.fluid->neighbor_builds() - builds0);
}

void BM_SphStep(benchmark::State& state) {
  Setup& st = setup(static_cast<int>(state.range(0)));
  set_threads(state);
  FluidState s = st.s;
  std::vector<Vec3> acc = st.acc;
  const std::size_t builds0 = st.fluid->neighbor_builds();
  for (auto _ : state) {
    st.fluid->step(s, acc, 1e-3);
    benchmark::DoNotOptimize(acc.data());
  }
  const auto n = s.x.size();
  counters(state, n, 2 * st.fluid->listed_pairs());
  const double bytes = cap_bytes(s.x) + cap_bytes(s.v) + cap_bytes(s.d) + cap_bytes(s.p) +
                       cap_bytes(acc) + static_cast<double>(st.fluid->memory_bytes());
  state.counters["bytes_per_particle"] = bytes / static_cast<double>(n);
  state.counters["list_builds"] = static_cast<double>(st.fluid->neighbor_builds() - builds0);
}

// "/1000/" (the smoke filter) selects N = 1000 (both thread counts).
void sizes(benchmark::internal::Benchmark* b) {
  for (int threads : {1, 2})
    for (int n : {1000, 10000, 100000}) b->Args({n, threads});
  b->UseRealTime()->Unit(benchmark::kMillisecond);
}
void big(benchmark::internal::Benchmark* b) {
  for (int threads : {1, 2}) b->Args({1000000, threads});
  b->Iterations(3)->UseRealTime()->Unit(benchmark::kMillisecond);
}
BENCHMARK(BM_SphNeighbor)->Apply(sizes);
BENCHMARK(BM_SphDensity)->Apply(sizes);
BENCHMARK(BM_SphForces)->Apply(sizes);
BENCHMARK(BM_SphStep)->Apply(sizes);
BENCHMARK(BM_SphNeighbor)->Apply(big);
BENCHMARK(BM_SphDensity)->Apply(big);
BENCHMARK(BM_SphForces)->Apply(big);
BENCHMARK(BM_SphStep)->Apply(big);
BENCHMARK(BM_SphVerletList)->Arg(1000)->Arg(100000)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
