// Checkpoint and restart of a run of any mode: one HDF5 file with a header (format, sphlub
// version, mode, the resolved scene, the clock) and the mode's state (Run::save): for lubrication
// dynamics every sphere field with its image counters, the integrator's adaptive sweep count and
// everything the run loop accumulates (samples, gap samples, stress and wall-impulse sums, the
// velocity profile, warnings); for SPH runs also every particle's state, the accelerations of
// the last force pass and the positions at the fluid neighbour list's last build (FluidRun).
// Doubles are stored as doubles, so a restarted run continues bit for bit: N steps + checkpoint
// + restart + N steps gives the same final state and observables as 2N steps
// (tests/test_checkpoint.cpp). The sphere neighbour list is rebuilt on restart; its pairs come
// sorted and every loop skips pairs beyond its cut-off, so the sums are unchanged. The fluid's
// list is rebuilt from the positions of its last build, so it is the same list.
#pragma once
#include <memory>
#include <string>

#include "sim/run.hpp"
#include "sim/simulation.hpp"

namespace sphlub {

// Writes to `path`.tmp, then renames it over `path` (a reader never sees half a checkpoint).
void write_checkpoint(const std::string& path, const Run& run);

// Rebuilds the run of a checkpoint (its mode from its scene), ready for drive() to continue it.
// A file that is not a checkpoint, a truncated one or one whose state does not belong to its
// scene is an InputError naming the file and the object.
std::unique_ptr<Run> restart_run(const std::string& path);
// The same for a lubrication-dynamics checkpoint (InputError for another mode).
std::unique_ptr<Simulation> restart_from_checkpoint(const std::string& path);

// The pieces the modes share (sim/checkpoint.cpp): the spheres under /spheres, and their check
// against the checkpoint's scene (finite, radius, mass and inertia from `density`, inside the
// box, sphere count of a packing, no overlap deeper than the run's stop criterion).
void write_spheres(h5::File& f, const Spheres& s);
Spheres read_spheres(const h5::File& f);
void check_spheres(const std::string& path, const Scene& sc, const Spheres& s, double density);
// The integrator's adaptive sweep count under /clock (InputError outside [1, max_sweeps]).
long read_sweep_count(const h5::File& f, const std::string& path, const IntegratorParams& ip);

}  // namespace sphlub
