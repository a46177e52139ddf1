// sphlub against LAMMPS `pair_style lubricate`, same configurations, same program run, one core.
//
// Configuration: N spheres of radius 1 at phi = 0.4 in a fully periodic cube (sphlub's packing,
// seed 1), velocities and spins uniform in [-1, 1] per component (seed 7). Physics: lubrication
// with h_min = 1e-4 a and h_cut = 0.5 a (LAMMPS cutinner 2.0001, cutoff 2.5, mu = 1, flagfld 0),
// model `squeeze` (LAMMPS flaglog 0) or `ball_melrose` (flaglog 1); no repulsion, no walls (LAMMPS
// has no sphere-wall lubrication). Both neighbour lists use a skin of 0.3 a, checked every step.
//   BM_Lammps/<model>/N         `run 10 pre no post no` with fix nve/sphere, dt 1e-7 (explicit
//                               step: pair forces, ghost update, list check, integration).
//   BM_SphlubForce/<model>/N    one lubrication force pass (Simulation::evaluate()).
//   BM_SphlubExplicit/<model>/N one `explicit` step (force pass, velocity Verlet, list check): the
//                               same algorithm as LAMMPS's step.
//   BM_SphlubSplitting/<model>/N one `splitting` step (implicit sweeps, adaptive count).
// After the runs a table gives seconds per sphere-step and the ratio LAMMPS / sphlub (> 1: sphlub
// faster). Speed is reported, never asserted.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include "core/constants.hpp"
#include "io/scene.hpp"
#include "reference/drivers/lammps_session.hpp"
#include "setup/build_spheres.hpp"
#include "sim/simulation.hpp"

