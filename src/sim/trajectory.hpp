// Writes a run's trajectory while it goes: `trajectory.h5` (H5MD, io/h5md.hpp) with a sphere
// frame at the start, every output.trajectory_every steps and at the end, the observables at
// every sample, and `trajectory.xdmf` (ParaView) rewritten after each frame. The file is flushed
// after every frame and at least every few seconds of samples, so a killed run loses at most
// what came after the last flush.
#pragma once
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "io/h5md.hpp"
#include "sim/simulation.hpp"

namespace sphlub {

class TrajectoryWriter final : public RunObserver {
 public:
  // Output files `stem`.h5 and `stem`.xdmf go into `dir` (created by the caller).
  TrajectoryWriter(const std::string& dir, const Simulation& sim,
                   const std::string& stem = "trajectory");
  void on_start(const Simulation& sim) override;
  void on_step(const Simulation& sim, long k) override;
  void on_sample(const Simulation& sim, const Sample& s) override;
  void on_end(const Simulation& sim) override;
  const std::string& h5_path() const { return h5_; }

 private:
  void frame(const Simulation& sim);
  std::string h5_, xdmf_;
  std::unique_ptr<H5mdWriter> w_;
  long every_;
  long last_frame_step_ = -1;
  std::chrono::steady_clock::time_point last_flush_;
};

// Writes `dir`/checkpoint.h5 every `every` steps (replacing it atomically).
class CheckpointWriter final : public RunObserver {
 public:
  CheckpointWriter(const std::string& dir, long every);
  void on_step(const Simulation& sim, long k) override;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  long every_;
};

// Forwards every call to several observers in order.
class ObserverList final : public RunObserver {
 public:
  void add(RunObserver* o) {
    if (o) list_.push_back(o);
  }
  void on_start(const Simulation& sim) override {
    for (auto* o : list_) o->on_start(sim);
  }
  void on_step(const Simulation& sim, long k) override {
    for (auto* o : list_) o->on_step(sim, k);
  }
  void on_sample(const Simulation& sim, const Sample& s) override {
    for (auto* o : list_) o->on_sample(sim, s);
  }
  void on_end(const Simulation& sim) override {
    for (auto* o : list_) o->on_end(sim);
  }

 private:
  std::vector<RunObserver*> list_;
};

}  // namespace sphlub
