// Human- and machine-readable reports of a simulation: the resolved scene (`describe`), the
// forces of the initial state (`forces`), and the output folder of a run.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "sim/simulation.hpp"

namespace sphlub {

// Parameter tables by section, as `describe` prints them and summary.json stores them.
using ParamSections = std::vector<std::pair<std::string, std::vector<ParamInfo>>>;
std::string sections_text(const ParamSections& secs);  // "[section]" then one row per key
// Writes `text` to `path` (InputError naming the path if it cannot).
void write_file(const std::string& path, const std::string& text);
// The integrator's warnings of a run (either mode) as the CLI's line ("" when there is nothing to
// report; summary.hpp has them as JSON).
std::string warnings_text(const RunWarnings& w, const IntegratorParams& ip);

// Every effect and parameter with value, default and dimension; fields allocated; cut-offs;
// units; derived quantities. The same text heads every output.
std::string describe_text(const Simulation& sim);
// The same as JSON (`describe --json`; summary.json's "describe" has these keys but scene, title
// and mode).
std::string describe_json(const Simulation& sim);

// Per-sphere force and torque per effect, totals and pair counts, as JSON.
std::string forces_json(Simulation& sim);
// A short table of the same for the terminal.
std::string forces_text(Simulation& sim);
// One CSV row per sphere in input order (a LAMMPS data file: sorted by atom ID), id = 1-based
// index (the atom ID when the IDs are 1..N), then
// the total force and torque over all effects: id,fx,fy,fz,tx,ty,tz (17 significant digits).
std::string forces_csv(Simulation& sim);

// Writes summary.json, timeseries.csv, gap_samples.csv, scene.toml and SVG plots into `dir`.
void write_run_outputs(const std::string& dir, const Simulation& sim, const RunResult& res);

// Writes gap_samples.csv and (if there are samples) gap_shear_rates.svg into `dir`: the local gap
// shear rates against the gap, normalised by the nominal `gdot` (seed Fig. 2).
void write_gap_samples(const std::string& dir, const std::vector<GapSample>& samples, double gdot);

}  // namespace sphlub
