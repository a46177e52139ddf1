// Checkpoint and restart: N steps, a checkpoint, a restart and N more give bitwise the final
// state and observables of 2N uninterrupted steps (shear-thinning lubrication dynamics between
// walls, Ball-Melrose with spin, repulsion, adaptive sweeps); bad checkpoint files are errors.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "io/scene.hpp"
#include "sim/checkpoint.hpp"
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
