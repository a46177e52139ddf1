#include "sim/trajectory.hpp"

#include <filesystem>

#include "observables/rheometry.hpp"
#include "sim/checkpoint.hpp"
#include "sim/report.hpp"

namespace sphlub {

namespace {
constexpr double kFlushSeconds = 5.0;
}

TrajectoryWriter::TrajectoryWriter(const std::string& dir, const Simulation& sim,
                                   const std::string& stem)
    : h5_((std::filesystem::path(dir) / (stem + ".h5")).string()),
      xdmf_((std::filesystem::path(dir) / (stem + ".xdmf")).string()),
      every_(sim.scene().output.trajectory_every) {
  w_ = std::make_unique<H5mdWriter>(h5_, sim.geometry().box, sim.spheres(), sim.scene().source_text,
                                    describe_text(sim));
  last_flush_ = std::chrono::steady_clock::now();
}

void TrajectoryWriter::frame(const Simulation& sim) {
  if (sim.step_count() == last_frame_step_) return;
  last_frame_step_ = sim.step_count();
  w_->write_spheres(sim.step_count(), sim.time(), sim.spheres());
  w_->flush();
  w_->write_xdmf(xdmf_);
  last_flush_ = std::chrono::steady_clock::now();
}

void TrajectoryWriter::on_start(const Simulation& sim) {
  frame(sim);
}

void TrajectoryWriter::on_step(const Simulation& sim, long k) {
  if (every_ > 0 && k % every_ == 0) frame(sim);
}

void TrajectoryWriter::on_sample(const Simulation& sim, const Sample& s) {
  const double eta0 = sim.scene().solvent.eta0;
  const double vol = sim.geometry().box.volume();
  auto scalar = [&](const std::string& name, double v, const std::string& unit) {
    w_->write_observable(name, s.step, s.time, {v}, {}, unit);
  };
  scalar("strain", s.strain, "1");
  scalar("sigma_xz_particles", s.sigma_particles, "F0/a^2");
  scalar("gdot_eff", s.gdot_eff, "F0/(eta0 a^2)");
  scalar("eta_r", s.gdot_eff != 0.0 ? 1.0 + s.sigma_particles / (eta0 * s.gdot_eff) : 0.0, "1");
  scalar("min_gap", s.min_gap, "a");
  scalar("sweeps_per_step", s.sweeps, "1");
  scalar("substeps_per_step", s.substeps, "1");
  scalar("kinetic_energy", s.kinetic, "F0 a");
  const auto& comps = sim.force_field().components;
  Vec3 fw0 = Vec3::Zero(), fw1 = Vec3::Zero();
  for (std::size_t c = 0; c < comps.size() && c < s.sigma.size(); ++c) {
    scalar("sigma_xz_" + comps[c].name, s.sigma[c], "F0/a^2");
    const Mat3 st = comps[c].stress(vol);
    std::vector<double> flat;
    for (int r = 0; r < 3; ++r)
      for (int q = 0; q < 3; ++q) flat.push_back(st(r, q));
    w_->write_observable("stress_" + comps[c].name, s.step, s.time, flat, {3, 3}, "F0/a^2");
    fw0 += comps[c].wall_force[0];
    fw1 += comps[c].wall_force[1];
  }
  if (sim.geometry().walls.enabled) {
    w_->write_observable("wall_force_bottom", s.step, s.time, {fw0.x(), fw0.y(), fw0.z()}, {3},
                         "F0");
    w_->write_observable("wall_force_top", s.step, s.time, {fw1.x(), fw1.y(), fw1.z()}, {3}, "F0");
  }
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - last_flush_).count() > kFlushSeconds) {
    w_->flush();
    last_flush_ = now;
  }
}

void TrajectoryWriter::on_end(const Simulation& sim) {
  frame(sim);
  w_->flush();
}

CheckpointWriter::CheckpointWriter(const std::string& dir, long every)
    : path_((std::filesystem::path(dir) / "checkpoint.h5").string()), every_(every) {}

void CheckpointWriter::on_step(const Simulation& sim, long k) {
  if (every_ > 0 && k % every_ == 0) write_checkpoint(path_, sim);
}

}  // namespace sphlub
