// The quick variants of every validation case must pass (the full ones run with
// `sphlub validate`). One test per case so ctest runs them in parallel and reports each.
#include <gtest/gtest.h>

#include "validation/validation.hpp"

using namespace sphlub;

class ValidationQuick : public ::testing::TestWithParam<std::string> {};

TEST_P(ValidationQuick, Passes) {
  const std::string name = GetParam();
  for (const ValidationCase& c : validation_cases()) {
    if (name != c.name) continue;
    const std::vector<CaseResult> rows = c.run(true, "");
    ASSERT_FALSE(rows.empty());
    for (const CaseResult& r : rows) {
      EXPECT_TRUE(r.passed) << r.name << ": " << r.metric << " = " << r.value << " (reference "
                            << r.reference << ", tolerance " << r.tolerance << ") " << r.detail;
    }
    return;
  }
  FAIL() << "no case " << name;
}

INSTANTIATE_TEST_SUITE_P(Cases, ValidationQuick,
                         ::testing::Values("two_sphere_resistance", "squeeze_approach",
                                           "sphere_wall_approach", "head_on_stability",
                                           "dense_shear_stability", "momentum_conservation",
                                           "thinning_limits", "ld_viscosity_phi", "sph_kernel",
                                           "sph_taylor_green", "sph_couette", "sph_poiseuille",
                                           "stokes_drag", "rotating_sphere", "two_spheres_in_fluid",
                                           "concentrated_viscosity", "mild_thickening",
                                           "dilute_viscosity", "sph_thinning"));
