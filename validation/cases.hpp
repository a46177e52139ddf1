// The validation cases (one function per case; see validation.cpp for the list).
#pragma once
#include <string>
#include <vector>

#include "validation/validation.hpp"

namespace sphlub {

std::vector<CaseResult> case_two_sphere_resistance(bool quick, const std::string& out_dir);
std::vector<CaseResult> case_squeeze_approach(bool quick, const std::string& out_dir);
std::vector<CaseResult> case_sphere_wall_approach(bool quick, const std::string& out_dir);
std::vector<CaseResult> case_head_on_stability(bool quick, const std::string& out_dir);
std::vector<CaseResult> case_dense_shear_stability(bool quick, const std::string& out_dir);
std::vector<CaseResult> case_momentum_conservation(bool quick, const std::string& out_dir);
std::vector<CaseResult> case_thinning_limits(bool quick, const std::string& out_dir);
std::vector<CaseResult> case_ld_viscosity_phi(bool quick, const std::string& out_dir);
std::vector<CaseResult> case_sph_kernel(bool quick, const std::string& out_dir);
std::vector<CaseResult> case_sph_taylor_green(bool quick, const std::string& out_dir);
std::vector<CaseResult> case_sph_couette(bool quick, const std::string& out_dir);
std::vector<CaseResult> case_sph_poiseuille(bool quick, const std::string& out_dir);
std::vector<CaseResult> case_stokes_drag(bool quick, const std::string& out_dir);
std::vector<CaseResult> case_rotating_sphere(bool quick, const std::string& out_dir);
std::vector<CaseResult> case_two_spheres_in_fluid(bool quick, const std::string& out_dir);
std::vector<CaseResult> case_dilute_viscosity(bool quick, const std::string& out_dir);
std::vector<CaseResult> case_concentrated_viscosity(bool quick, const std::string& out_dir);
std::vector<CaseResult> case_mild_thickening(bool quick, const std::string& out_dir);
std::vector<CaseResult> case_sph_thinning(bool quick, const std::string& out_dir);

// A row: passed = |value - reference| <= tolerance.
CaseResult check_abs(const std::string& name, const std::string& metric, double value,
                     double reference, double tolerance, const std::string& detail);
// A row: passed = |value - reference| <= tolerance |reference|.
CaseResult check_rel(const std::string& name, const std::string& metric, double value,
                     double reference, double tolerance, const std::string& detail);
// A row for a condition (value 1/0 against reference 1).
CaseResult check_true(const std::string& name, const std::string& metric, bool ok,
                      const std::string& detail);
// `c` with the cost of the run that produced it (wall seconds, particles, steps).
CaseResult costed(CaseResult c, double seconds, long particles, long steps);
// A report-only row (always passes; tolerance NaN).
CaseResult report(const std::string& name, const std::string& metric, double value,
                  double reference, const std::string& detail);

}  // namespace sphlub
