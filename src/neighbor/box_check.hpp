// The check both neighbour lists (VerletList, FluidNeighbors) make before a build: the minimum
// image finds every pair within rc only if each periodic length is at least 2 rc.
#pragma once
#include <sstream>
#include <stdexcept>

#include "core/box.hpp"

namespace sphlub {

// std::invalid_argument naming `who`, the direction and both lengths if a periodic length of
// `box` is below 2 rc (rc = cut-off + skin).
inline void require_min_image_range(const Box& box, double rc, const char* who) {
  for (int k = 0; k < 3; ++k) {
    if (box.periodic[k] && !(box.length[k] >= 2.0 * rc)) {
      std::ostringstream os;
      os << who << ": periodic box length L_"
         << "xyz"[k] << " = " << box.length[k] << " is below 2 (cutoff + skin) = " << 2.0 * rc
         << "; the minimum image would miss pairs (enlarge the box or reduce cutoff/skin)";
      throw std::invalid_argument(os.str());
    }
  }
}

}  // namespace sphlub
