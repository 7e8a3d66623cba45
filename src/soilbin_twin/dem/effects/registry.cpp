// SPDX-License-Identifier: MIT
#include "soilbin_twin/dem/effects/registry.h"

#include <stdexcept>

namespace soilbin_twin::dem {

const std::vector<EffectRegistration>& contactEffectRegistry() {
  static const std::vector<EffectRegistration> table = {
      {"soil_tool_adhesion", &makeSoilToolAdhesionEffect,
       "linear adhesion F = k_a A on particle-geometry contacts only"},
      {"depth_compaction", &makeDepthCompactionEffect,
       "extra normal stiffness growing linearly with depth below a reference height"},
  };
  return table;
}

std::unique_ptr<ContactEffect> makeContactEffect(const std::string& type) {
  std::string known;
  for (const auto& r : contactEffectRegistry()) {
    if (type == r.type) return r.make();
    known += (known.empty() ? "" : ", ") + std::string(r.type);
  }
  throw std::invalid_argument("unknown contact effect type '" + type + "' (registered: " + known + ")");
}

void configureEffect(ContactEffect& effect, const core::ConfigNode& entry,
                     const MaterialTable& materials) {
  EffectValues values;
  const bool has_params = entry.has("params");
  for (const auto& p : effect.parameters()) {
    values[p.name] = has_params ? entry.child("params").number(p.name, p.default_value, p.range)
                                : p.default_value;
  }
  effect.configure(values, materials);
}

}  // namespace soilbin_twin::dem
