// The oracle for the neighbour list: every pair by direct O(N^2) enumeration. Deliberately written
// as plainly as possible (no cells, no tricks) so that it is obviously correct; the fast
// VerletList is tested against it. Not for production use.
#pragma once
#include <vector>

#include "core/box.hpp"
#include "core/types.hpp"

namespace sphlub {

// All pairs (i, j), i < j, whose minimum-image centre distance is strictly below rc, sorted by
// (i, j). Lengths in a.
std::vector<IndexPair> brute_force_pairs(const Box& box, const std::vector<Vec3>& x, double rc);

}  // namespace sphlub
