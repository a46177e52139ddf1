// Helpers shared by the validation cases: small scenes written as TOML text, driving forces.
#pragma once
#include <memory>
#include <string>

#include "effects/effect.hpp"
#include "io/scene.hpp"
#include "sim/simulation.hpp"

namespace sphlub {

// A constant external force on chosen spheres (validation only): +F on sphere `a`, -F on `b`
// (b < 0: none). Explicit and conservative-like (position independent).
class ConstantForce final : public Effect {
 public:
  ConstantForce(int a, int b, const Vec3& f) : a_(a), b_(b), f_(f) {}
  std::string_view type() const override { return "constant_force"; }
  double gap_cutoff() const override { return 0.0; }
  std::vector<ParamInfo> parameters() const override { return {}; }
  void compute(const Geometry&, const Spheres&, const std::vector<IndexPair>&,
               ForceComponent& out) const override {
    out.force[a_] += f_;
    if (b_ >= 0) out.force[b_] -= f_;
  }

 private:
  int a_, b_;
  Vec3 f_;
};

// Parses a scene written inline by a validation case (errors name the case).
Scene inline_scene(const std::string& case_name, const std::string& toml);

// The model curves of eta_r(phi) the suspension cases compare with (physics.md 4.3):
// Krieger-Dougherty (1 - phi/phi_m)^(-[eta] phi_m) with [eta] = 2.5, phi_m = 0.63, and the fit of
// Zarraga, Hill & Leighton (J. Rheol. 44, 185 (2000)), exp(-2.34 phi) (1 - phi/0.62)^-3.
double krieger_dougherty(double phi);
double zarraga_fit(double phi);

}  // namespace sphlub
