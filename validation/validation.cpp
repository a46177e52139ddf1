#include "validation/validation.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <chrono>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "validation/cases.hpp"

namespace sphlub {

const std::vector<ValidationCase>& validation_cases() {
  static const std::vector<ValidationCase> cases = {
      {"two_sphere_resistance", "lubrication models vs their formulas; exact series vs table",
       &case_two_sphere_resistance},
      {"squeeze_approach", "constant-force approach of two spheres vs the overdamped exponential",
       &case_squeeze_approach},
      {"sphere_wall_approach", "constant-force approach to a wall vs the sphere-wall law",
       &case_sphere_wall_approach},
      {"head_on_stability", "fast head-on collision at 100x the explicit limit",
       &case_head_on_stability},
      {"dense_shear_stability", "phi = 0.55, high gdot*: finite, no overlap, momentum balance",
       &case_dense_shear_stability},
      {"momentum_conservation", "fully periodic: total momentum conserved",
       &case_momentum_conservation},
      {"thinning_limits", "power_law_cutoff limits and thinning at phi = 0.4",
       &case_thinning_limits},
      {"ld_viscosity_phi", "Newtonian eta_r(phi) vs Krieger-Dougherty and Zarraga et al.",
       &case_ld_viscosity_phi},
      {"sph_kernel", "SPH kernels: normalisation, gradient, compact support, continuity",
       &case_sph_kernel},
      {"sph_couette", "SPH plane Couette start-up between moving walls vs the series solution",
       &case_sph_couette},
      {"sph_poiseuille", "SPH body-force-driven flow between walls at rest: steady profile",
       &case_sph_poiseuille},
      {"sph_taylor_green", "decaying Taylor-Green vortex, periodic, Re = 10: decay rate",
       &case_sph_taylor_green},
      {"stokes_drag", "fixed sphere in a periodic array: drag vs Hasimoto / Sangani-Acrivos",
       &case_stokes_drag},
      {"rotating_sphere", "sphere spun in a dilute periodic box: torque vs 8 pi eta a^3 Omega",
       &case_rotating_sphere},
      {"two_spheres_in_fluid",
       "two spheres approaching in the SPH fluid: SPH + lubrication correction vs the exact series",
       &case_two_spheres_in_fluid},
      {"dilute_viscosity", "SPH suspension, phi <= 0.1: intrinsic viscosity vs Einstein's 2.5",
       &case_dilute_viscosity},
      {"concentrated_viscosity",
       "SPH suspension, phi = 0.2-0.4: eta_r between 0.8 KD and 1.25 Zarraga; LD beside",
       &case_concentrated_viscosity},
      {"mild_thickening",
       "SPH suspension, phi = 0.4, gdot* over two decades: eta_r rises beyond its error bars",
       &case_mild_thickening},
      {"sph_thinning",
       "SPH suspension, phi = 0.4: a thinning solvent (gdot_c* = gdot*_in) lowers eta_r by > 3 "
       "sigma",
       &case_sph_thinning},
  };
  return cases;
}

int run_validation_cli(const std::vector<std::string>& names, bool quick, const std::string& json,
                       const std::string& out_dir) {
  std::vector<const ValidationCase*> todo;
  for (const ValidationCase& c : validation_cases()) {
    if (names.empty()) todo.push_back(&c);
  }
  for (const std::string& n : names) {
    const ValidationCase* found = nullptr;
    for (const ValidationCase& c : validation_cases())
      if (n == c.name) found = &c;
    if (!found) {
      std::string all;
      for (const ValidationCase& c : validation_cases())
        all += std::string(all.empty() ? "" : ", ") + c.name;
      std::cerr << "sphlub: error: unknown validation case '" << n << "'; allowed: " << all << "\n";
      return 2;
    }
    todo.push_back(found);
  }
  std::vector<CaseResult> rows;
  for (const ValidationCase* c : todo) {
    std::cerr << fmt::format("== {} ({}){}\n", c->name, c->summary, quick ? " [quick]" : "");
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<CaseResult> r;
    try {
      r = c->run(quick, out_dir);
    } catch (const std::exception& e) {
      CaseResult f;
      f.name = c->name;
      f.metric = "ran without error";
      f.detail = e.what();
      f.passed = false;
      r.push_back(f);
    }
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // a case that costs none of its rows shares its time among them; one that costs some leaves
    // the rest (derived quantities, such as an observed order) without a time of their own
    const bool any_costed =
        std::any_of(r.begin(), r.end(), [](const CaseResult& x) { return x.wall_seconds > 0.0; });
    for (CaseResult& x : r) {
      if (!any_costed) x.wall_seconds = secs / static_cast<double>(r.size());
      rows.push_back(x);
    }
  }
  bool all = true;
  // the accuracy-versus-cost table: error against tolerance next to what the run cost
  std::cout << fmt::format("{:<24} {:<52} {:>13} {:>13} {:>10} {:>6} {:>8} {:>9} {:>7}\n", "case",
                           "metric", "value", "reference", "tolerance", "pass", "seconds",
                           "particles", "steps");
  for (const CaseResult& r : rows) {
    all = all && r.passed;
    std::cout << fmt::format(
        "{:<24} {:<52} {:>13.6g} {:>13.6g} {:>10.3g} {:>6} {:>8} {:>9} {:>7}\n", r.name, r.metric,
        r.value, r.reference, r.tolerance, r.passed ? "yes" : "NO",
        r.wall_seconds > 0.0 ? fmt::format("{:.2f}", r.wall_seconds) : "",
        r.particles ? std::to_string(r.particles) : "", r.steps ? std::to_string(r.steps) : "");
    if (!r.detail.empty() && !r.passed) std::cout << "    " << r.detail << "\n";
  }
  std::cout << fmt::format(
      "{} of {} checks passed\n",
      std::count_if(rows.begin(), rows.end(), [](auto& r) { return r.passed; }), rows.size());
  if (!json.empty()) {
    nlohmann::json cases = nlohmann::json::array();
    for (const CaseResult& r : rows)
      cases.push_back({{"name", r.name},
                       {"metric", r.metric},
                       {"value", r.value},
                       {"reference", r.reference},
                       {"tolerance", r.tolerance},
                       {"passed", r.passed},
                       {"wall_seconds", r.wall_seconds},
                       {"particles", r.particles},
                       {"steps", r.steps},
                       {"detail", r.detail}});
    const nlohmann::json j = {{"cases", cases}, {"quick", quick}, {"passed", all}};
    std::ofstream out(json);
    if (!out) {
      std::cerr << "sphlub: error: " << json << ": key '--json': cannot open for writing\n";
      return 2;
    }
    out << j.dump(1) << "\n";
  }
  return all ? 0 : 1;
}

}  // namespace sphlub
