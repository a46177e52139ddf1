// Checkpoint and restart: N steps, a checkpoint, a restart and N more give bitwise the final
// state and observables of 2N uninterrupted steps (shear-thinning lubrication dynamics between
// walls, Ball-Melrose with spin, repulsion, adaptive sweeps), of the SPH fluid alone (Couette
// start-up) and of the SPH suspension (fluid, walls, spheres and their boundary particles); bad
// checkpoint files and checkpoints of another mode are errors.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "io/scene.hpp"
#include "sim/checkpoint.hpp"
#include "sim/fluid_run.hpp"
#include "sim/simulation.hpp"

using namespace sphlub;

namespace {

Scene test_scene() {
  return parse_scene(R"(
title = "checkpoint test"
[box]
length = [10.0, 10.0, 10.0]
periodic = [true, true, false]
[walls]
enabled = true
gdot_star = 100.0
[spheres]
phi = 0.4
seed = 3
[solvent]
rheology = "power_law_cutoff"
gdot_c_star = 1000.0
m = 0.35
[[effects]]
type = "lubrication"
[[effects]]
type = "repulsion"
[integrator]
strain_per_step = 2e-4
[run]
steps = 600
transient_strain = 0.02
[output]
every = 20
progress = false
)",
                     "<checkpoint test>", "");
}

void expect_same_spheres(const Spheres& a, const Spheres& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.x[i], b.x[i]) << i;
    ASSERT_EQ(a.v[i], b.v[i]) << i;
    ASSERT_EQ(a.omega[i], b.omega[i]) << i;
    ASSERT_EQ(a.image[i], b.image[i]) << i;
    ASSERT_EQ(a.orientation[i], b.orientation[i]) << i;
  }
}

}  // namespace

TEST(Checkpoint, RestartContinuesBitForBit) {
  const Scene sc = test_scene();
  Simulation whole(sc);
  const RunResult r_whole = whole.run(nullptr);
  ASSERT_FALSE(r_whole.interrupted);

  Simulation first(sc);
  first.set_stop(nullptr, 300);
  const RunResult r_first = first.run(nullptr);
  ASSERT_TRUE(r_first.interrupted);
  ASSERT_EQ(r_first.steps_done, 300);
  const std::string path =
      (std::filesystem::temp_directory_path() / "sphlub_test_checkpoint.h5").string();
  write_checkpoint(path, first);
  auto second = restart_from_checkpoint(path);
  EXPECT_EQ(second->step_count(), 300);
  const RunResult r_second = second->run(nullptr);
  std::filesystem::remove(path);

  expect_same_spheres(whole.spheres(), second->spheres());
  EXPECT_EQ(whole.time(), second->time());
  ASSERT_EQ(r_whole.series.size(), r_second.series.size());
  for (std::size_t q = 0; q < r_whole.series.size(); ++q) {
    EXPECT_EQ(r_whole.series[q].step, r_second.series[q].step);
    EXPECT_EQ(r_whole.series[q].sigma_particles, r_second.series[q].sigma_particles) << q;
    EXPECT_EQ(r_whole.series[q].gdot_eff, r_second.series[q].gdot_eff) << q;
  }
  EXPECT_EQ(r_whole.eta_r, r_second.eta_r);
  EXPECT_EQ(r_whole.eta_r_err, r_second.eta_r_err);
  EXPECT_EQ(r_whole.momentum_residual, r_second.momentum_residual);
  EXPECT_EQ(r_whole.min_gap, r_second.min_gap);
  ASSERT_EQ(r_whole.gap_samples.size(), r_second.gap_samples.size());
  for (std::size_t q = 0; q < r_whole.gap_samples.size(); ++q)
    EXPECT_EQ(r_whole.gap_samples[q].gdot_loc, r_second.gap_samples[q].gdot_loc);
  ASSERT_EQ(r_whole.profile.vx_mean.size(), r_second.profile.vx_mean.size());
  for (std::size_t b = 0; b < r_whole.profile.vx_mean.size(); ++b) {
    const double u = r_whole.profile.vx_mean[b], w = r_second.profile.vx_mean[b];
    EXPECT_TRUE(u == w || (std::isnan(u) && std::isnan(w))) << b;  // empty bins are NaN
  }
  EXPECT_EQ(r_whole.profile.fit_slope, r_second.profile.fit_slope);
  for (std::size_t c = 0; c < r_whole.stress_component.size(); ++c)
    EXPECT_EQ(r_whole.stress_component[c], r_second.stress_component[c]);
}

TEST(Checkpoint, BadFilesAreInputErrors) {
  const std::string path =
      (std::filesystem::temp_directory_path() / "sphlub_not_a_checkpoint.h5").string();
  {
    std::ofstream f(path);
    f << "not hdf5";
  }
  EXPECT_THROW(restart_from_checkpoint(path), InputError);
  EXPECT_THROW(restart_from_checkpoint(path + ".missing"), InputError);
  std::filesystem::remove(path);
}

