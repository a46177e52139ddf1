// One run driver for every mode (lubrication dynamics, the SPH fluid alone, the SPH suspension).
//
// `Run` holds what every run has: the resolved scene, the clock (steps, time), the stop request
// (a signal handler's flag, --stop-after) and the progress settings, and its `drive()` is the one
// run loop: per step the mode's advance (its step, its per-step sums and, when due, its sample),
// the observers (trajectory, checkpoint), the progress line (rate, ETA) and the stop test. A mode
// (Simulation, FluidRun) supplies its step and sample through advance(), its state to checkpoint
// (save/load), what a trajectory records (spheres, fluid particles, observables) and its describe
// text. The loop's own counters live here, so a checkpoint taken in on_step and a restart continue
// the loop bit for bit.
#pragma once
#include <csignal>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "core/box.hpp"
#include "core/spheres.hpp"
#include "io/scene.hpp"

namespace sphlub {

namespace h5 {
class File;
}

class Run;

// Called by Run::drive (e.g. to write a trajectory or checkpoints while the run goes on).
class RunObserver {
 public:
  virtual ~RunObserver() = default;
  // Once, before the first step of a run (not again after a restart).
  virtual void on_start(const Run& run) { (void)run; }
  // After each step k (1-based), its sample and bookkeeping done (a checkpoint may be taken).
  virtual void on_step(const Run& run, long k) {
    (void)run;
    (void)k;
  }
  // After each sample (every output.every steps and the last step).
  virtual void on_sample(const Run& run) { (void)run; }
  // When the loop ends (the run's end, a stop request or a signal).
  virtual void on_end(const Run& run) { (void)run; }
};

// Forwards every call to several observers in order.
class ObserverList final : public RunObserver {
 public:
  void add(RunObserver* o) {
    if (o) list_.push_back(o);
  }
  void on_start(const Run& run) override;
  void on_step(const Run& run, long k) override;
  void on_sample(const Run& run) override;
  void on_end(const Run& run) override;

 private:
  std::vector<RunObserver*> list_;
};

// One recorded quantity of a sample: a scalar, a vector or a tensor (row-major, shape dims).
struct Observable {
  std::string name;
  std::vector<double> value;
  std::vector<std::size_t> dims;  // {} for a scalar
  std::string unit;               // reduced units
};

// The SPH particles of one trajectory frame (scene coordinates).
struct FluidFrame {
  std::vector<Vec3> x, v;
  std::vector<double> density, pressure;
};

class Run {
 public:
  explicit Run(const Scene& scene) : scene_(scene) {}
  virtual ~Run() = default;
  Run(const Run&) = delete;
  Run& operator=(const Run&) = delete;

  const Scene& scene() const { return scene_; }
  double time() const { return time_; }
  long step_count() const { return step_count_; }
  // Steps the scene asks for, and the time step.
  virtual long planned_steps() const = 0;
  virtual double time_step() const = 0;
  // Steps done by the run loop so far (equal to step_count() unless the caller also stepped by
  // hand before driving).
  long loop_steps() const { return loop_k_; }
  // Steps the last drive() did (fewer than loop_steps() after a restart): rates use these.
  long driven_steps() const { return driven_; }
  bool loop_started() const { return loop_started_; }

  // Stops drive() after the step where *flag becomes non-zero (a signal handler's flag) or after
  // step `at_step` (> 0), leaving the state ready to checkpoint and continue.
  void set_stop(const volatile std::sig_atomic_t* flag, long at_step) {
    stop_flag_ = flag;
    stop_at_ = at_step;
  }
  // Progress to a terminal: one line updated in place (else plain lines at an interval).
  void set_progress_tty(bool tty) { progress_tty_ = tty; }

  // The run loop from the current step to planned_steps(); progress lines to `progress` if not
  // null. Returns true if it stopped early (stop request or signal).
  bool drive(std::ostream* progress, RunObserver* observer);

  // --- what the outputs need of a mode ---
  // "lubrication_dynamics", "sph_fluid" or "sph_suspension"
  virtual const char* mode() const = 0;
  virtual std::string describe() const = 0;
  // The box a trajectory records (periodic flags as the mode treats them).
  virtual Box trajectory_box() const = 0;
  // The spheres of a frame (null without spheres).
  virtual const Spheres* frame_spheres() const { return nullptr; }
  // The SPH particles: their species codes (H5mdTrajectory::kFluid, ...; empty without a
  // fluid) and one frame of them.
  virtual std::vector<std::int64_t> fluid_species() const { return {}; }
  virtual void fluid_frame(FluidFrame& out) const { (void)out; }
  // The quantities of the current state, for a trajectory frame's /observables: the same names
  // at every step (one entry per frame, as MDAnalysis's H5MD reader indexes them); a quantity
  // averaged over a sample interval is NaN at a step where no sample was taken.
  virtual std::vector<Observable> observables() const = 0;

  // --- checkpoint and restart (sim/checkpoint.hpp writes the header: format, scene, clock) ---
  // The mode's state and everything its run loop has accumulated.
  virtual void save(h5::File& f) const = 0;
  // Restores what save() wrote into the run restart_run built from the checkpoint (from its
  // scene; lubrication dynamics also from its spheres, which the constructor takes); checks it.
  virtual void load(const h5::File& f) = 0;
  // Restores the clock and the loop of a checkpointed run.
  void set_clock(long steps, double time, bool loop_started, long loop_steps) {
    step_count_ = steps;
    time_ = time;
    loop_started_ = loop_started;
    loop_k_ = loop_steps;
  }

 protected:
  // Called once by the first drive() (not after a restart): set up the run's sums.
  virtual void start() = 0;
  // Step k of the loop: the mode's step, its per-step sums and, when due, its sample. Returns
  // true if it took a sample (the observers' on_sample follows).
  virtual bool advance(long k) = 0;
  // The mode's part of the progress line (e.g. "strain 1.2  eta_r(now) 3.4").
  virtual std::string progress_status() const = 0;
  // Particles per step for the rate (spheres or SPH particles) and their name.
  virtual double progress_particles() const = 0;
  virtual const char* progress_unit() const = 0;

  Scene scene_;
  double time_ = 0.0;
  long step_count_ = 0;

 private:
  bool loop_started_ = false;
  long loop_k_ = 0;
  long driven_ = 0;
  bool progress_tty_ = false;
  const volatile std::sig_atomic_t* stop_flag_ = nullptr;
  long stop_at_ = 0;
};

}  // namespace sphlub
