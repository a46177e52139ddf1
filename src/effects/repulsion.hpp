// Short-range repulsion between sphere surfaces and between spheres and walls.
//
//   F(s) = F0 tau e^(-tau s) / (1 - e^(-tau s)) along the line of centres (wall normal),
//   U(s) = -F0 ln(1 - e^(-tau s)),  s = surface gap,
// (Sierou & Brady, J. Rheol. 46, 1031 (2002); the form of the group's lubrication-dynamics codes,
// physics.md 3.3). F ~ F0/s for s << 1/tau. Below s_min the energy is continued linearly, so the
// force stays finite and continuous (F(s_min)) for touching or overlapping spheres. Beyond
// s_cut = cutoff_tau / tau the force is dropped (relative size e^-cutoff_tau there).
// F0 is the unit of force (F0 = 1). Lengths in a.
#pragma once
#include <cmath>

#include "effects/effect.hpp"

namespace sphlub {

struct RepulsionParams {
  double tau_inv = 1e-3;
  double s_min = 1e-7;
  double cutoff_tau = 20.0;
  bool walls = true;

  template <class V>
  void visit(V& v) {
    v.number("tau_inv", tau_inv, "a", "range 1/tau of the repulsion", Range::positive());
    v.number("s_min", s_min, "a", "gap below which the force is held at F(s_min)",
             Range::positive());
    v.number("cutoff_tau", cutoff_tau, "1", "cut-off gap in units of 1/tau",
             Range{1.0, 200.0, false, false});
    v.boolean("walls", walls, "sphere-wall repulsion (when the scene has walls)");
  }
};

class Repulsion final : public Effect {
 public:
  explicit Repulsion(const RepulsionParams& p) : p_(p), tau_(1.0 / p.tau_inv) {}

  std::string_view type() const override { return "repulsion"; }
  double gap_cutoff() const override { return p_.cutoff_tau * p_.tau_inv; }
  bool acts_on_walls() const override { return p_.walls; }
  std::vector<ParamInfo> parameters() const override { return describe_params(p_); }
  const RepulsionParams& params() const { return p_; }

  // Force magnitude (F0) at gap s; finite for any s.
  double force(double s) const {
    const double g = s > p_.s_min ? s : p_.s_min;
    const double e = std::exp(-tau_ * g);
    return tau_ * e / (-std::expm1(-tau_ * g));
  }
  // Energy (F0 a), zero at infinity, consistent with force() = -dU/ds.
  double energy(double s) const {
    if (s >= p_.s_min) return -std::log1p(-std::exp(-tau_ * s));
    return -std::log1p(-std::exp(-tau_ * p_.s_min)) + force(p_.s_min) * (p_.s_min - s);
  }
  // |dF/ds| at gap s (0 below s_min): the stiffness that limits the explicit time step.
  double stiffness(double s) const {
    if (s < p_.s_min) s = p_.s_min;
    const double e = std::exp(-tau_ * s);
    const double q = -std::expm1(-tau_ * s);
    return tau_ * tau_ * e / (q * q);
  }

  void compute(const Geometry& geo, const Spheres& s, const std::vector<IndexPair>& pairs,
               ForceComponent& out) const override;
  double pair_stiffness(double gap) const override { return stiffness(gap); }
  // Total energy of the configuration (pairs + walls).
  double total_energy(const Geometry& geo, const Spheres& s,
                      const std::vector<IndexPair>& pairs) const;
  // Smallest gap among the pairs and wall contacts within the cut-off (inf if none).
  double min_gap(const Geometry& geo, const Spheres& s, const std::vector<IndexPair>& pairs) const;

 private:
  RepulsionParams p_;
  double tau_;
};

}  // namespace sphlub
