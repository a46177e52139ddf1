// summary.json: one schema for every mode (README "summary.json"), written with nlohmann-json.
//
//   schema, sphlub_version, mode ("lubrication_dynamics", "sph_fluid", "sph_suspension")
//   scene        {name, title}
//   run          {steps (planned), steps_done, interrupted, time, dt, wall_seconds,
//                 steps_per_second, particle_steps_per_second}
//   particles    {spheres, fluid, wall, sphere_boundary}          (0 where a mode has none)
//   rheology     sheared spheres only (null otherwise): eta_r, eta_r_err, eta_r_definition,
//                gdot_nominal, gdot_star, gdot_eff, gdot_eff_err, gdot_eff_star, phi,
//                samples_averaged, transient_strain, min_gap, sigma_xz_by_effect,
//                eta_r_by_effect
//   integrator   spheres only (null otherwise): warnings, max_sweeps_used, max_substeps_used
//   lubrication_dynamics | sph   the mode's own quantities
//   describe     {units, sections, derived, scene_toml}: the resolved scene, as `describe`
// A quantity a mode does not measure is null (JSON has no NaN: non-finite numbers are null too).
#pragma once
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <utility>
#include <vector>

#include "integrators/integrator.hpp"
#include "sim/report.hpp"
#include "sim/run.hpp"
#include "sim/run_result.hpp"

namespace sphlub {

inline constexpr const char* kSummarySchema = "sphlub-summary/2";

using DerivedRows = std::vector<std::pair<std::string, std::string>>;

// {units, sections: {section: {key: {value, default, dimension}}}, derived: {...}, scene_toml}
nlohmann::json describe_object(const Scene& sc, const ParamSections& secs, const DerivedRows& rows);
// {unconverged_sweep_steps, substeps_capped_steps, substeps_redone, samples_gap_below_h_min}
nlohmann::json warnings_object(const RunWarnings& w);
// The `integrator` section: warnings, max_sweeps_used, max_substeps_used (null when < 0: a mode
// that does not count them).
nlohmann::json integrator_object(const RunWarnings& w, long max_sweeps, long max_substeps);

// The `rheology` section, the same keys in every mode: the shared results (RunOutcome: eta_r,
// its error, gdot_eff, min_gap, samples_averaged, sigma by component) and what the mode states
// about them here; gdot* values follow from the rates and eta0; eta_r_by_effect is
// sigma_xz_by_effect / (eta0 gdot_eff); NaN is written null.
struct RheologyContext {
  const char* definition = "";  // how eta_r is measured
  double gdot_nominal = 0.0, gdot_eff_err = 0.0, eta0 = 1.0;
  double phi = 0.0, transient_strain = 0.0;
};
nlohmann::json rheology_object(const RunOutcome& res, const RheologyContext& r);

struct ParticleCounts {
  long spheres = 0, fluid = 0, wall = 0, sphere_boundary = 0;
};

// The keys every mode fills the same way: schema, version, mode, scene, run, particles; the mode
// adds rheology, integrator, its own section and describe. `particle_steps` counts the particles
// a step moves (spheres in lubrication dynamics, every SPH particle in SPH runs).
nlohmann::json summary_head(const Run& run, const RunOutcome& res, const ParticleCounts& counts,
                            double particle_steps);

// Writes `summary` to dir/summary.json (atomically).
void write_summary(const std::string& dir, const nlohmann::json& summary);

}  // namespace sphlub
