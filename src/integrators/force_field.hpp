// The active effects of a scene and the force component each one writes.
#pragma once
#include <memory>
#include <vector>

#include "effects/effect.hpp"
#include "neighbor/verlet_list.hpp"

namespace sphlub {

struct ForceField {
  std::vector<std::shared_ptr<Effect>> effects;
  // One per effect, same order: the mean force of that effect over the last step (for the
  // splitting integrator: impulse / dt), its wall forces and virial.
  std::vector<ForceComponent> components;

  double max_gap_cutoff() const {
    double c = 0.0;
    for (const auto& e : effects) c = e->gap_cutoff() > c ? e->gap_cutoff() : c;
    return c;
  }
  bool has_implicit() const {
    for (const auto& e : effects)
      if (e->implicit()) return true;
    return false;
  }
  bool uses_rotation() const {
    for (const auto& e : effects)
      if (e->uses_rotation()) return true;
    return false;
  }
  const Effect* find(std::string_view type) const {
    for (const auto& e : effects)
      if (e->type() == type) return e.get();
    return nullptr;
  }
  int index_of(std::string_view type) const {
    for (std::size_t k = 0; k < effects.size(); ++k)
      if (effects[k]->type() == type) return static_cast<int>(k);
    return -1;
  }
};

}  // namespace sphlub