namespace {

bool same(double u, double w) {
  return u == w || (std::isnan(u) && std::isnan(w));
}

// Runs `sc` straight, and again stopped at `stop` + checkpoint + restart; the two must agree bit
// for bit: every particle's state and last acceleration, the spheres, every sample and profile.
void expect_sph_restart_bitwise(const Scene& sc, long stop) {
  FluidRun whole(sc);
  const FluidRunResult r_whole = whole.run(nullptr);
  ASSERT_FALSE(r_whole.interrupted);

  FluidRun first(sc);
  first.set_stop(nullptr, stop);
  const FluidRunResult r_first = first.run(nullptr);
  ASSERT_TRUE(r_first.interrupted);
  ASSERT_EQ(r_first.steps_done, stop);
  const std::string path =
      (std::filesystem::temp_directory_path() / "sphlub_test_checkpoint_sph.h5").string();
  write_checkpoint(path, first);
  std::unique_ptr<Run> run = restart_run(path);
  std::filesystem::remove(path);
  auto* second = dynamic_cast<FluidRun*>(run.get());
  ASSERT_NE(second, nullptr);
  EXPECT_EQ(second->step_count(), stop);
  EXPECT_STREQ(second->mode(), whole.mode());
  const FluidRunResult r_second = second->run(nullptr);
  ASSERT_FALSE(r_second.interrupted);
  EXPECT_EQ(r_second.steps_done, whole.step_count());

  EXPECT_EQ(whole.time(), second->time());
  const FluidState &a = whole.state(), &b = second->state();
  ASSERT_EQ(a.x.size(), b.x.size());
  for (std::size_t i = 0; i < a.x.size(); ++i) {
    ASSERT_EQ(a.x[i], b.x[i]) << i;
    ASSERT_EQ(a.v[i], b.v[i]) << i;
    ASSERT_EQ(a.d[i], b.d[i]) << i;
    ASSERT_EQ(a.p[i], b.p[i]) << i;
    ASSERT_EQ(whole.accelerations()[i], second->accelerations()[i]) << i;
  }
  expect_same_spheres(whole.spheres(), second->spheres());
  ASSERT_EQ(r_whole.series.size(), r_second.series.size());
  for (std::size_t q = 0; q < r_whole.series.size(); ++q) {
    const FluidSample &u = r_whole.series[q], &w = r_second.series[q];
    EXPECT_EQ(u.step, w.step);
    EXPECT_EQ(u.kinetic, w.kinetic) << q;
    EXPECT_EQ(u.density_dev, w.density_dev) << q;
    EXPECT_EQ(u.sigma[0], w.sigma[0]) << q;
    EXPECT_EQ(u.sigma[1], w.sigma[1]) << q;
    EXPECT_TRUE(same(u.eta_r, w.eta_r)) << q;
    EXPECT_EQ(u.min_gap, w.min_gap) << q;
  }
  ASSERT_EQ(r_whole.profiles.size(), r_second.profiles.size());
  for (std::size_t q = 0; q < r_whole.profiles.size(); ++q)
    for (std::size_t l = 0; l < r_whole.profiles[q].value.size(); ++l) {
      const double u = r_whole.profiles[q].value[l], w = r_second.profiles[q].value[l];
      EXPECT_TRUE(same(u, w)) << q << " " << l;
    }
  EXPECT_TRUE(same(r_whole.profile_error, r_second.profile_error));
  EXPECT_TRUE(same(r_whole.eta_r, r_second.eta_r));
  EXPECT_EQ(r_whole.min_gap, r_second.min_gap);
  ASSERT_EQ(r_whole.gap_samples.size(), r_second.gap_samples.size());
  for (std::size_t q = 0; q < r_whole.gap_samples.size(); ++q)
    EXPECT_EQ(r_whole.gap_samples[q].gdot_loc, r_second.gap_samples[q].gdot_loc);
  EXPECT_EQ(r_whole.warnings.unconverged_sweeps, r_second.warnings.unconverged_sweeps);
}

}  // namespace

// The SPH fluid alone: plane Couette start-up, stopped between two samples and between two
// neighbour-list builds (the restart rebuilds the list from the positions of its last build).
TEST(Checkpoint, SphFluidRestartContinuesBitForBit) {
  const Scene sc =
      load_scene("sph_couette", {"run.steps=50", "output.every=20", "output.progress=false"});
  expect_sph_restart_bitwise(sc, 27);
}

// The SPH suspension: fluid, walls, spheres (and their boundary particles), lubrication and
// repulsion by the splitting integrator, under shear.
TEST(Checkpoint, SphSuspensionRestartContinuesBitForBit) {
  const Scene sc = load_scene(
      "sph_suspension",
      {"box.length=[7.0, 7.0, 7.0]", "spheres.phi=0.2", "spheres.seed=3", "spheres.min_gap=0.1",
       "run.steps=24", "run.transient_strain=0", "output.every=5", "output.progress=false"});
  expect_sph_restart_bitwise(sc, 13);
}

// A checkpoint of one mode does not restart as another, and restart_run refuses a truncated file.
TEST(Checkpoint, ForeignAndTruncatedCheckpointsAreRefused) {
  const Scene sc = load_scene("sph_couette", {"run.steps=4", "output.progress=false"});
  FluidRun run(sc);
  run.set_stop(nullptr, 2);
  run.run(nullptr);
  const std::string path =
      (std::filesystem::temp_directory_path() / "sphlub_test_checkpoint_fluid.h5").string();
  write_checkpoint(path, run);
  try {
    restart_from_checkpoint(path);
    ADD_FAILURE() << "an SPH checkpoint restarted as lubrication dynamics";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sph_fluid"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(restart_run(path));
  const auto size = std::filesystem::file_size(path);
  std::filesystem::resize_file(path, size / 2);
  EXPECT_THROW(restart_run(path), InputError);
  std::filesystem::remove(path);
}