namespace {

using sphlub::flatten;
using sphlub::LammpsSession;
using sphlub::Simulation;
using sphlub::Spheres;
using sphlub::Vec3;

constexpr double kPhi = 0.4;
constexpr double kDt = 1e-7;
constexpr int kLammpsStepsPerIteration = 10;

double box_side(int n) {
  return std::cbrt(n * (4.0 / 3.0) * sphlub::kPi / kPhi);
}

std::string num(double v) {
  return sphlub::lammps_number(v);
}

std::string scene_text(int n, const std::string& model, const std::string& integrator) {
  const std::string l = num(box_side(n));
  return "title = \"bench_vs_lammps\"\n[box]\nlength = [" + l + ", " + l + ", " + l +
         "]\nperiodic = [true, true, true]\n[spheres]\nphi = " + num(kPhi) +
         "\nseed = 1\nvelocities = \"zero\"\n[[effects]]\ntype = \"lubrication\"\nmodel = \"" +
         model + "\"\nh_cut = 0.5\nh_min = 1e-4\n[neighbor]\nskin = 0.3\n[integrator]\ntype = \"" +
         integrator + "\"\ndt = " + num(kDt) + "\n[run]\nsteps = 1\n[output]\nprogress = false\n";
}

// The packed configuration with random velocities and spins, built once per N.
const Spheres& configuration(int n) {
  static std::map<int, Spheres> cache;
  auto it = cache.find(n);
  if (it != cache.end()) return it->second;
  const sphlub::Scene scene =
      sphlub::parse_scene(scene_text(n, "squeeze", "explicit"), "<bench>", "");
  Spheres s = sphlub::build_spheres(scene);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (std::size_t i = 0; i < s.size(); ++i) {
    s.v[i] = Vec3(u(rng), u(rng), u(rng));
    s.omega[i] = Vec3(u(rng), u(rng), u(rng));
  }
  return cache.emplace(n, std::move(s)).first->second;
}

Simulation& sphlub_sim(int n, const std::string& model, const std::string& integrator) {
  static std::map<std::tuple<int, std::string, std::string>, std::unique_ptr<Simulation>> cache;
  auto& slot = cache[{n, model, integrator}];
  if (!slot) {
    const sphlub::Scene scene =
        sphlub::parse_scene(scene_text(n, model, integrator), "<bench>", "");
    slot = std::make_unique<Simulation>(scene, configuration(n));
  }
  return *slot;
}

// One serial LAMMPS instance per (N, model) holding the same configuration.
LammpsSession& lammps(int n, const std::string& model) {
  static std::map<std::pair<int, std::string>, std::unique_ptr<LammpsSession>> cache;
  auto& slot = cache[{n, model}];
  if (slot) return *slot;
  slot = std::make_unique<LammpsSession>(
      "bench_vs_lammps",
      (std::filesystem::temp_directory_path() / "sphlub_bench_vs_lammps.log").string());
  LammpsSession& l = *slot;
  const Spheres& s = configuration(n);
  const std::string side = num(box_side(n));
  for (const std::string& c : {std::string("units lj"), std::string("atom_style sphere"),
                               std::string("atom_modify map array"), std::string("boundary p p p"),
                               std::string("comm_modify vel yes"),
                               "region box block 0 " + side + " 0 " + side + " 0 " + side,
                               std::string("create_box 1 box")})
    l.cmd(c);
  const std::vector<double> x = flatten(s.x), v = flatten(s.v);
  std::vector<int> type(s.size(), 1);
  lammps_create_atoms(l.handle(), static_cast<int>(s.size()), nullptr, type.data(), x.data(),
                      v.data(), nullptr, 0);
  l.check("lammps_create_atoms");
  l.cmd("set type 1 diameter 2.0");
  l.cmd("set type 1 density 1.0");
  l.scatter("omega", 3, flatten(s.omega));
  l.cmd(std::string("pair_style lubricate 1.0 ") + (model == "squeeze" ? "0" : "1") +
        " 0 2.0001 2.5");
  l.cmd("pair_coeff * *");
  l.cmd("neighbor 0.3 bin");
  l.cmd("neigh_modify every 1 delay 0 check yes");
  l.cmd("fix move all nve/sphere");
  l.cmd("timestep " + num(kDt));
  l.cmd("run 0");
  return l;
}

// Seconds per sphere-step of each benchmark, for the ratio table.
std::map<std::tuple<std::string, std::string, int>, double>& timings() {
  static std::map<std::tuple<std::string, std::string, int>, double> t;
  return t;
}

template <class F>
void timed_loop(benchmark::State& state, const std::string& what, const std::string& model, int n,
                int steps_per_iteration, F body) {
  body();  // warm: caches, adaptive sweep count
  const auto t0 = std::chrono::steady_clock::now();
  for (auto _ : state) {
    body();
    benchmark::ClobberMemory();
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double sphere_steps = static_cast<double>(state.iterations()) * steps_per_iteration * n;
  state.SetItemsProcessed(static_cast<int64_t>(sphere_steps));
  state.counters["s_per_sphere_step"] = s / sphere_steps;
  timings()[{what, model, n}] = s / sphere_steps;
}

void BM_Lammps(benchmark::State& state, const std::string& model) {
  const int n = static_cast<int>(state.range(0));
  LammpsSession& l = lammps(n, model);
  const std::string run = "run " + std::to_string(kLammpsStepsPerIteration) + " pre no post no";
  timed_loop(state, "lammps_step", model, n, kLammpsStepsPerIteration, [&] { l.cmd(run); });
}

void BM_SphlubForce(benchmark::State& state, const std::string& model) {
  const int n = static_cast<int>(state.range(0));
  Simulation& sim = sphlub_sim(n, model, "explicit");
  timed_loop(state, "sphlub_force", model, n, 1, [&] { sim.evaluate(); });
  state.counters["pairs"] = static_cast<double>(sim.force_field().components[0].pair_count);
}

void BM_SphlubExplicit(benchmark::State& state, const std::string& model) {
  const int n = static_cast<int>(state.range(0));
  Simulation& sim = sphlub_sim(n, model, "explicit");
  timed_loop(state, "sphlub_explicit_step", model, n, 1, [&] { sim.step(); });
}

void BM_SphlubSplitting(benchmark::State& state, const std::string& model) {
  const int n = static_cast<int>(state.range(0));
  Simulation& sim = sphlub_sim(n, model, "splitting");
  double sweeps = 0.0;
  timed_loop(state, "sphlub_splitting_step", model, n, 1,
             [&] { sweeps += static_cast<double>(sim.step().sweeps); });
  state.counters["sweeps_per_step"] = sweeps / static_cast<double>(state.iterations() + 1);
}

void sizes(benchmark::internal::Benchmark* b) {
  b->Arg(1000)->Arg(10000)->Arg(100000)->UseRealTime()->Unit(benchmark::kMillisecond);
}

const bool kRegistered = [] {
  for (const std::string model : {"squeeze", "ball_melrose"}) {
    sizes(benchmark::RegisterBenchmark(("BM_Lammps/" + model).c_str(), BM_Lammps, model));
    sizes(benchmark::RegisterBenchmark(("BM_SphlubForce/" + model).c_str(), BM_SphlubForce, model));
    sizes(benchmark::RegisterBenchmark(("BM_SphlubExplicit/" + model).c_str(), BM_SphlubExplicit,
                                       model));
    sizes(benchmark::RegisterBenchmark(("BM_SphlubSplitting/" + model).c_str(), BM_SphlubSplitting,
                                       model));
  }
  return true;
}();

void print_ratios() {
  const auto& t = timings();
  std::printf("\nLAMMPS pair lubricate + fix nve/sphere vs sphlub, s per sphere-step (1 core)\n");
  std::printf("%-13s %7s %11s %11s %7s %11s %7s %11s %7s\n", "model", "N", "lammps_step",
              "sph_force", "ratio", "sph_expl", "ratio", "sph_split", "ratio");
  for (const std::string model : {"squeeze", "ball_melrose"}) {
    for (int n : {1000, 10000, 100000}) {
      auto get = [&](const char* w) {
        auto it = t.find({w, model, n});
        return it == t.end() ? std::nan("") : it->second;
      };
      const double l = get("lammps_step"), f = get("sphlub_force"), e = get("sphlub_explicit_step"),
                   s = get("sphlub_splitting_step");
      if (std::isnan(l)) continue;
      std::printf("%-13s %7d %11.3e %11.3e %7.2f %11.3e %7.2f %11.3e %7.2f\n", model.c_str(), n, l,
                  f, l / f, e, l / e, s, l / s);
    }
  }
  std::printf("ratio = LAMMPS time / sphlub time (> 1: sphlub faster)\n");
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  print_ratios();
  return 0;
}
