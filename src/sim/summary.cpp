#include "sim/summary.hpp"

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "effects/rheology.hpp"

namespace sphlub {

nlohmann::json describe_object(const Scene& sc, const ParamSections& secs,
                               const DerivedRows& rows) {
  nlohmann::json sections = nlohmann::json::object();
  for (const auto& [name, params] : secs) {
    nlohmann::json s = nlohmann::json::object();
    for (const ParamInfo& p : params)
      s[p.key] = {{"value", p.value}, {"default", p.fallback}, {"dimension", p.dimension}};
    sections[name] = std::move(s);
  }
  nlohmann::json derived = nlohmann::json::object();
  for (const auto& [k, v] : rows) derived[k] = v;
  return {{"units", "length a, viscosity eta0, force F0, time eta0 a^2/F0"},
          {"sections", std::move(sections)},
          {"derived", std::move(derived)},
          {"scene_toml", sc.source_text}};
}

nlohmann::json warnings_object(const RunWarnings& w) {
  return {{"unconverged_sweep_steps", w.unconverged_sweeps},
          {"substeps_capped_steps", w.substeps_capped},
          {"substeps_redone", w.substeps_redone},
          {"samples_gap_below_h_min", w.gap_below_floor}};
}

nlohmann::json integrator_object(const RunWarnings& w, long max_sweeps, long max_substeps) {
  auto count = [](long n) { return n < 0 ? nlohmann::json(nullptr) : nlohmann::json(n); };
  return {{"warnings", warnings_object(w)},
          {"max_sweeps_used", count(max_sweeps)},
          {"max_substeps_used", count(max_substeps)}};
}

nlohmann::json rheology_object(const RunOutcome& res, const RheologyContext& r) {
  nlohmann::json by_effect = nlohmann::json::object(), eta_by_effect = nlohmann::json::object();
  for (std::size_t c = 0; c < res.components.size() && c < res.sigma_component.size(); ++c) {
    by_effect[res.components[c]] = res.sigma_component[c];
    eta_by_effect[res.components[c]] = res.sigma_component[c] / (r.eta0 * res.gdot_eff);
  }
  return {{"eta_r", res.eta_r},
          {"eta_r_err", res.eta_r_err},
          {"eta_r_definition", r.definition},
          {"gdot_nominal", r.gdot_nominal},
          {"gdot_star", shear_rate_to_star(r.gdot_nominal, r.eta0)},
          {"gdot_eff", res.gdot_eff},
          {"gdot_eff_err", r.gdot_eff_err},
          {"gdot_eff_star", shear_rate_to_star(res.gdot_eff, r.eta0)},
          {"phi", r.phi},
          {"samples_averaged", res.samples_averaged},
          {"transient_strain", r.transient_strain},
          {"min_gap", res.min_gap},
          {"sigma_xz_by_effect", by_effect},
          {"eta_r_by_effect", eta_by_effect}};
}

nlohmann::json summary_head(const Run& run, const RunOutcome& res, const ParticleCounts& counts,
                            double particle_steps) {
  const double wall_seconds = res.wall_seconds;
  // the rate of this process's steps (a restarted run timed only the steps after its checkpoint)
  const double rate = static_cast<double>(run.driven_steps()) / std::max(wall_seconds, 1e-9);
  nlohmann::json j;
  j["schema"] = kSummarySchema;
  j["sphlub_version"] = SPHLUB_VERSION;
  j["mode"] = run.mode();
  j["scene"] = {{"name", run.scene().name}, {"title", run.scene().title}};
  j["run"] = {
      {"steps", run.planned_steps()},   {"steps_done", res.steps_done},
      {"interrupted", res.interrupted}, {"time", run.time()},
      {"dt", run.time_step()},          {"wall_seconds", wall_seconds},
      {"steps_per_second", rate},       {"particle_steps_per_second", rate * particle_steps}};
  j["particles"] = {{"spheres", counts.spheres},
                    {"fluid", counts.fluid},
                    {"wall", counts.wall},
                    {"sphere_boundary", counts.sphere_boundary}};
  j["rheology"] = nullptr;
  j["integrator"] = nullptr;
  return j;
}

void write_summary(const std::string& dir, const nlohmann::json& summary) {
  write_file((std::filesystem::path(dir) / "summary.json").string(), summary.dump(1) + "\n");
}

}  // namespace sphlub
