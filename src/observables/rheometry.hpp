// Rheometry of a sheared suspension between walls (physics.md 2.7):
//   sigma_xz (particles) = (F_x^bottom - F_x^top) / (2 L_x L_y), the mean of the shear stresses
//     the spheres transmit to the two walls (F^w the force of the spheres ON wall w);
//   gdot_eff: least-squares slope of v_x(z) over the spheres in the bulk (farther than
//     bulk_margin L_z from both walls), which removes wall slip;
//   eta_r = 1 + sigma_xz^particles / (eta0 gdot_eff): the solvent's own stress eta0 gdot_eff is
//     added because lubrication dynamics has no explicit solvent (Newtonian in the bulk, where
//     gdot << gdot_c).
// Gap samples (s, |n.v_ij|, gdot_loc) of the lubricated pairs give the local gap shear-rate
// statistics of the seed's Fig. 2.
#pragma once
#include <vector>
#include "observables/statistics.hpp"

#include "boundary/geometry.hpp"
#include "core/spheres.hpp"
#include "effects/effect.hpp"
#include "effects/lubrication.hpp"

namespace sphlub {

// Wall shear stress transmitted by one component (units F0/a^2).
double wall_shear_stress(const Geometry& geo, const ForceComponent& c);

// Bulk shear rate from the velocity profile; NaN if fewer than 3 spheres in the bulk.
double bulk_shear_rate(const Geometry& geo, const Spheres& s, double bulk_margin);
// The least-squares line vx = intercept + slope z behind bulk_shear_rate (NaN if < 3 spheres).
LineFit bulk_velocity_fit(const Geometry& geo, const Spheres& s, double bulk_margin);

struct GapSample {
  double s;         // surface gap (a)
  double v_n;       // |n . v_ij| (a F0/(eta0 a^2))
  double gdot_loc;  // local gap shear rate (F0/(eta0 a^2))
};

// Appends a sample of every `stride`-th pair within the lubrication cut-off (counting from
// `offset`), up to `max_total` in `out`; returns the number of pairs within the cut-off.
std::size_t collect_gap_samples(const Geometry& geo, const Spheres& s,
                                const std::vector<IndexPair>& pairs, const Lubrication& lub,
                                std::size_t stride, std::size_t offset, std::size_t max_total,
                                std::vector<GapSample>& out);

// The spheres' volume fraction in the bulk slab bulk_margin L_z < z < (1 - bulk_margin) L_z
// (each sphere clipped to the slab: pi (a^2 u - u^3/3) between its clipped ends).
double bulk_volume_fraction(const Geometry& geo, const Spheres& s, double bulk_margin);

// Smallest surface gap over the given pairs (and the walls, if any).
double min_surface_gap(const Geometry& geo, const Spheres& s, const std::vector<IndexPair>& pairs);

}  // namespace sphlub
