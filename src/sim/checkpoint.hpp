// Checkpoint and restart of a run: the complete state (the resolved scene, every sphere field
// with its image counters, step and time, the integrator's adaptive sweep count and everything
// Simulation::run accumulates: samples, gap samples, stress and wall-impulse sums, the velocity
// profile, warnings) in one HDF5 file. Doubles are stored as doubles, so a restarted run
// continues bit for bit: N steps + checkpoint + restart + N steps gives the same final state and
// observables as 2N steps (tests/test_checkpoint.cpp). The neighbour list is rebuilt on restart;
// its pairs come sorted and every loop skips pairs beyond its cut-off, so the sums are unchanged.
#pragma once
#include <memory>
#include <string>

#include "sim/simulation.hpp"

namespace sphlub {

// Writes to `path`.tmp, then renames it over `path` (a reader never sees half a checkpoint).
void write_checkpoint(const std::string& path, const Simulation& sim);

// Rebuilds the simulation of a checkpoint, ready for run() to continue it.
std::unique_ptr<Simulation> restart_from_checkpoint(const std::string& path);

}  // namespace sphlub
