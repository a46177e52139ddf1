#include "effects/rheology.hpp"

namespace sphlub {

SolventRheology::SolventRheology(const SolventParams& p)
    : eta0_(p.eta0), m_(p.m), eta_inf_ratio_(p.eta_inf_ratio) {
  if (p.rheology == "power_law_cutoff") {
    law_ = Law::kPowerLawCutoff;
  } else if (p.rheology == "carreau") {
    law_ = Law::kCarreau;
  } else {
    law_ = Law::kNewtonian;
  }
  gdot_c_ = shear_rate_from_star(p.gdot_c_star, p.eta0);
}

}  // namespace sphlub
