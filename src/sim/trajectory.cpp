#include "sim/trajectory.hpp"

#include <filesystem>

#include "sim/checkpoint.hpp"

namespace sphlub {

TrajectoryWriter::TrajectoryWriter(const std::string& dir, const Run& run)
    : h5_((std::filesystem::path(dir) / "trajectory.h5").string()),
      xdmf_((std::filesystem::path(dir) / "trajectory.xdmf").string()),
      every_(run.scene().output.trajectory_every) {
  const Spheres* s = run.frame_spheres();
  const std::vector<std::int64_t> species = run.fluid_species();
  has_fluid_ = !species.empty();
  std::error_code ec;
  if (run.loop_started() && std::filesystem::exists(h5_, ec)) {
    w_ = H5mdTrajectory::reopen(h5_, run.trajectory_box(), run.step_count(),
                                s ? static_cast<long>(s->size()) : -1,
                                species.empty() ? -1 : static_cast<long>(species.size()));
    continued_ = true;
    last_frame_step_ = run.step_count();  // the checkpoint's frame, if any, is in the file
    w_->write_xdmf(xdmf_);
  } else {
    w_ = std::make_unique<H5mdTrajectory>(h5_, run.trajectory_box(), s, species,
                                          run.scene().source_text, run.describe());
  }
}

void TrajectoryWriter::frame(const Run& run) {
  if (run.step_count() == last_frame_step_) return;
  last_frame_step_ = run.step_count();
  if (const Spheres* s = run.frame_spheres()) w_->write_spheres(run.step_count(), run.time(), *s);
  if (has_fluid_) {
    FluidFrame fr;
    run.fluid_frame(fr);
    w_->write_fluid(run.step_count(), run.time(), fr.x, fr.v, fr.density, fr.pressure);
  }
  for (const Observable& o : run.observables())
    w_->write_observable(o.name, run.step_count(), run.time(), o.value, o.dims, o.unit);
  w_->flush();
  w_->write_xdmf(xdmf_);
}

void TrajectoryWriter::on_start(const Run& run) {
  frame(run);
}

void TrajectoryWriter::on_step(const Run& run, long k) {
  if (every_ > 0 && k % every_ == 0) frame(run);
}

void TrajectoryWriter::on_end(const Run& run) {
  frame(run);
  w_->flush();
}

CheckpointWriter::CheckpointWriter(const std::string& dir, long every)
    : path_((std::filesystem::path(dir) / "checkpoint.h5").string()), every_(every) {}

void CheckpointWriter::on_step(const Run& run, long k) {
  if (every_ > 0 && k % every_ == 0) write_checkpoint(path_, run);
}

}  // namespace sphlub
