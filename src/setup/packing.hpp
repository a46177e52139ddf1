// Random packings of equal spheres, and an overlap check for loaded configurations.
//
// Method (generate_packing): soft-sphere overlap removal with a growing radius, in the family of
// the force-biased algorithm (W. S. Jodrey and E. M. Tory, Phys. Rev. A 32, 2347 (1985);
// J. Mosciński et al., Mol. Simul. 3, 201 (1989)) and of energy-minimising soft-sphere quenches
// (C. S. O'Hern et al., Phys. Rev. E 68, 011306 (2003)). Random sequential addition jams near
// phi = 0.38, so instead:
//   1. centres are drawn uniformly at random (overlaps allowed) in the allowed region;
//   2. every iteration each overlapping pair is pushed apart along its centre line (Jacobi
//      update, i.e. a steepest-descent step of the harmonic overlap energy), over-relaxed by
//      1.85 so that pairs end slightly apart instead of just touching; a centre that crosses a
//      bound of its allowed range is mirrored back inside (so few spheres end at exactly the
//      minimum wall gap);
//   3. the push radius starts where the packing is moderately dense (phi_eff = 0.4; lower would
//      only add growth steps) and grows by 3% whenever the largest overlap is below 10% of it,
//      up to the target R' = (1 + 1e-3) R with R = radius + min_gap / 2 (the 1e-3 inflation
//      makes the relaxation end in finite time with every gap above min_gap, instead of
//      approaching min_gap asymptotically);
//   4. it stops at the first iteration where every pair gap is >= min_gap + 1e-9 radius.
// Below the jamming density (~0.64 for such quenches) the overlap energy has zero-energy minima
// and descent reaches one: phi = 0.55 takes O(100) iterations of O(N) each (own cell list),
// e.g. ~0.3 s for N = 10^4. Effective phi near 0.6 (large min_gap, or thin slabs between walls)
// can jam: reported as PackingError. The packing is amorphous, not equilibrated hard spheres.
#pragma once
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

#include "core/box.hpp"
#include "core/types.hpp"

namespace sphlub {

class PackingError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct PackingResult {
  std::vector<Vec3> x;  // centres, inside the box (periodic directions wrapped into [0, L)), in
                        // spatial order (sorted by cells of side 2 radius) for memory locality
  double min_gap;       // smallest surface gap found, over pairs (minimum image) and walls;
                        // pairs farther apart than ~2 (radius + min_gap) are not looked at, so
                        // with none that close and no walls it is +infinity
  double phi;           // n (4/3) pi radius^3 / V
  int iterations;       // relaxation iterations used
};

// Largest volume fraction generate_packing accepts.
inline constexpr double kMaxPackingFraction = 0.55;

// Places n spheres of `radius` in `box` so that every pair surface gap (minimum image) is
// >= min_gap. Directions with box.periodic[k] are periodic; z is bounded when walls_z (whatever
// box.periodic[2] says), and so is any other non-periodic direction: the bounded faces are at 0
// and L_k and every sphere keeps a surface gap >= min_gap from them. Deterministic for a seed
// (std::mt19937_64 with its own conversion to [0, 1), so the same on every platform/library).
// Throws PackingError for phi > 0.55, n < 1, radius <= 0, min_gap < 0, a box too small (see
// the message), or no convergence within the iteration budget (it never hangs). Note that the
// effective volume fraction n (4/3) pi (radius + min_gap/2)^3 / V is what must be packable: a
// min_gap of a few percent of the radius at phi = 0.55 approaches random close packing.
PackingResult generate_packing(const Box& box, bool walls_z, int n, double radius, double min_gap,
                               std::uint64_t seed);

// n (4/3) pi radius^3 / V with V the box volume. The walls lie on the box faces, so walls_z does
// not change V; it is taken for symmetry with generate_packing.
double volume_fraction(const Box& box, bool walls_z, int n, double radius);

// The n nearest to phi V / ((4/3) pi radius^3). Throws PackingError for radius <= 0, phi < 0 or
// non-finite, or a count beyond int.
int sphere_count_for_phi(const Box& box, double phi, double radius);

// Pairs (i < j) whose surface gap |min_image(x_j - x_i)| - r_i - r_j is < -tolerance, with that
// gap, sorted by pair. Cell list over 2 max(radius) + max(0, -tolerance): O(N) for comparable
// radii. Positions need not be wrapped. Used to reject loaded files with overlapping spheres.
// At most `max_pairs` are returned: the search stops at the max_pairs-th overlap found, so a file
// of many coincident spheres costs O(max_pairs), not O(N^2) time and memory.
std::vector<std::pair<IndexPair, double>> find_overlaps(
    const Box& box, const std::vector<Vec3>& x, const std::vector<double>& radius, double tolerance,
    std::size_t max_pairs = std::numeric_limits<std::size_t>::max());

}  // namespace sphlub
