// Observers of a run (sim/run.hpp) that write files while it goes.
//
// TrajectoryWriter: `trajectory.h5` (H5MD, io/h5md.hpp) with a frame of the run's particles at
// the start, every output.trajectory_every steps and at the end (the spheres of a lubrication
// run, the SPH particles of a fluid run, both groups for an SPH suspension) and the mode's
// observables at the same steps (Run::observables: one entry per frame, which is what
// MDAnalysis's H5MD reader expects; every sample is in timeseries.csv), and `trajectory.xdmf`
// (ParaView) rewritten after each frame. The file is flushed after every frame, so a killed run
// loses at most what came after the last frame. A run continued from a checkpoint appends to the
// same file: what the stopped run wrote after its checkpoint is dropped first, so no frame
// appears twice and the steps keep increasing.
//
// CheckpointWriter: `checkpoint.h5` every `every` steps (replaced atomically).
#pragma once
#include <memory>
#include <string>

#include "io/h5md.hpp"
#include "sim/run.hpp"

namespace sphlub {

class TrajectoryWriter final : public RunObserver {
 public:
  // Output files trajectory.h5 and trajectory.xdmf go into `dir` (created by the caller). A run
  // that continues a checkpoint (run.loop_started()) reopens an existing trajectory.h5 there and
  // continues it; without one it starts a new file.
  TrajectoryWriter(const std::string& dir, const Run& run);
  void on_start(const Run& run) override;
  void on_step(const Run& run, long k) override;
  void on_end(const Run& run) override;
  const std::string& h5_path() const { return h5_; }
  // Whether the file was continued from an earlier run (restart) rather than created.
  bool continued() const { return continued_; }

 private:
  void frame(const Run& run);
  std::string h5_, xdmf_;
  std::unique_ptr<H5mdTrajectory> w_;
  long every_;
  long last_frame_step_ = -1;
  bool continued_ = false;
  bool has_fluid_ = false;  // the run has SPH particles (their species are fixed for the run)
};

class CheckpointWriter final : public RunObserver {
 public:
  CheckpointWriter(const std::string& dir, long every);
  void on_step(const Run& run, long k) override;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  long every_;
};

}  // namespace sphlub
