// Neighbour-list build cost: N spheres of radius 1 at volume fraction 0.4 in a periodic cube,
// cutoff 2.5 (centre distance), skin 0.2. Counters: spheres built per second (items/s), pairs per
// sphere, and bytes held by the list per sphere.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>
#include <vector>

#include "core/box.hpp"
#include "core/constants.hpp"
#include "neighbor/verlet_list.hpp"

namespace {

using sphlub::Box;
using sphlub::Vec3;

struct Packing {
  Box box;
  std::vector<Vec3> x;
};

// Non-overlapping spheres of radius 1 on a jittered simple-cubic lattice. The lattice has
// m = ceil(N^(1/3)) sites per side; N of them are picked at random (so the vacancies spread out
// instead of leaving one slab empty) and each sphere is jittered by up to half the free space
// (spacing - 2) per axis, which keeps every centre distance >= 2.
// With `shuffle_order` the sphere indices are also permuted at random, as after a long run in
// which spheres have diffused away from their initial neighbours (worse memory locality).
Packing jittered_lattice(int n, double phi, unsigned seed, bool shuffle_order = false) {
  Packing p;
  const double side = std::cbrt(n * (4.0 / 3.0) * sphlub::kPi / phi);
  p.box.length = Vec3(side, side, side);
  p.box.periodic = {true, true, true};
  const int m = static_cast<int>(std::ceil(std::cbrt(static_cast<double>(n)) - 1e-9));
  const double spacing = side / m;
  if (spacing <= 2.0) throw std::runtime_error("jittered_lattice: spheres would overlap");
  std::mt19937_64 rng(seed);
  std::vector<int> sites(static_cast<std::size_t>(m) * m * m);
  std::iota(sites.begin(), sites.end(), 0);
  std::shuffle(sites.begin(), sites.end(), rng);
  std::uniform_real_distribution<double> jitter(-0.5 * (spacing - 2.0), 0.5 * (spacing - 2.0));
  // Fresh start: indices follow the lattice order, as a simulation set up from a lattice has them.
  std::sort(sites.begin(), sites.begin() + n);
  if (shuffle_order) std::shuffle(sites.begin(), sites.begin() + n, rng);
  p.x.reserve(n);
  for (int k = 0; k < n; ++k) {
    const int s = sites[k];
    const Vec3 site((s / (m * m) + 0.5) * spacing, ((s / m) % m + 0.5) * spacing,
                    (s % m + 0.5) * spacing);
    p.x.push_back(p.box.wrap(site + Vec3(jitter(rng), jitter(rng), jitter(rng))));
  }
  return p;
}

void build_benchmark(benchmark::State& state, bool shuffle_order) {
  const int n = static_cast<int>(state.range(0));
  const Packing p = jittered_lattice(n, 0.4, 42, shuffle_order);
  sphlub::VerletList list(2.5, 0.2);
  list.update(p.box, p.x);  // warm the scratch buffers: steady-state rebuild cost
  for (auto _ : state) {
    list.update(p.box, p.x, /*force=*/true);
    benchmark::DoNotOptimize(list.pairs().data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(n));
  state.counters["pairs_per_sphere"] = static_cast<double>(list.pairs().size()) / n;
  state.counters["bytes_per_sphere"] = static_cast<double>(list.memory_bytes()) / n;
}
void BM_NeighborBuild(benchmark::State& state) {
  build_benchmark(state, false);
}
void BM_NeighborBuildShuffled(benchmark::State& state) {
  build_benchmark(state, true);
}
// UseRealTime adds "/real_time" to the name, so "/1000/" (the smoke filter) selects N = 1000.
BENCHMARK(BM_NeighborBuild)
    ->Arg(1000)
    ->Arg(10000)
    ->Arg(100000)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NeighborBuildShuffled)
    ->Arg(1000)
    ->Arg(10000)
    ->Arg(100000)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// The per-step cost when no rebuild is due: the displacement check alone.
void BM_NeighborCheck(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Packing p = jittered_lattice(n, 0.4, 42);
  sphlub::VerletList list(2.5, 0.2);
  list.update(p.box, p.x);
  for (auto _ : state) benchmark::DoNotOptimize(list.update(p.box, p.x));
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(n));
}
BENCHMARK(BM_NeighborCheck)
    ->Arg(1000)
    ->Arg(10000)
    ->Arg(100000)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
