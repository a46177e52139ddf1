// The registry: one line per effect, scene key -> builder.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "effects/effect.hpp"
#include "effects/rheology.hpp"
#include "io/toml_reader.hpp"

namespace sphlub {

struct EffectEntry {
  const char* type;
  const char* summary;
  std::shared_ptr<Effect> (*make)(TomlReader& reader, const SolventRheology& rheology);
};

const std::vector<EffectEntry>& effect_registry();
const EffectEntry* find_effect(const std::string& type);

}  // namespace sphlub
