// The effect registry: one line per effect, scene key -> builder. A builder reads the effect's
// parameter struct from a ParamReader (core/params.hpp; the scene passes its TOML reader), checks
// the rules between its keys, and builds the effect. Adding an effect: ARCHITECTURE.md.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "core/params.hpp"
#include "effects/effect.hpp"
#include "effects/rheology.hpp"

namespace sphlub {

struct EffectEntry {
  const char* type;
  const char* summary;
  std::shared_ptr<Effect> (*make)(ParamReader& reader, const SolventRheology& rheology);
};

const std::vector<EffectEntry>& effect_registry();
const EffectEntry* find_effect(const std::string& type);

}  // namespace sphlub
